# Integration tests over a real LCM bus: real processes, started by the launcher.
$(eval $(call integration_test,pipeline,test/integration/pipeline.sh))
$(eval $(call integration_test,spy,test/integration/spy.sh))
$(eval $(call integration_test,query-e2e,test/integration/query_e2e.sh))
$(eval $(call integration_test,slam-replay,test/integration/slam_replay.sh))
$(eval $(call integration_test,supervise,test/integration/supervise.sh))
$(eval $(call integration_test,help,test/integration/help.sh))
$(eval $(call integration_test,query-cli,test/integration/query_cli.sh))
$(eval $(call integration_test,slam-resume,test/integration/slam_resume.sh))
$(eval $(call integration_test,hosts,test/integration/hosts.sh))
# Issue 18 D1: crafted and random messages to every receiver (wire.sh).
$(eval $(call program,cdsr-wire-send,test/integration/wire_send.c,$(LIB_cdsr_bus) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call integration_test,wire,test/integration/wire.sh))
$(eval $(call integration_test,slam-pulse,test/integration/slam_pulse.sh))
