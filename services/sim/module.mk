# services/sim: cdsr-sim, the Box2D laser, odometry and recogniser simulator.
#   cdsr_sim          the simulator as a library (no LCM); Box2D only in b2.cpp
#   cdsr-sim          the LCM process (main.c)
#   cdsr-bench-sim    scan rate against a bare Box2D ray-cast loop
SIM_SRCS := services/sim/sim.c services/sim/sensors.c services/sim/tour.c \
            services/sim/rng.c services/sim/b2.cpp
$(eval $(call library,cdsr_sim,$(SIM_SRCS)))
SIM_LDFLAGS := -lbox2d

$(eval $(call program,cdsr-bench-sim,services/sim/bench_sim.c,$(LIB_cdsr_sim) $(LIB_cdsr_core),$(SIM_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-sim

$(eval $(call program,cdsr-sim,services/sim/main.c,$(LIB_cdsr_sim) $(SERVICE_LIBS),$(SIM_LDFLAGS) $(SERVICE_LDFLAGS)))
