# cdsr top-level build. Each directory that builds something has a module.mk
# that this file includes; a module adds its programs, libraries and tests with
# the macros below, so adding a module never means editing this file.
#
#   make            every program into build/bin, lcmtypes into build/
#   make test       unit tests, then integration tests over a real LCM bus
#   make demo       the main job: launch the pipeline on a classroom, ask for regions
#   make bench      one figure a line: name value unit (reports, never fails)
#   make eval       the paper's Tables 1 and 2 on our dataset
#   make SAN=address test   (or SAN=undefined) the same with a sanitizer

.DEFAULT_GOAL := all
SHELL := /bin/bash

BUILD := build
ifneq ($(SAN),)
BUILD := build/san-$(SAN)
SAN_FLAGS := -fsanitize=$(SAN) -fno-omit-frame-pointer -fno-sanitize-recover=all
# GCC 12's flow analysis gives false "maybe uninitialized" warnings inside
# CGAL's and Eigen's headers once sanitizers instrument them.
SAN_CXX_FLAGS := -Wno-maybe-uninitialized
ifeq ($(SAN),undefined)
# Not our code: CGAL's arrangement iterators downcast a base to Face by
# design (the vptr check), and LCM's inline array copy passes NULL to memcpy
# for empty arrays (nonnull-attribute, in the generated lcmtypes only).
SAN_CXX_FLAGS += -fno-sanitize=vptr
SAN_GEN_FLAGS := -fno-sanitize=nonnull-attribute
endif
# The programs run slower instrumented (cdsr-match classroom-hall40 against
# classroom-rows16: 0.13 s of CPU plain, 0.23 with ASan, 0.25 with UBSan;
# rows16 against u12: 0.04, 0.14, 0.08): the integration tests' time limits
# scale by this, with a margin (test/integration/lib.sh). A machine loaded by
# other work needs more: at a load of 20 on 2 cores an ASan cdsr-sme took 28 s
# to answer query-e2e, which passed with CDSR_TIME_FACTOR=12.
export CDSR_TIME_FACTOR ?= $(if $(filter address,$(SAN)),4,3)
# Every report, also of a service a test started in the background (its
# stderr goes to a log the test deletes when it passes), is written into this
# directory; tools/cdsr-test-run fails the test during which one appeared.
export CDSR_SAN_REPORTS := $(CURDIR)/$(BUILD)/san-reports
export ASAN_OPTIONS ?= log_path=$(CDSR_SAN_REPORTS)/asan:detect_leaks=1
export UBSAN_OPTIONS ?= log_path=$(CDSR_SAN_REPORTS)/ubsan:print_stacktrace=1
export LSAN_OPTIONS ?= suppressions=$(CURDIR)/tools/lsan.supp
endif
BIN := $(BUILD)/bin
OBJ := $(BUILD)/obj
GEN := build/lcmtypes

CC  := gcc
CXX := g++
OPT ?= -O2
DEPFLAGS = -MMD -MP
PKGS := lcm glib-2.0
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CPPFLAGS := -Ilib -I$(GEN) -I. -D_DEFAULT_SOURCE -D_GNU_SOURCE
CFLAGS   := -std=c11 -Wall -Wextra -g $(OPT) $(SAN_FLAGS) $(PKG_CFLAGS)
CXXFLAGS := -std=c++17 -Wall -Wextra -g $(OPT) $(SAN_FLAGS) $(SAN_CXX_FLAGS) -isystem /usr/include/eigen3
LDFLAGS  := $(SAN_FLAGS)
LDLIBS   := -lm -lpthread -lz

# Stack frames (issue 23 item 9): no C function of ours needs more than
# 64 KB of stack, nor more than 16 KB in the libraries of lib/ and the
# services whose code runs on worker threads (cdsr_slam's frames, up to
# 48 KB, run on a process's main thread and the evaluation's); large
# working storage is allocated. The build fails otherwise. Not checked
# under a sanitizer, whose red zones grow every frame; C++ is not checked.
ifeq ($(SAN),)
CFLAGS += -Werror=stack-usage=65536
$(OBJ)/lib/%.o $(OBJ)/services/qsr/%.o $(OBJ)/services/sim/%.o $(OBJ)/services/sme/%.o: \
    CFLAGS += -Werror=stack-usage=16384
