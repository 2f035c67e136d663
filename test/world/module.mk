# The world-file parser (lib/world*.c): good files, the broken-file corpus,
# the type library, and every room in data/worlds.
$(eval $(call unit_test,world,test/world/test_world.c,$(LIB_cdsr_core)))

# The fuzz target (test/fuzz/fuzz_world.c). `make fuzz-world` builds it with
# clang's libFuzzer, ASan and UBSan and runs it FUZZ_SECONDS (60) seconds on
# the good and broken files as seeds; findings land in build/fuzz/.
# `make build/fuzz/fuzz-world-stdin`: the same target reading stdin or files
# (for AFL, or to replay a finding with gcc).
FUZZ_WORLD_SRCS := test/fuzz/fuzz_world.c lib/geom.c lib/anchor.c $(wildcard lib/world*.c)
FUZZ_SECONDS ?= 60
build/fuzz/fuzz-world: $(FUZZ_WORLD_SRCS) $(wildcard lib/*.h)
	@mkdir -p $(@D)
	clang -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all $(CPPFLAGS) \
	  -o $@ $(FUZZ_WORLD_SRCS) -lm
build/fuzz/fuzz-world-stdin: $(FUZZ_WORLD_SRCS) $(wildcard lib/*.h)
	@mkdir -p $(@D)
	$(CC) -std=c11 -g -O1 -DCDSR_FUZZ_STDIN -fsanitize=address,undefined $(CPPFLAGS) -o $@ $(FUZZ_WORLD_SRCS) -lm
.PHONY: fuzz-world
fuzz-world: build/fuzz/fuzz-world
	@mkdir -p build/fuzz/corpus-world
	build/fuzz/fuzz-world -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 -rss_limit_mb=1024 \
	  -dict=test/fuzz/world.dict -artifact_prefix=build/fuzz/ -print_final_stats=1 \
	  build/fuzz/corpus-world test/world/good test/world/broken $(wildcard data/worlds)

$(eval $(call program,cdsr-bench-world,test/world/bench_world.c,$(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-world
