# cdsr-query, cdsr-library and the query benchmark (issue 8); the libraries
# they link (cdsr_library, cdsr_casemsg) are services/sme/module.mk's,
# included before this file.
#
#   cdsr-query        the command line
#   cdsr-library      builds a library from world files (make library)
#   cdsr-bench-query  query and bare LCM round trips over a real bus
$(eval $(call program,cdsr-query,tools/query/cdsr-query.c tools/query/query_json.c,$(LIB_cdsr_casemsg) $(LIBRARY_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
$(eval $(call program,cdsr-library,tools/query/cdsr-library.c,$(LIBRARY_LIBS) $(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
$(eval $(call program,cdsr-bench-query,tools/query/bench_query.c tools/query/bench_room.c,$(LIB_cdsr_casemsg) $(LIBRARY_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-query

# make library: the shipped library, from every world's true geometry and
# taught regions. LIBRARY_EXCLUDE names worlds (file names without
# .world) left out, e.g. a demo's room. The directory is rebuilt whole.
LIBRARY_DIR ?= data/library
LIBRARY_EXCLUDE ?=
library: $(BIN)/cdsr-library
	$(BIN)/cdsr-library --out $(LIBRARY_DIR) $(addprefix --exclude ,$(LIBRARY_EXCLUDE)) \
	    $(sort $(wildcard data/worlds/*.world))