endif

# `make test`, `make demo` and `make bench` build what is missing on every core.
BUILD_JOBS := -j$(shell nproc 2>/dev/null || echo 2)
# Under a sanitizer one at a time, so a report is blamed on its own test.
TEST_JOBS ?= $(if $(SAN),1,2)

ALL_PROGRAMS :=
UNIT_TESTS :=
INTEGRATION_TESTS :=
BENCHES :=

# $(call objs,SOURCES): the object files of some .c/.cpp sources.
objs = $(patsubst %.cpp,$(OBJ)/%.o,$(patsubst %.c,$(OBJ)/%.o,$(1)))

# $(eval $(call library,NAME,SOURCES)): a static library $(BUILD)/lib/libNAME.a
define library
LIB_$(1) := $(BUILD)/lib/lib$(1).a
$(BUILD)/lib/lib$(1).a: $(call objs,$(2))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
endef

# $(eval $(call program,NAME,SOURCES,LIBRARY_FILES,LINK_FLAGS)): $(BIN)/NAME.
# Linked with g++ so that a library with a C++ adapter needs nothing special.
define program
ALL_PROGRAMS += $(BIN)/$(1)
$(BIN)/$(1): $(call objs,$(2)) $(3)
	@mkdir -p $$(@D)
	$(CXX) $(LDFLAGS) -o $$@ $(call objs,$(2)) $(3) $(4) $(LDLIBS)
endef

# $(eval $(call unit_test,NAME,SOURCES,LIBRARY_FILES,LINK_FLAGS)): a cmocka
# test $(BIN)/test-NAME, run by `make test` and alone by `make test-NAME`.
define unit_test
UNIT_TESTS += $(BIN)/test-$(1)
$(eval $(call program,test-$(1),$(2),$(3),$(4) -lcmocka))
.PHONY: test-$(1)
test-$(1): $(BIN)/test-$(1)
	@tools/cdsr-test-run --bin $(BIN) $(BIN)/test-$(1)
endef

# $(eval $(call integration_test,NAME,SCRIPT)): a shell test over the real bus,
# run by `make test` after every unit test, and alone by `make itest-NAME`.
define integration_test
INTEGRATION_TESTS += $(2)
.PHONY: itest-$(1)
itest-$(1): all
	@tools/cdsr-test-run --bin $(BIN) $(2)
endef

include lcmtypes/module.mk
# Order matters: a module may name the libraries of the ones before it.
include $(sort $(wildcard lib/module.mk))
include $(sort $(wildcard services/*/module.mk))
include $(sort $(wildcard tools/module.mk tools/*/module.mk))
include $(sort $(wildcard test/*/module.mk))

$(OBJ)/%.o: %.c $(LCM_C_HEADERS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(DEPFLAGS) -c $< -o $@

$(OBJ)/%.o: %.cpp $(LCM_C_HEADERS_STAMP)
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $(DEPFLAGS) -c $< -o $@

.PHONY: all deps test unit-test integration-test demo bench eval clean library figures
all: $(ALL_PROGRAMS) $(LCM_JAR)

deps:
	@tools/cdsr-deps

# Unit tests first: they are fast and say where a failure is. Integration tests
# start real processes on a real bus, each on its own port, TEST_JOBS at once
# (they mostly wait on the simulated robot; TEST_JOBS=1 runs one at a time
# and streams the output). The runner prints one closing line, "N passed,
# N failed", and fails when anything failed.
unit-test: all
	@tools/cdsr-test-run --bin $(BIN) $(UNIT_TESTS)
integration-test: all
	@tools/cdsr-test-run --bin $(BIN) --jobs $(TEST_JOBS) $(INTEGRATION_TESTS)
test: deps
	@$(MAKE) --no-print-directory $(BUILD_JOBS) all
	@tools/cdsr-test-run --bin $(BIN) --jobs $(TEST_JOBS) $(UNIT_TESTS) $(INTEGRATION_TESTS)

# Figures on stdout, one a line; the build's own output goes to stderr.
bench: deps
	@$(MAKE) --no-print-directory $(BUILD_JOBS) all $(BENCH_DATA) >&2
	@tools/cdsr-bench $(BIN) $(BENCHES)

clean:
	rm -rf build

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
