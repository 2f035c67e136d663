# tools/eval: cdsr-eval, the paper's Tables 1 and 2 on our dataset.
#   cdsr_eval_overlap  exact polygon overlap (CGAL, the module's only C++)
EVAL_OVERLAP_SRCS := tools/eval/overlap.cpp
$(eval $(call library,cdsr_eval_overlap,$(EVAL_OVERLAP_SRCS)))
EVAL_CGAL_LDFLAGS := -lgmp -lmpfr
#   cdsr_eval          statistics, tables and report formats (no CGAL)
EVAL_REPORT_SRCS := tools/eval/stats.c tools/eval/results.c tools/eval/paper.c tools/eval/report.c
$(eval $(call library,cdsr_eval,$(EVAL_REPORT_SRCS)))
