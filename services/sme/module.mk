# services/sme: the Structure-Mapping Engine (issue 7) and, below it, the
# case library and region transfer (issue 8).

# --- the engine: library cdsr_sme (no LCM), cdsr-match, cdsr-bench-sme ---
SME_SRCS := services/sme/sme_case.c services/sme/sme_match.c services/sme/sme_merge.c services/sme/sme_result.c services/sme/sme_sig.c
$(eval $(call library,cdsr_sme,$(SME_SRCS)))
$(eval $(call program,cdsr-match,services/sme/match_main.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
$(eval $(call program,cdsr-bench-sme,services/sme/bench_sme.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-sme
