# Unit tests of lib/ (cdsr_core).
$(eval $(call unit_test,geom,test/core/test_geom.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,case,test/core/test_case.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,centroids,test/core/test_centroids.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,case_pack,test/core/test_case_pack.c,$(LIB_cdsr_core),-lm))
$(eval $(call unit_test,anchor_derived,test/core/test_anchor_derived.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,json,test/core/test_json.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,file,test/core/test_file.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,heap,test/core/test_heap.c,$(LIB_cdsr_core)))
$(eval $(call unit_test,outline,test/core/test_outline.c,$(LIB_cdsr_core),-lm))
$(eval $(call unit_test,runtime,test/core/test_runtime.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
$(eval $(call unit_test,wire,test/core/test_wire.c,$(SERVICE_LIBS),$(SERVICE_LDFLAGS)))
# The layout of the module.mk files and the libraries' exported names (no bus).
$(eval $(call integration_test,layout,test/core/layout.sh))
