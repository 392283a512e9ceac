# tests/target: Cortex-M4F test images run under qemu-system-arm -M mps2-an386.
#
# An image NAME from C sources (one of them defines int main(void)):
#   either, in a module.mk included after this one (tests/...):
#       $(eval $(call qemu_image,NAME,SOURCES))
#   or, from any module.mk (also those included before this one):
#       QEMU_IMAGES += NAME
#       QEMU_IMAGE_SRCS_NAME := SOURCES
# gives build/target/NAME.elf: SOURCES compiled with ARM_FLAGS (the
# firmware's: -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16,
# -ffreestanding -nostdlib -O2), linked with tests/target/ig_target.c
# (start-up, semihosting, instruction counter), the Cortex-M runtime
# (hal/stm32g4/ig_crt0.c, ig_rt.c), every freestanding library object
# (FS_SRCS, FS_REAL_SRCS in float and double, TABLE_SRCS: build/arm/lib/libig_fs.a,
# only what is referenced is linked) and libgcc.
# Run: tests/target/run_qemu.sh build/target/NAME.elf
# (Prerequisites are expanded when this file is read: every module.mk that
# adds to FS_SRCS etc. sorts before tests/target/module.mk.)

# the freestanding library for Cortex-M4F: float, plus the double versions
# (the float model's init validates the double descriptions with them; only
# what is referenced is linked, and double is soft-float on the M4F)
ARM_FS_OBJS = $(FS_SRCS:%.c=build/arm/obj/%.o) $(FS_REAL_SRCS:%.c=build/arm/objf/%.o) \
              $(FS_REAL_SRCS:%.c=build/arm/objd/%.o) $(TABLE_SRCS:%.c=build/arm/obj/%.o)
build/arm/lib/libig_fs.a: $(ARM_FS_OBJS)
	@mkdir -p $(@D)
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

# the runtime's byte loops must not be recognised as memcpy/memset calls
build/arm/obj/hal/stm32g4/ig_rt.o: hal/stm32g4/ig_rt.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_FLAGS) -fno-tree-loop-distribute-patterns -MMD -MP -c $< -o $@

ARM_LINK_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -nostdlib \
                  -Wl,--gc-sections -Wl,--fatal-warnings
QEMU_RT_SRCS := tests/target/ig_target.c hal/stm32g4/ig_crt0.c hal/stm32g4/ig_rt.c

# qemu_image_objs NAME, OBJECTS (objects built by rules of their own)
define qemu_image_objs
build/target/$(1).elf: $(2) $(patsubst %.c,build/arm/obj/%.o,$(QEMU_RT_SRCS)) build/arm/lib/libig_fs.a tests/target/mps2_an386.ld
	@mkdir -p $$(@D)
	$$(ARM_CC) $$(ARM_LINK_FLAGS) -T tests/target/mps2_an386.ld -Wl,-Map,build/target/$(1).map -o $$@ \
	    $$(filter %.o,$$^) build/arm/lib/libig_fs.a -lgcc
QEMU_IMAGE_ELFS += build/target/$(1).elf
endef
# qemu_image NAME, SOURCES
qemu_image = $(call qemu_image_objs,$(1),$(patsubst %.c,build/arm/obj/%.o,$(2)))

QEMU_IMAGE_ELFS :=
QEMU_IMAGES += target_selftest target_exitcode target_fault
QEMU_IMAGE_SRCS_target_selftest := tests/target/image_selftest.c
QEMU_IMAGE_SRCS_target_exitcode := tests/target/image_exitcode.c
QEMU_IMAGE_SRCS_target_fault := tests/target/image_fault.c
$(foreach i,$(sort $(QEMU_IMAGES)),$(eval $(call qemu_image,$(i),$(QEMU_IMAGE_SRCS_$(i)))))

# ---- the vectors: one source, run by the host and by the target ---------
# The rbd and monitor suites join when their modules are in the build; the
# object directory names the combination so objects rebuild when it changes.
VEC_HAVE_RBD := $(if $(filter models/rbd/%,$(FS_SRCS) $(FS_REAL_SRCS)),1,0)
VEC_HAVE_MONITOR := $(if $(filter firmware/monitor/%,$(FS_SRCS) $(FS_REAL_SRCS)),1,0)
VEC_TAG := r$(VEC_HAVE_RBD)m$(VEC_HAVE_MONITOR)
VEC_DEFS := -DIG_VEC_HAVE_RBD=$(VEC_HAVE_RBD) -DIG_VEC_HAVE_MONITOR=$(VEC_HAVE_MONITOR)
VEC_SUITES := vec_main vec_core $(if $(filter 1,$(VEC_HAVE_RBD)),vec_rbd) \
              $(if $(filter 1,$(VEC_HAVE_MONITOR)),vec_monitor)
build/arm/vec/$(VEC_TAG)/%.o: tests/target/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_FLAGS) $(VEC_DEFS) -MMD -MP -c $< -o $@
build/host/vec/$(VEC_TAG)/%.o: tests/target/%.c
	@mkdir -p $(@D)
	$(CC) $(HOST_CFLAGS) $(VEC_DEFS) -MMD -MP -c $< -o $@
$(eval $(call qemu_image_objs,target_vectors,$(patsubst %,build/arm/vec/$(VEC_TAG)/%.o,$(VEC_SUITES) vec_target vec_count)))
build/target/vectors_host: $(patsubst %,build/host/vec/$(VEC_TAG)/%.o,$(VEC_SUITES) vec_host) \
                           build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(filter %.o,$^) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread

.PHONY: qemu-images
qemu-images: $(QEMU_IMAGE_ELFS)

TEST_SCRIPTS += tests/target/test_target_selftest.sh tests/target/test_target_vectors.sh
BENCH_CMDS += tests/target/test_target_vectors.sh --bench

.PHONY: print-vec-have
print-vec-have:
	@echo VEC_HAVE_RBD=$(VEC_HAVE_RBD); echo VEC_HAVE_MONITOR=$(VEC_HAVE_MONITOR)
