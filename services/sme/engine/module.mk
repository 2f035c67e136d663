# services/sme/engine: the Structure-Mapping Engine (issue 7). It matches two
# cases of facts and knows nothing of rooms, regions or LCM.
#   cdsr_sme          the engine; sme.h is its one public header
#   cdsr-match        match two case files from the command line
#   cdsr-bench-sme    the engine's benchmarks (make bench)
SME_SRCS := services/sme/engine/sme_case.c services/sme/engine/sme_parse.c services/sme/engine/sme_vocab.c \
            services/sme/engine/sme_match.c services/sme/engine/sme_rank.c services/sme/engine/sme_merge.c \
            services/sme/engine/sme_result.c services/sme/engine/sme_sig.c
$(eval $(call library,cdsr_sme,$(SME_SRCS)))
$(eval $(call program,cdsr-match,services/sme/engine/match_main.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
$(eval $(call program,cdsr-bench-sme,services/sme/engine/bench_sme.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-sme
