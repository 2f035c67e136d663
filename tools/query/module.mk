# cdsr-query, cdsr-library and the query benchmark (issue 8); the libraries
# they link (cdsr_library, cdsr_casemsg) are services/sme/module.mk's,
# included before this file.
#
#   cdsr-query        the command line
#   cdsr-library      builds a library from world files (make library)
#   cdsr-bench-query  query and bare LCM round trips over a real bus
$(eval $(call program,cdsr-query,tools/query/cdsr-query.c tools/query/query_json.c,$(LIB_cdsr_casemsg) $(LIBRARY_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
$(eval $(call program,cdsr-library,tools/query/cdsr-library.c,$(TRANSFER_LIBS) $(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
$(eval $(call program,cdsr-bench-query,tools/query/bench_query.c tools/query/bench_room.c tools/query/bench_bus.c,$(LIB_cdsr_casemsg) $(LIBRARY_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-query

# make library: the shipped library, from every world's true geometry and
# taught regions. LIBRARY_EXCLUDE names worlds (file names without
# .world) left out, e.g. a demo's room. The directory is rebuilt whole.
LIBRARY_DIR ?= data/library
LIBRARY_EXCLUDE ?=
library: $(BIN)/cdsr-library
	$(BIN)/cdsr-library --out $(LIBRARY_DIR) --with-annotations --quiet $(addprefix --exclude ,$(LIBRARY_EXCLUDE)) \
	    $(sort $(wildcard data/worlds/*.world))

# cdsr-bench-first: first answers through the bus, with the dataset's library
# and the generated 1,000-room one (issue 19).
$(eval $(call program,cdsr-bench-first,tools/query/bench_first.c tools/query/bench_bus.c,$(LIB_cdsr_casemsg) $(TRANSFER_LIBS) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(OVERLAP_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-first

# make gen-libraries: libraries of 100 and 1,000 varied rooms under
# build/gen/ (tools/dataset/gen_library.py; not committed), which `make
# bench` uses. A world whose variant cdsr-library refuses is named on stderr
# and left out. They are remade when cdsr-library is (its cases are what
# cdsr-qsr extracts, which changes with it).
GEN_LIBRARIES := $(BUILD)/gen/library-100 $(BUILD)/gen/library-1000
BENCH_DATA += $(GEN_LIBRARIES)
.PHONY: gen-libraries
gen-libraries: $(GEN_LIBRARIES)
$(BUILD)/gen/library-%: tools/dataset/gen_library.py tools/dataset/room.py $(wildcard data/worlds/*.world) $(BIN)/cdsr-library
	tools/dataset/gen_library.py --count $* --out $(BUILD)/gen/worlds-$*
	$(BIN)/cdsr-library --quiet --with-annotations --out $@.tmp $(BUILD)/gen/worlds-$*/*.world || true
	rm -rf $@ && mv $@.tmp $@
