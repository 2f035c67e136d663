# lib/: code more than one process needs.
#   cdsr_core     geometry, world files, maps, cases: no LCM, no C++
#   cdsr_overlap  exact polygon intersection (CGAL)
#   cdsr_runtime  the service runtime and message validation (LCM)
CORE_SRCS := lib/file.c lib/heap.c lib/json.c lib/geom.c lib/hull.c lib/outline.c lib/map.c lib/case.c lib/case_pack.c lib/centroids.c lib/anchor.c lib/anchor_derived.c lib/fact.c $(wildcard lib/world*.c)
$(eval $(call library,cdsr_core,$(CORE_SRCS)))

RUNTIME_SRCS := lib/log.c lib/runtime.c lib/validate.c lib/case_msg.c lib/map_msg.c lib/wire.c lib/wire_example.c
$(eval $(call library,cdsr_runtime,$(RUNTIME_SRCS)))

# What a service process links after its own library.
SERVICE_LIBS := $(LIB_cdsr_runtime) $(LIB_cdsr_lcmtypes) $(LIB_cdsr_core)
SERVICE_LDFLAGS := $(PKG_LIBS)

# Exact polygon intersection (CGAL; lib's only C++, one translation unit):
# the evaluation's overlap areas and the transfer's clip to the room.
$(eval $(call library,cdsr_overlap,lib/overlap.cpp))
OVERLAP_LDFLAGS := -lgmp -lmpfr
