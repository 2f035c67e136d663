# cdsr-qsr: map -> case of qualitative facts. The library has no LCM; CGAL
# lives only in qsr_cgal.cpp (one heavy translation unit).
QSR_SRCS := services/qsr/qsr.c services/qsr/qsr_groups.c services/qsr/qsr_relation.c services/qsr/qsr_room.c services/qsr/qsr_frame.c services/qsr/qsr_rows.c services/qsr/qsr_teach.c services/qsr/qsr_cgal.cpp
$(eval $(call library,cdsr_qsr,$(QSR_SRCS)))
QSR_LDFLAGS := -lgmp -lmpfr

$(eval $(call program,cdsr-qsr,services/qsr/main.c,$(LIB_cdsr_qsr) $(SERVICE_LIBS),$(SERVICE_LDFLAGS) $(QSR_LDFLAGS)))

$(eval $(call program,cdsr-bench-qsr,services/qsr/bench.c,$(LIB_cdsr_qsr) $(LIB_cdsr_core),$(QSR_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-qsr
