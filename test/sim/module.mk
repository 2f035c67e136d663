# Unit tests of services/sim (the cdsr_sim library, no LCM).
$(eval $(call unit_test,sim,test/sim/test_sim.c test/sim/fixture.c,$(LIB_cdsr_sim) $(LIB_cdsr_core),-lbox2d))

# The bus test: cdsr-sim against a probe that listens and acknowledges.
$(eval $(call program,cdsr-sim-probe,test/sim/probe.c,$(LIB_cdsr_lcmtypes),$(SERVICE_LDFLAGS)))
$(eval $(call integration_test,sim-bus,test/sim/sim_bus.sh))
