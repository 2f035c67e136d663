# Unit tests of cdsr_slam (services/slam).
$(eval $(call unit_test,slam,test/slam/test_slam.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))

# The bus test: bad messages counted, then a simulated tour and its accuracy.
$(eval $(call program,cdsr-slam-probe,test/slam/probe.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call integration_test,slam-bus,test/slam/slam_bus.sh))

# The recorded datasets (../shared/datasets, skipped when absent).
$(eval $(call unit_test,slam-datasets,test/slam/test_slam_datasets.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))

# The accuracy targets on simulated tours, sim and SLAM in one process.
$(eval $(call integration_test,slam-accuracy,test/slam/accuracy.sh))

# The SLAM's checkpoint journal: resume after a kill equals the whole run.
$(eval $(call unit_test,slam-checkpoint,test/slam/test_checkpoint.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
$(eval $(call unit_test,slam-scans-file,test/slam/test_scans_file.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
# cdsr-slam-noise's degradations of a log (services/slam/noise.h).
$(eval $(call unit_test,slam-noise,test/slam/test_slam_noise.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
# The keyframe pose graph (services/slam/graph.h) on a hand-made loop.
$(eval $(call unit_test,slam-graph,test/slam/test_slam_graph.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
# Re-anchoring the map on an optimised pose graph (EKF, point map, objects).
$(eval $(call unit_test,slam-reanchor,test/slam/test_slam_reanchor.c,$(LIB_cdsr_slam) $(LIB_cdsr_core),-lz))
