# The world-file parser (lib/world*.c): good files, the broken-file corpus,
# the type library, and every room in data/worlds.
$(eval $(call unit_test,world,test/world/test_world.c,$(LIB_cdsr_core)))
