# cdsr-render: the overlay file readers, and pixels of a rendered world.
$(eval $(call unit_test,render,test/render/test_render.c,$(LIB_cdsr_render) $(LIB_cdsr_core),$(RENDER_LDFLAGS)))
