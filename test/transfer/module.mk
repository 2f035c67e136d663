# Tests of region transfer, the case library and cdsr-sme (issue 8).
$(eval $(call unit_test,transfer-poly,test/transfer/test_poly.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
$(eval $(call unit_test,library,test/transfer/test_library.c,$(LIBRARY_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
$(eval $(call unit_test,transfer,test/transfer/test_transfer.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
$(eval $(call integration_test,teach-restart,test/transfer/teach_restart.sh))
$(eval $(call unit_test,query-msg,test/transfer/test_msg.c tools/query/query_json.c,$(LIB_cdsr_casemsg) $(LIBRARY_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
$(eval $(call integration_test,e2e-classroom,test/transfer/e2e_classroom.sh))
$(eval $(call unit_test,orient,test/transfer/test_orient.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS) -lm))
$(eval $(call unit_test,transfer-choose,test/transfer/test_choose.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS) -lm))
$(eval $(call unit_test,transfer-combine,test/transfer/test_combine.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS) -lm))
$(eval $(call integration_test,library-fresh,test/transfer/library_fresh.sh))
$(eval $(call integration_test,library-drawings,test/transfer/library_drawings.sh))
$(eval $(call unit_test,encode,test/transfer/test_encode.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS) -lm))
$(eval $(call integration_test,draw-teach,test/transfer/draw_teach.sh))
# Issue 23 item 7: a perceived room's answer is independent of fact order and names (makes its
# target as the evaluation does, so it links what cdsr-eval links).
$(eval $(call unit_test,transfer-invariance,test/transfer/test_invariance.c test/transfer/perceived.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))
# Which way the desks face tells a perceived room's front from its back.
$(eval $(call unit_test,transfer-facing,test/transfer/test_facing.c test/transfer/perceived.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))
$(eval $(call unit_test,orient-skeleton,test/transfer/test_orient_skeleton.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))
$(eval $(call unit_test,retrieve,test/transfer/test_retrieve.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS) -lm))
$(eval $(call integration_test,retrieve-sme,test/transfer/retrieve_sme.sh))
# cdsr-sme gives back its matches' freed memory when requests stop.
$(eval $(call integration_test,sme-idle,test/transfer/sme_idle.sh))
