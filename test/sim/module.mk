# Unit tests of services/sim (the cdsr_sim library, no LCM).
$(eval $(call unit_test,sim,test/sim/test_sim.c test/sim/fixture.c,$(LIB_cdsr_sim) $(LIB_cdsr_core),-lbox2d))
