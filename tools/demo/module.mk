# make demo: the main job (tools/demo/cdsr-demo), and cdsr-score, which it
# (tools/eval is included after this file, so its library is named by path.)
# uses to judge each answer against the room's annotations.
$(eval $(call program,cdsr-score,tools/demo/cdsr-score.c,$(LIB_cdsr_overlap) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))

demo: deps
	@$(MAKE) --no-print-directory $(BUILD_JOBS) all
	@tools/demo/cdsr-demo
