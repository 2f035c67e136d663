# Unit tests of lib/anchor (anchor functions) and services/qsr (cdsr_qsr).
$(eval $(call unit_test,anchor,test/qsr/test_anchor.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,qsr,test/qsr/test_qsr.c,$(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
$(eval $(call unit_test,case-msg,test/qsr/test_case_msg.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))

# The bus test: cdsr-qsr against a probe that publishes MAP and checks QSR_CASE.
$(eval $(call program,cdsr-qsr-probe,test/qsr/probe.c,$(LIB_cdsr_qsr) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(QSR_LDFLAGS)))
$(eval $(call integration_test,qsr-bus,test/qsr/qsr_bus.sh))
$(eval $(call unit_test,qsr-rows,test/qsr/test_qsr_rows.c,$(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
