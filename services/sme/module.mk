# services/sme: cdsr-sme, the region service, on three floors of its own:
#   engine/    the Structure-Mapping Engine (cdsr_sme), cdsr-match
#   library/   the case library (cdsr_library)
#   transfer/  region transfer over the engine and the library (cdsr_transfer)
# and here, on top of them:
#   cdsr_casemsg  cdsr_case_t <-> cdsr_qsr_case_t, fact text <-> cdsr_fact_t (LCM types, no bus)
#   cdsr-sme      the LCM process: QSR_CASE, REGION_QUERY, REGION_TEACH -> REGION_RESULT
# Order matters: a floor names the libraries of the ones below it.
include services/sme/engine/module.mk services/sme/library/module.mk services/sme/transfer/module.mk

$(eval $(call library,cdsr_casemsg,services/sme/transfer_msg.c))
$(eval $(call program,cdsr-sme,services/sme/main.c,$(LIB_cdsr_casemsg) $(TRANSFER_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
