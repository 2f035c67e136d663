# tools/: programs for people and scripts around the pipeline.
BUS_TOOL_SRCS := tools/bus/channels.c
$(eval $(call library,cdsr_bus,$(BUS_TOOL_SRCS)))
$(eval $(call program,cdsr-status,tools/bus/cdsr-status.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call program,cdsr-logcheck,tools/bus/cdsr-logcheck.c,$(LIB_cdsr_bus) $(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
