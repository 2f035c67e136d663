# tools/eval: cdsr-eval, the paper's Tables 1 and 2 on our dataset.
#   cdsr_eval          statistics, tables and report formats (no CGAL)
#   cdsr_eval_protocol map sources (truth, sim -> SLAM in process), the protocol, figures
#   cdsr-eval          the program; `make eval` runs it on both map sources
EVAL_REPORT_SRCS := tools/eval/stats.c tools/eval/results.c tools/eval/paper.c tools/eval/report.c
$(eval $(call library,cdsr_eval,$(EVAL_REPORT_SRCS)))

EVAL_PROTOCOL_SRCS := tools/eval/source.c tools/eval/pipeline.c tools/eval/rooms.c tools/eval/bases.c tools/eval/protocol.c tools/eval/figure.c tools/eval/macfac.c \
                      tools/eval/png_stack.cpp
$(eval $(call library,cdsr_eval_protocol,$(EVAL_PROTOCOL_SRCS)))

# tools/render is included after this file, so its library is named by
# path here (the library macro's naming rule).
EVAL_LIBS := $(LIB_cdsr_eval_protocol) $(LIB_cdsr_eval) \
             $(TRANSFER_LIBS) \
             $(LIB_cdsr_qsr) $(LIB_cdsr_sim) $(LIB_cdsr_slam) $(BUILD)/lib/libcdsr_render.a $(LIB_cdsr_core)
EVAL_LDFLAGS := $(OVERLAP_LDFLAGS) -lbox2d -lz -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
$(OBJ)/tools/eval/png_stack.o: CXXFLAGS += -I/usr/include/opencv4
$(eval $(call program,cdsr-eval,tools/eval/main.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))

$(eval $(call program,cdsr-bench-eval,tools/eval/bench_eval.c,$(EVAL_LIBS),$(EVAL_LDFLAGS)))

# cdsr-slam-eval: a SLAM run's accuracy on a simulated tour; --run drives the
# tour with this directory's in-process sim -> SLAM source, so it lives here,
# above the services it measures.
$(eval $(call program,cdsr-slam-eval,tools/eval/slam_eval.c,$(LIB_cdsr_eval_protocol) $(LIB_cdsr_sim) \
  $(LIB_cdsr_slam) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) -lbox2d -lz))
BENCHES += $(BIN)/cdsr-bench-eval

# make eval: both map sources, tables on stdout, JSON, CSV, Markdown and
# figures under build/eval/, then the README's results section. The
# pipeline run (the long one: a simulated tour per room) builds its maps on
# two threads and runs beside the truth run; each one's tables go to
# build/eval/SOURCE.txt and are printed when both are done. The main runs
# teach every base's regions by hand and from its annotators' drawings, as
# data/library does (cdsr-eval's default, --taught-from both); each source
# runs again taught from drawings only (SOURCE-drawing.*) and by hand only
# (SOURCE-hand.*), the README's "taught by hand, from a drawing, and both"
# tables.
EVAL_OUT := $(BUILD)/eval
EVAL_ARGS = --json $(EVAL_OUT)/$$s.json --csv $(EVAL_OUT)/$$s.csv --markdown $(EVAL_OUT)/$$s.md \
            --figures $(EVAL_OUT)/figures-$$s --case-out $(EVAL_OUT)/cases-$$s
EVAL_HAND_ARGS = --taught-from hand --quiet --json $(EVAL_OUT)/$$s-hand.json --csv $(EVAL_OUT)/$$s-hand.csv
EVAL_DRAWING_ARGS = --taught-from drawing --quiet --json $(EVAL_OUT)/$$s-drawing.json --csv $(EVAL_OUT)/$$s-drawing.csv
eval: all $(BIN)/cdsr-eval
	@mkdir -p $(EVAL_OUT)
	@rm -rf $(EVAL_OUT)/figures-truth $(EVAL_OUT)/figures-pipeline
	@start=$$(date +%s); \
	( s=pipeline; $(BIN)/cdsr-eval --source pipeline --jobs 2 $(EVAL_ARGS) > $(EVAL_OUT)/pipeline.txt && \
	  $(BIN)/cdsr-eval --source pipeline --jobs 2 $(EVAL_DRAWING_ARGS) > $(EVAL_OUT)/pipeline-drawing.txt && \
	  $(BIN)/cdsr-eval --source pipeline --jobs 2 $(EVAL_HAND_ARGS) > $(EVAL_OUT)/pipeline-hand.txt ) & pid=$$!; \
	s=truth; $(BIN)/cdsr-eval --source truth --quiet $(EVAL_ARGS) > $(EVAL_OUT)/truth.txt && \
	  $(BIN)/cdsr-eval --source truth $(EVAL_DRAWING_ARGS) > $(EVAL_OUT)/truth-drawing.txt && \
	  $(BIN)/cdsr-eval --source truth $(EVAL_HAND_ARGS) > $(EVAL_OUT)/truth-hand.txt; rt=$$?; \
	wait $$pid; rp=$$?; \
	for s in truth pipeline; do echo; echo "== cdsr-eval --source $$s"; cat $(EVAL_OUT)/$$s.txt; done; \
	echo; echo "make eval: both sources, taught both ways, from drawings and by hand, in $$(( $$(date +%s) - start )) s; outputs in $(EVAL_OUT)/"; \
	test $$rt = 0 && test $$rp = 0
	@tools/eval/readme-results --eval $(EVAL_OUT)
