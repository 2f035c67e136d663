# Unit tests of the Structure-Mapping Engine (issue 7).
$(eval $(call unit_test,sme,test/sme/test_sme.c,$(LIB_cdsr_sme) $(LIB_cdsr_core)))
$(eval $(call integration_test,sme-match,test/sme/match_cli.sh))
