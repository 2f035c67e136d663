# services/slam: the line-feature SLAM library (no LCM), its LCM process,
# the dataset replay and the benchmark.
SLAM_SRCS := services/slam/lines.c services/slam/slam.c services/slam/slam_keyframes.c services/slam/objects.c services/slam/icp.c \
             services/slam/ekf.cpp services/slam/scans_file.c services/slam/png.c services/slam/accuracy.c \
             services/slam/checkpoint.c \
             services/slam/noise.c services/slam/walls.c services/slam/graph.cpp
$(eval $(call library,cdsr_slam,$(SLAM_SRCS)))

$(eval $(call program,cdsr-slam-replay,services/slam/replay.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
$(eval $(call program,cdsr-slam-noise,services/slam/noisify.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
$(eval $(call program,cdsr-slam-ate,services/slam/ate.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
$(eval $(call program,cdsr-bench-slam,services/slam/bench.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
BENCHES += $(BIN)/cdsr-bench-slam

# The EKF's covariance update is a dense rank-k update: let the compiler use
# the machine's vector units for it (AVX2/FMA) when the building machine has
# them, which is where an embedded-style build runs; elsewhere plain -O3.
# -Wno-array-bounds: GCC 12 reports false out-of-bounds reads inside Eigen's
# AVX packet loads.
EKF_SIMD := $(shell grep -qw avx2 /proc/cpuinfo 2>/dev/null && grep -qw fma /proc/cpuinfo && echo -mavx2 -mfma)
$(OBJ)/services/slam/ekf.o: CXXFLAGS += -O3 $(EKF_SIMD) -Wno-array-bounds

$(eval $(call program,cdsr-slam,services/slam/main.c,$(LIB_cdsr_slam) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) -lz))
