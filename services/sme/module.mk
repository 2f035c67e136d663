# services/sme: the Structure-Mapping Engine (issue 7) and, below it, the
# case library, region transfer and cdsr-sme (issue 8).
#
#   cdsr_sme          the engine (no LCM)
#   cdsr_library      the case library and the transfer's geometry (no LCM, no SME; its clip
#                     is lib/overlap's: link LIBRARY_LIBS and OVERLAP_LDFLAGS)
#   cdsr_transfer     region transfer over SME (no LCM)
#   cdsr_casemsg      cdsr_case_t <-> cdsr_qsr_case_t and fact text <-> cdsr_fact_t (LCM types, no bus)
#   cdsr-sme          the LCM process: QSR_CASE, REGION_QUERY, REGION_TEACH -> REGION_RESULT
#   cdsr-match, cdsr-bench-sme, cdsr-bench-transfer

# --- the engine: library cdsr_sme (no LCM), cdsr-match, cdsr-bench-sme ---
SME_SRCS := services/sme/sme_case.c services/sme/sme_match.c services/sme/sme_merge.c services/sme/sme_result.c services/sme/sme_sig.c
$(eval $(call library,cdsr_sme,$(SME_SRCS)))
$(eval $(call program,cdsr-match,services/sme/match_main.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
$(eval $(call program,cdsr-bench-sme,services/sme/bench_sme.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-sme

# --- the case library, region transfer and cdsr-sme ---
LIBRARY_SRCS := services/sme/library.c services/sme/library_write.c services/sme/library_fact.c \
                services/sme/transfer_poly.c services/sme/encode.c services/sme/encode_world.c
$(eval $(call library,cdsr_library,$(LIBRARY_SRCS)))
LIBRARY_LIBS := $(LIB_cdsr_library) $(LIB_cdsr_overlap)
TRANSFER_SRCS := services/sme/transfer.c services/sme/transfer_cache.c services/sme/transfer_choose.c \
                 services/sme/transfer_kinds.c services/sme/transfer_fallback.c \
                 services/sme/transfer_content.c services/sme/orient.c services/sme/retrieve.c
$(eval $(call library,cdsr_transfer,$(TRANSFER_SRCS)))
# The matches run on threads: no frame here over 16 KB (the Makefile's
# stack-usage check, which covers services/sme).
$(eval $(call library,cdsr_casemsg,services/sme/transfer_msg.c))

TRANSFER_LIBS := $(LIB_cdsr_transfer) $(LIB_cdsr_sme) $(LIBRARY_LIBS)

$(eval $(call program,cdsr-sme,services/sme/main.c,$(LIB_cdsr_casemsg) $(TRANSFER_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
$(eval $(call program,cdsr-bench-transfer,services/sme/bench_transfer.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-transfer
