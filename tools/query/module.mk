# Region transfer, the case library, cdsr-sme, cdsr-query (issue 8).
# Kept here, not in services/sme/module.mk (the SME engine's), so each has
# its own file; tools/*/module.mk are included after services/*/module.mk,
# so the SME and QSR libraries are defined by now.
#
#   cdsr_library      the case library and the transfer's geometry (no LCM, no SME)
#   cdsr_transfer     region transfer over SME (no LCM)
#   cdsr-sme          the LCM process: QSR_CASE, REGION_QUERY, REGION_TEACH -> REGION_RESULT
#   cdsr-query        the command line
#   cdsr-library      builds a library from world files (make library)
#   cdsr-bench-query  query and bare LCM round trips over a real bus
LIBRARY_SRCS := services/sme/library.c services/sme/library_write.c services/sme/library_fact.c \
                services/sme/transfer_poly.c
$(eval $(call library,cdsr_library,$(LIBRARY_SRCS)))
