# Integration tests over a real LCM bus: real processes, started by the launcher.
$(eval $(call integration_test,pipeline,test/integration/pipeline.sh))
$(eval $(call integration_test,spy,test/integration/spy.sh))
$(eval $(call integration_test,query-e2e,test/integration/query_e2e.sh))
$(eval $(call integration_test,slam-replay,test/integration/slam_replay.sh))
# Issue 18 D1: crafted and random messages to every receiver (wire.sh).
$(eval $(call program,cdsr-wire-send,test/integration/wire_send.c,$(LIB_cdsr_bus) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call integration_test,wire,test/integration/wire.sh))
