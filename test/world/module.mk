# The world-file parser (lib/world*.c): good files, the broken-file corpus,
# the type library, and every room in data/worlds.
$(eval $(call unit_test,world,test/world/test_world.c,$(LIB_cdsr_core)))

# Its fuzz target, test/fuzz/fuzz_world.c, is built by test/fuzz/module.mk.

$(eval $(call program,cdsr-bench-world,test/world/bench_world.c,$(LIB_cdsr_core)))
BENCHES += $(BIN)/cdsr-bench-world
