# services/sme/library: the case library (issue 8): taught rooms as case
# files, split into a room and its regions, loaded, taught and written
# atomically. No SME, no LCM; library.h is its public header.
LIBRARY_SRCS := services/sme/library/library.c services/sme/library/library_write.c
$(eval $(call library,cdsr_library,$(LIBRARY_SRCS)))
LIBRARY_LIBS := $(LIB_cdsr_library) $(LIB_cdsr_overlap)
