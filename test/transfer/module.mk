# Tests of region transfer, the case library and cdsr-sme (issue 8).
$(eval $(call unit_test,transfer-poly,test/transfer/test_poly.c,$(LIB_cdsr_library) $(LIB_cdsr_core)))
$(eval $(call unit_test,library,test/transfer/test_library.c,$(LIB_cdsr_library) $(LIB_cdsr_core)))
$(eval $(call unit_test,transfer,test/transfer/test_transfer.c,$(TRANSFER_LIBS) $(LIB_cdsr_core)))
$(eval $(call integration_test,teach-restart,test/transfer/teach_restart.sh))
$(eval $(call unit_test,query-msg,test/transfer/test_msg.c tools/query/query_json.c,$(LIB_cdsr_casemsg) $(LIB_cdsr_library) $(LIB_cdsr_core)))
$(eval $(call integration_test,e2e-classroom,test/transfer/e2e_classroom.sh))
$(eval $(call unit_test,orient,test/transfer/test_orient.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),-lm))
$(eval $(call unit_test,transfer-choose,test/transfer/test_choose.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),-lm))
