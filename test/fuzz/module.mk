# libFuzzer targets, built with clang-14 (Debian: clang-14 libfuzzer-14-dev,
# `tools/cdsr-deps --fuzz` installs them): not part of `make all` or
# `make test`, since gcc builds everything else.
#
#   make fuzz                 every target for FUZZ_SECONDS (default 60) each
#   make fuzz-NAME            one: fuzz-world, or fuzz-TYPE for each received
#                             message type (fuzz-laser, fuzz-map, ...)
#   make fuzz-build           build them all, run none
#
# A corpus grows in build/fuzz/corpus-NAME; a finding is written to
# build/fuzz/NAME-crash-* (or -leak-*, -oom-*, -timeout-*) and fails the
# target.
FUZZ_CC := clang-14
FUZZ_DIR := build/fuzz
FUZZ_SECONDS ?= 60
FUZZ_CFLAGS := -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
               -fno-omit-frame-pointer $(CPPFLAGS) $(PKG_CFLAGS)
# -rss_limit_mb: a decode that allocated what a count claims would pass 2 GB.
FUZZ_RUN_FLAGS := -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1
FUZZ_NAMES :=

# Every type a process receives (README's channel table), as TYPE:VALIDATOR.
FUZZ_MSGS := laser_t:laser pose_t:pose detections_t:detections map_msg_t:map qsr_case_t:qsr_case \
             region_query_t:region_query region_teach_t:region_teach region_result_t:region_result \
             sim_cmd_t:sim_cmd sim_status_t:sim_status status_t:status ping_t:ping

# Writes a valid example of a type as a seed (gcc, like the programs).
$(eval $(call program,cdsr-fuzz-seed,test/fuzz/seed.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))

# $(call fuzz_run,NAME,TYPE): run build/fuzz/fuzz-NAME on its corpus, seeded
# with a valid TYPE.
define fuzz_run
.PHONY: fuzz-$(1)
fuzz-$(1): $(FUZZ_DIR)/fuzz-$(1) $(BIN)/cdsr-fuzz-seed
	@mkdir -p $(FUZZ_DIR)/corpus-$(1)
	$(BIN)/cdsr-fuzz-seed $(2) $(FUZZ_DIR)/corpus-$(1)/seed-valid
	cd $(FUZZ_DIR) && ./fuzz-$(1) $(FUZZ_RUN_FLAGS) -artifact_prefix=./$(1)- corpus-$(1)
endef

# What every message target shares, compiled once.
FUZZ_MSG_SRCS := lib/wire.c lib/validate.c lib/geom.c $(LCM_C_SRCS)
FUZZ_MSG_OBJS := $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(FUZZ_MSG_SRCS))
$(FUZZ_DIR)/obj/%.o: %.c $(LCM_C_HEADERS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -c $< -o $@

define fuzz_msg
FUZZ_NAMES += $(2)
$(FUZZ_DIR)/fuzz-$(2): test/fuzz/fuzz_msg.c $(FUZZ_MSG_OBJS)
	@mkdir -p $$(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -DFUZZ_TYPE=cdsr_$(1) -DFUZZ_VALIDATE=cdsr_validate_$(2) \
	    test/fuzz/fuzz_msg.c $(FUZZ_MSG_OBJS) -o $$@ $(PKG_LIBS) -lm
$(call fuzz_run,$(2),cdsr_$(1))
endef
$(foreach m,$(FUZZ_MSGS),$(eval $(call fuzz_msg,$(word 1,$(subst :, ,$(m))),$(word 2,$(subst :, ,$(m))))))

# The same targets as gcc replays, from the same sources (no libFuzzer):
# `make all` builds $(BIN)/cdsr-fuzz-replay-NAME and test/fuzz/replay.sh runs
# each on its type's valid example and every truncation of it. clang is not
# part of `make test`; without these a target that no longer links (as when
# lib/validate.c came to need lib/geom.c) went unseen.
FUZZ_REPLAYS :=
define fuzz_replay
FUZZ_REPLAYS += $(BIN)/cdsr-fuzz-replay-$(2)
$(BIN)/cdsr-fuzz-replay-$(2): test/fuzz/fuzz_msg.c $(call objs,$(FUZZ_MSG_SRCS)) $(wildcard lib/*.h)
	@mkdir -p $$(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -DCDSR_FUZZ_STDIN -DFUZZ_TYPE=cdsr_$(1) -DFUZZ_VALIDATE=cdsr_validate_$(2) \
	    test/fuzz/fuzz_msg.c $(call objs,$(FUZZ_MSG_SRCS)) -o $$@ $(LDFLAGS) $(PKG_LIBS) -lm
endef
$(foreach m,$(FUZZ_MSGS),$(eval $(call fuzz_replay,$(word 1,$(subst :, ,$(m))),$(word 2,$(subst :, ,$(m))))))
ALL_PROGRAMS += $(FUZZ_REPLAYS)
$(eval $(call integration_test,fuzz-replay,test/fuzz/replay.sh))

# The world-file and type-library readers (lib/world*.c), seeded with the
# good and broken test files and every shipped world; run from the checkout
# for data/types.txt. build/fuzz/fuzz-world-stdin is the same target
# reading stdin or files, built with gcc (for AFL, or to replay a finding).
FUZZ_NAMES += world
FUZZ_WORLD_SRCS := test/fuzz/fuzz_world.c lib/geom.c lib/anchor.c $(wildcard lib/world*.c)
$(FUZZ_DIR)/fuzz-world: $(FUZZ_WORLD_SRCS) $(wildcard lib/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -o $@ $(FUZZ_WORLD_SRCS) -lm
$(FUZZ_DIR)/fuzz-world-stdin: $(FUZZ_WORLD_SRCS) $(wildcard lib/*.h)
	@mkdir -p $(@D)
	$(CC) -std=c11 -g -O1 -DCDSR_FUZZ_STDIN -fsanitize=address,undefined $(CPPFLAGS) -o $@ $(FUZZ_WORLD_SRCS) -lm
.PHONY: fuzz-world
fuzz-world: $(FUZZ_DIR)/fuzz-world
	@mkdir -p $(FUZZ_DIR)/corpus-world
	$(FUZZ_DIR)/fuzz-world $(FUZZ_RUN_FLAGS) -max_len=8192 -timeout=10 -dict=test/fuzz/world.dict \
	    -artifact_prefix=$(FUZZ_DIR)/world- $(FUZZ_DIR)/corpus-world test/world/good test/world/broken data/worlds

.PHONY: fuzz fuzz-build fuzz-deps
fuzz-deps:
	@tools/cdsr-deps --fuzz
fuzz-build: fuzz-deps $(addprefix $(FUZZ_DIR)/fuzz-,$(FUZZ_NAMES))
fuzz: fuzz-build
	@for n in $(FUZZ_NAMES); do $(MAKE) --no-print-directory fuzz-$$n || exit 1; done
