# services/sme/transfer: region transfer (issue 8): a taught region carried
# into a new room through SME's mapping, the base chosen, the polygon
# clipped to the room. No LCM; transfer.h is its public header.
#   cdsr_transfer        the transfer, its cache, orientations and geometry, the
#                        kinds and fallbacks, MAC/FAC retrieval, the encoding of a drawing
#   cdsr-bench-transfer  its benchmarks (make bench)
TRANSFER_SRCS := services/sme/transfer/transfer.c services/sme/transfer/transfer_plan.c \
                 services/sme/transfer/transfer_variant.c services/sme/transfer/transfer_result.c \
                 services/sme/transfer/transfer_cache.c \
                 services/sme/transfer/transfer_choose.c services/sme/transfer/transfer_combine.c \
                 services/sme/transfer/transfer_content.c \
                 services/sme/transfer/transfer_kinds.c services/sme/transfer/transfer_fallback.c \
                 services/sme/transfer/transfer_poly.c services/sme/transfer/orient.c \
                 services/sme/transfer/orient_skeleton.c \
                 services/sme/transfer/retrieve.c services/sme/transfer/encode.c services/sme/transfer/encode_world.c
$(eval $(call library,cdsr_transfer,$(TRANSFER_SRCS)))
# The matches run on threads: no frame here over 16 KB (the Makefile's
# stack-usage check, which covers services/sme).
TRANSFER_LIBS := $(LIB_cdsr_transfer) $(LIB_cdsr_sme) $(LIBRARY_LIBS)
$(eval $(call program,cdsr-bench-transfer,services/sme/transfer/bench_transfer.c,$(TRANSFER_LIBS) $(LIB_cdsr_core),$(OVERLAP_LDFLAGS)))
BENCHES += $(BIN)/cdsr-bench-transfer
