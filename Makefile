# impactguard: one Makefile for the whole tree (GNU make).
#
#   make            build every host binary into build/
#   make test       install missing Debian packages, build, run every suite
#   make check      static gates (freestanding builds, symbol check, MISRA, clang-tidy)
#   make firmware   cross-build the STM32G4 image
#   make bench      benchmark figures, one per line: "bench: NAME VALUE UNIT"
#   make demo       the main job: the monitor clamping a Panda near a face
#   make fuzz       run every fuzz target for longer
#   make mutation   mutation check of the safety-critical code (not in make test: slow)
#   make clean
#
# Each module adds its sources to the lists below from its own module.mk
# (see docs/conventions.md, "Build"). Objects go to build/<variant>/...:
#   host : gcc -O2, the binaries in build/ and the plain test run
#   asan : gcc with AddressSanitizer + UBSan + coverage, the second test run
#   fuzz : clang with libFuzzer instrumentation, for tests/fuzz
# Templated numeric sources (FS_REAL_SRCS) compile twice per variant:
# objf/ with IG_REAL_FLOAT (firmware precision), objd/ with IG_REAL_DOUBLE.

.DEFAULT_GOAL := all
SHELL := /bin/bash

CC       ?= gcc
ifeq ($(origin CC),default)
CC       := gcc
endif
CLANG    := clang
ARM_CC   := arm-none-eabi-gcc

WARN     := -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror
CSTD     := -std=c99
INC      := -I.
# -fno-math-errno lets __builtin_sqrt{,f} become one instruction everywhere.
COMMON   := $(CSTD) $(WARN) $(INC) -fno-math-errno -g
HOST_CFLAGS := $(COMMON) -O2 -D_DEFAULT_SOURCE
# float-cast-overflow is not part of gcc's "undefined"; unset locals are filled
# with a pattern (a NaN as a double) so a use of one is caught, not silent.
ASAN_CFLAGS := $(COMMON) -O1 -D_DEFAULT_SOURCE -fsanitize=address,undefined,float-cast-overflow \
               -fno-sanitize-recover=all -fno-omit-frame-pointer -ftrivial-auto-var-init=pattern --coverage
FUZZ_CFLAGS := $(COMMON) -O1 -D_DEFAULT_SOURCE -fsanitize=fuzzer-no-link,address,undefined \
               -fno-sanitize-recover=all -ftrivial-auto-var-init=pattern -Wno-unused-command-line-argument
HOST_LDLIBS := -lm
ASAN_LDFLAGS := -fsanitize=address,undefined,float-cast-overflow --coverage
FUZZ_LDFLAGS := -fsanitize=fuzzer,address,undefined

# Freestanding gate flags: what the firmware is held to.
FS_FLAGS := $(CSTD) $(WARN) $(INC) -ffreestanding -nostdlib -fno-math-errno -O2
ARM_FLAGS := $(FS_FLAGS) -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
             -ffunction-sections -fdata-sections -fstack-usage

# ---- lists the modules append to ---------------------------------------
FS_SRCS       :=   # freestanding, one precision (firmware + host)
FS_REAL_SRCS  :=   # freestanding, templated on ig_real (float and double)
HOST_SRCS     :=   # host-only library code (libc, libm allowed)
TABLE_SRCS    :=   # generated tables (models/generated), kept apart from libig
IG_SIM_SRCS   :=   # ig-sim subcommands (host_sim/ig_sim)
HOST_PROGS    :=   # extra host programs (each module adds its own rules)
TEST_SCRIPTS  :=   # suites that are scripts; each ends with "N passed, N failed"
FIRMWARE_TARGETS :=  # files `make firmware` builds
MCU_GATE_SRCS :=   # MCU-only firmware sources (not in libig), also gated by make check
BENCH_CMDS    :=   # shell commands printing "bench: NAME VALUE UNIT" lines
FUZZ_TARGETS  :=   # names NAME of tests/fuzz/fuzz_NAME.c (corpus in tests/fuzz/corpus/NAME)
FUZZ_EXTRA_SRCS :=

# host_program NAME, SOURCES: build/NAME from SOURCES + libs (host variant)
define host_program
build/$(1): $(2:%.c=build/host/obj/%.o) build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $$(@D)
	$$(CC) -o $$@ $$(filter %.o,$$^) build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $$(HOST_LDLIBS) -lpthread
endef

