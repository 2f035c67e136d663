# Integration tests over a real LCM bus: real processes, started by the launcher.
$(eval $(call integration_test,pipeline,test/integration/pipeline.sh))
$(eval $(call integration_test,spy,test/integration/spy.sh))
$(eval $(call integration_test,query-e2e,test/integration/query_e2e.sh))
$(eval $(call integration_test,slam-replay,test/integration/slam_replay.sh))
$(eval $(call integration_test,supervise,test/integration/supervise.sh))
$(eval $(call integration_test,help,test/integration/help.sh))
$(eval $(call integration_test,query-cli,test/integration/query_cli.sh))
$(eval $(call integration_test,slam-resume,test/integration/slam_resume.sh))
