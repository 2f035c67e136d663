# Unit tests of tools/eval.
$(eval $(call unit_test,eval-overlap,test/eval/test_overlap.c,$(LIB_cdsr_overlap) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
$(eval $(call unit_test,eval-report,test/eval/test_report.c,$(LIB_cdsr_eval) $(LIB_cdsr_core)))
# The protocol links what cdsr-eval links (EVAL_LIBS, tools/eval/module.mk).
$(eval $(call unit_test,eval-protocol,test/eval/test_protocol.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))
$(eval $(call integration_test,eval,test/eval/eval.sh))
$(eval $(call program,cdsr-eval-grab-case,test/eval/grab_case.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call integration_test,eval-lcm,test/eval/eval_lcm.sh))
$(eval $(call integration_test,eval-live,test/eval/eval_live.sh))
