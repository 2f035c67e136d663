# Unit tests of lib/anchor (anchor functions) and services/qsr (cdsr_qsr).
$(eval $(call unit_test,anchor,test/qsr/test_anchor.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,qsr,test/qsr/test_qsr.c,$(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
$(eval $(call unit_test,case-msg,test/qsr/test_case_msg.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
