# Unit tests of tools/eval.
$(eval $(call unit_test,eval-overlap,test/eval/test_overlap.c,$(LIB_cdsr_eval_overlap) $(LIB_cdsr_core),$(EVAL_CGAL_LDFLAGS)))
$(eval $(call unit_test,eval-report,test/eval/test_report.c,$(LIB_cdsr_eval) $(LIB_cdsr_core)))
