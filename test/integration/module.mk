# Integration tests over a real LCM bus: real processes, started by the launcher.
$(eval $(call integration_test,pipeline,test/integration/pipeline.sh))
$(eval $(call integration_test,spy,test/integration/spy.sh))
$(eval $(call integration_test,query-e2e,test/integration/query_e2e.sh))
$(eval $(call integration_test,slam-replay,test/integration/slam_replay.sh))
$(eval $(call integration_test,hosts,test/integration/hosts.sh))