include $(sort $(wildcard */module.mk */*/module.mk))

# ---- object lists per variant -----------------------------------------
lib_objs = $(FS_SRCS:%.c=build/$(1)/obj/%.o) \
           $(FS_REAL_SRCS:%.c=build/$(1)/objf/%.o) \
           $(FS_REAL_SRCS:%.c=build/$(1)/objd/%.o) \
           $(HOST_SRCS:%.c=build/$(1)/obj/%.o)
table_objs = $(TABLE_SRCS:%.c=build/$(1)/obj/%.o)

HARNESS_SRCS := tests/harness/ig_test.c tests/harness/ig_test_proc.c
TEST_SRCS := $(sort $(wildcard tests/unit/*.c tests/property/*.c tests/integration/*.c))
HOST_TESTS := $(TEST_SRCS:%.c=build/host/%)
ASAN_TESTS := $(TEST_SRCS:%.c=build/asan/%)

# VARIANT_RULES name,compiler,flags[,stamp]: with a 4th argument the objects
# also depend on build/NAME/.flags, rewritten only when the compiler or flags
# change (so a flags change rebuilds that variant, not a stale mix).
define VARIANT_RULES
build/$(1)/obj/%.o: %.c $(if $(4),build/$(1)/.flags)
	@mkdir -p $$(@D)
	$(2) $(3) -MMD -MP -c $$< -o $$@
build/$(1)/objf/%.o: %.c $(if $(4),build/$(1)/.flags)
	@mkdir -p $$(@D)
	$(2) $(3) -DIG_REAL_FLOAT=1 -MMD -MP -c $$< -o $$@
build/$(1)/objd/%.o: %.c $(if $(4),build/$(1)/.flags)
	@mkdir -p $$(@D)
	$(2) $(3) -DIG_REAL_DOUBLE=1 -MMD -MP -c $$< -o $$@
$(if $(4),build/$(1)/.flags: FORCE
	@mkdir -p $$(@D); echo '$(2) $(3)' | cmp -s - $$@ || echo '$(2) $(3)' >$$@)
build/$(1)/lib/libig.a: $$(call lib_objs,$(1))
	@mkdir -p $$(@D)
	@t=$$@.tmp.$$$$$$$$; rm -f $$$$t && ar rcs $$$$t $$^ && mv -f $$$$t $$@
build/$(1)/lib/libig_tables.a: $$(call table_objs,$(1))
	@mkdir -p $$(@D)
	@t=$$@.tmp.$$$$$$$$; rm -f $$$$t && ar rcs $$$$t $$^ && mv -f $$$$t $$@
endef
$(eval $(call VARIANT_RULES,host,$(CC),$(HOST_CFLAGS)))
$(eval $(call VARIANT_RULES,asan,$(CC),$(ASAN_CFLAGS),stamp))
$(eval $(call VARIANT_RULES,fuzz,$(CLANG),$(FUZZ_CFLAGS),stamp))
.PHONY: FORCE
FORCE:

LIBS_host := build/host/lib/libig_tables.a build/host/lib/libig.a
LIBS_asan := build/asan/lib/libig_tables.a build/asan/lib/libig.a
LIBS_fuzz := build/fuzz/lib/libig_tables.a build/fuzz/lib/libig.a


# ---- ig-sim -------------------------------------------------------------
IG_SIM_SRCS += host_sim/ig_sim/main.c
$(eval $(call host_program,ig-sim,$(IG_SIM_SRCS)))

# ---- tests --------------------------------------------------------------
build/host/tests/%: tests/%.c $(HARNESS_SRCS:%.c=build/host/obj/%.o) $(LIBS_host)
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) -o $@ $< $(HARNESS_SRCS:%.c=build/host/obj/%.o) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread
build/asan/tests/%: tests/%.c $(HARNESS_SRCS:%.c=build/asan/obj/%.o) $(LIBS_asan) build/asan/.flags
	@mkdir -p $(@D)
	$(CC) $(ASAN_CFLAGS) -o $@ $< $(HARNESS_SRCS:%.c=build/asan/obj/%.o) $(LIBS_asan) $(LIBS_asan) $(HOST_LDLIBS) -lpthread $(ASAN_LDFLAGS)

# ---- fuzz targets -------------------------------------------------------
FUZZ_BINS := $(FUZZ_TARGETS:%=build/fuzz/bin/fuzz_%)
build/fuzz/bin/fuzz_%: tests/fuzz/fuzz_%.c $(LIBS_fuzz) build/fuzz/.flags
	@mkdir -p $(@D)
	$(CLANG) $(FUZZ_CFLAGS) $(FUZZ_LDFLAGS) -o $@ $< $(LIBS_fuzz) $(LIBS_fuzz) $(HOST_LDLIBS)

# ---- freestanding gate objects -----------------------------------------
FS_ALL := $(FS_SRCS) $(TABLE_SRCS)
GATE_OBJS := $(FS_ALL:%.c=build/fs64/obj/%.o) $(FS_REAL_SRCS:%.c=build/fs64/objf/%.o) $(FS_REAL_SRCS:%.c=build/fs64/objd/%.o) \
             $(FS_ALL:%.c=build/fs32/obj/%.o) $(FS_REAL_SRCS:%.c=build/fs32/objf/%.o) $(FS_REAL_SRCS:%.c=build/fs32/objd/%.o) \
             $(FS_ALL:%.c=build/arm/obj/%.o)  $(FS_REAL_SRCS:%.c=build/arm/objf/%.o) $(FS_REAL_SRCS:%.c=build/arm/objd/%.o)
$(eval $(call VARIANT_RULES,fs64,$(CC),$(FS_FLAGS) -m64))
$(eval $(call VARIANT_RULES,fs32,$(CC),$(FS_FLAGS) -m32 -msse2 -mfpmath=sse))
$(eval $(call VARIANT_RULES,arm,$(ARM_CC),$(ARM_FLAGS)))

# ---- top-level targets --------------------------------------------------
.PHONY: all test check bench demo fuzz firmware clean mutation deps host-tests asan-tests fuzz-bins gate-objs
all: build/ig-sim $(HOST_PROGS)
host-tests: $(HOST_TESTS)
asan-tests: $(ASAN_TESTS)
fuzz-bins: $(FUZZ_BINS)
gate-objs: $(GATE_OBJS)

deps:
	@scripts/ensure_deps.sh

test: deps
	@$(MAKE) --no-print-directory -j2 all host-tests asan-tests fuzz-bins gate-objs firmware-if-any
	@FS_SRCS="$(FS_ALL)" FS_REAL_SRCS="$(FS_REAL_SRCS)" TEST_SCRIPTS="$(TEST_SCRIPTS)" \
	 FUZZ_TARGETS="$(FUZZ_TARGETS)" MCU_GATE_SRCS="$(MCU_GATE_SRCS)" HIL_PACES=sync tests/run_all.sh

check: gate-objs
	@FS_SRCS="$(FS_ALL)" FS_REAL_SRCS="$(FS_REAL_SRCS)" MCU_GATE_SRCS="$(MCU_GATE_SRCS)" scripts/check_gates.sh

bench: all firmware-if-any
	@scripts/run_bench.sh $(BENCH_CMDS)

# every target for FUZZ_SECONDS (default 60) on a corpus kept in build/fuzz/corpus;
# each prints "fuzz: NAME executions N findings K"; any sanitizer finding is fatal
fuzz: fuzz-bins
	@set -e; for t in $(FUZZ_TARGETS); do \
	  FUZZ_SMOKE_SECONDS=$${FUZZ_SECONDS:-60} FUZZ_SMOKE_KEEP=1 FUZZ_SMOKE_WORK=build/fuzz/corpus/$$t \
	  tests/fuzz/run_fuzz_smoke.sh $$t; done

.PHONY: firmware-if-any
firmware-if-any: $(if $(FIRMWARE_TARGETS),firmware)
firmware: $(FIRMWARE_TARGETS)

# a fixed list of mutations (scripts/mutation/mutations.txt), each applied
# alone to a scratch copy in build/mutation; report in build/mutation/report.md
mutation: all
	@scripts/mutation/run_mutation.py

# DEMO_CMD is set by host_sim (the demo harness); the fallback shows one
# collision the model predicts, so the command works at every commit.
DEMO_CMD ?= build/ig-sim collide --part nasal --mass 67 --speed 1.0
demo: all
	@$(DEMO_CMD)

clean:
	rm -rf build

-include $(shell find build -name '*.d' 2>/dev/null)

.PHONY: print-fs-only print-fs-real print-mcu-gate
print-fs-only:
	@echo $(FS_ALL)
print-fs-real:
	@echo $(FS_REAL_SRCS)
print-mcu-gate:
	@echo $(MCU_GATE_SRCS)

# keep intermediate objects (no rebuild of the harness on every run)
.SECONDARY:
