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
$(eval $(call library,cdsr_transfer,services/sme/transfer.c services/sme/transfer_cache.c services/sme/transfer_choose.c services/sme/transfer_content.c services/sme/orient.c))
# cdsr_case_t <-> cdsr_qsr_case_t and fact text <-> cdsr_fact_t (LCM types, no bus)
$(eval $(call library,cdsr_casemsg,services/sme/transfer_msg.c))

TRANSFER_LIBS := $(LIB_cdsr_transfer) $(LIB_cdsr_library) $(LIB_cdsr_sme)

$(eval $(call program,cdsr-sme,services/sme/main.c,$(LIB_cdsr_casemsg) $(TRANSFER_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call program,cdsr-query,tools/query/cdsr-query.c tools/query/query_json.c,$(LIB_cdsr_casemsg) $(LIB_cdsr_library) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call program,cdsr-library,tools/query/cdsr-library.c,$(LIB_cdsr_library) $(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
$(eval $(call program,cdsr-bench-query,tools/query/bench_query.c tools/query/bench_room.c,$(LIB_cdsr_casemsg) $(LIB_cdsr_library) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-query

# make library: the shipped library, from every world's true geometry and
# taught regions. LIBRARY_EXCLUDE names worlds (file names without
# .world) left out, e.g. a demo's room. The directory is rebuilt whole.
LIBRARY_DIR ?= data/library
LIBRARY_EXCLUDE ?=
library: $(BIN)/cdsr-library
	$(BIN)/cdsr-library --out $(LIBRARY_DIR) $(addprefix --exclude ,$(LIBRARY_EXCLUDE)) \
	    $(sort $(wildcard data/worlds/*.world))
$(eval $(call program,cdsr-bench-transfer,services/sme/bench_transfer.c,$(TRANSFER_LIBS) $(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-transfer
