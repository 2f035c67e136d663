# Unit tests of cdsr_slam (services/slam).
$(eval $(call unit_test,slam,test/slam/test_slam.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
