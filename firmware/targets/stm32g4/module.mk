# firmware/targets/stm32g4: `make firmware` builds the STM32G474 image
#   build/stm32g4/impactguard.elf, .bin, .hex
# from the freestanding library in Cortex-M4F objects (build/arm/lib/libig_fs.a,
# see tests/target/module.mk: FS_SRCS, FS_REAL_SRCS, TABLE_SRCS; only what the
# firmware references is linked, --gc-sections) plus the MCU-only sources
# below, with hal/stm32g4/stm32g474re.ld (the budget: 128 KiB flash, 32 KiB
# RAM). The checks (hal/stm32g4/check_firmware.sh: no heap/stdio symbols,
# flash/RAM budget, worst-case stack) run in TEST_SCRIPTS and BENCH_CMDS.
# (Included from hal/stm32g4/module.mk: the root Makefile reads two levels.)
IG_FW_STM32G4_MK := 1
FW_ROBOT ?= panda
FW_RATE_HZ ?= 1000
FW_MCU_SRCS := firmware/targets/stm32g4/main.c hal/stm32g4/ig_stm32g4_startup.c hal/stm32g4/ig_stm32g4_board.c \
               hal/stm32g4/ig_crt0.c hal/stm32g4/ig_rt.c
FW_MCU_OBJS := $(FW_MCU_SRCS:%.c=build/arm/obj/%.o)
# gated by make check like the hal/stm32g4 MCU sources (hal/stm32g4/module.mk)
MCU_GATE_SRCS += firmware/targets/stm32g4/main.c
FW_LD := hal/stm32g4/stm32g474re.ld

# The robot and rate are compiled into main.o only; main.o depends on
# build/stm32g4/fw-config, rewritten only when the configuration (robot,
# rate, build ID) changes, so `make firmware FW_ROBOT=iiwa14 FW_RATE_HZ=500`
# after a Panda build rebuilds main.o and relinks the image. An unknown robot
# or a rate outside the app's 10..4000 Hz is an error naming the known ones.
# The build ID: cksum of the commit, the uncommitted changes under firmware/,
# hal/ and models/, robot and rate (the same sources and settings give the
# same ID); it is in the image's .ig_build_info section with robot and rate
# (hal/stm32g4/check_firmware.sh reads it from the .elf).
FW_ROBOTS := $(shell grep -h -A1 '^const ig_robot_desc ig_robot_desc_' models/rbd/robots/*.c | \
               sed -n 's/^ *"\([A-Za-z0-9_]*\)",$$/\1/p')
FW_BUILD_ID = $(shell { git rev-parse HEAD 2>/dev/null || echo no-git; git diff HEAD -- firmware hal models 2>/dev/null; \
                echo '$(FW_ROBOT) $(FW_RATE_HZ)'; } | cksum | cut -d' ' -f1)
FW_CONFIG = robot=$(FW_ROBOT) rate_hz=$(FW_RATE_HZ) build_id=$(FW_BUILD_ID)
build/stm32g4/fw-config: FORCE
	@if [ -z "$(FW_ROBOT)" ] || ! echo " $(FW_ROBOTS) " | grep -q " $(FW_ROBOT) "; then \
	    echo "make firmware: FW_ROBOT=$(FW_ROBOT) is not a known robot; known robots: $(FW_ROBOTS)" >&2; exit 1; fi
	@if ! [[ "$(FW_RATE_HZ)" =~ ^[1-9][0-9]*$$ ]] || [ "$(FW_RATE_HZ)" -lt 10 ] || [ "$(FW_RATE_HZ)" -gt 4000 ]; then \
	    echo "make firmware: FW_RATE_HZ=$(FW_RATE_HZ) is not a whole number of Hz in 10..4000" >&2; exit 1; fi
	@mkdir -p $(@D)
	@c='$(FW_CONFIG)'; echo "$$c" | cmp -s - $@ || { echo "$$c" >$@; echo "firmware configuration: $$c"; }
build/arm/obj/firmware/targets/stm32g4/main.o: firmware/targets/stm32g4/main.c build/stm32g4/fw-config
	@mkdir -p $(@D)
	@set -- $$(cat build/stm32g4/fw-config); id=$${3#build_id=}; \
	 cmd="$(ARM_CC) $(ARM_FLAGS) -DIG_FW_ROBOT='\"$(FW_ROBOT)\"' -DIG_FW_RATE_HZ=$(FW_RATE_HZ)u -DIG_FW_BUILD_ID=$${id}u \
	   -DIG_FW_BUILD_INFO='\"impactguard $$1 $$2 build_id=$$(printf '0x%08x' $$id)\"' -MMD -MP -c $< -o $@"; \
	 echo "$$cmd"; eval "$$cmd"

build/stm32g4/impactguard.elf: $(FW_MCU_OBJS) build/arm/lib/libig_fs.a $(FW_LD)
	@mkdir -p $(@D)
	$(ARM_CC) -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -nostdlib -Wl,--gc-sections \
	    -Wl,--fatal-warnings -T $(FW_LD) -Wl,-Map,build/stm32g4/impactguard.map -o $@ \
	    $(FW_MCU_OBJS) build/arm/lib/libig_fs.a -lgcc
build/stm32g4/impactguard.bin: build/stm32g4/impactguard.elf
	arm-none-eabi-objcopy -O binary $< $@
build/stm32g4/impactguard.hex: build/stm32g4/impactguard.elf
	arm-none-eabi-objcopy -O ihex $< $@

# The CiA 402 gateway image (FDCAN1 controller segment, FDCAN2 drive segment),
# within the same budget and linker script as the one-bus image (checked by
# check_firmware.sh for both). Three objects of its own:
#  - main.c with -DIG_FW_GATEWAY and the robot's description by its symbol
#    (-DIG_FW_ROBOT_DESC): only that robot linked, not all shipped ones;
#  - ig_fdcan.c and the board with -DIG_FDCAN_CLASSIC_ONLY: both segments are
#    classic CAN (the CiA 402 profile's bus), so the four rings keep 8 data
#    bytes a frame instead of 64 (ig_fdcan.h); the gateway's ig_fdcan.o comes
#    before libig_fs.a, so the archive's FD driver is not linked.
FW_GW_RATE_HZ ?= 250
FW_GW_DEFS := -DIG_FDCAN_CLASSIC_ONLY=1
FW_GW_OBJS := $(filter-out build/arm/obj/firmware/targets/stm32g4/main.o build/arm/obj/hal/stm32g4/ig_stm32g4_board.o,$(FW_MCU_OBJS)) \
              build/arm-gw/obj/firmware/targets/stm32g4/main_gateway.o build/arm-gw/obj/hal/stm32g4/ig_stm32g4_board_gateway.o \
              build/arm-gw/obj/hal/stm32g4/ig_fdcan_gateway.o
build/arm-gw/obj/firmware/targets/stm32g4/main_gateway.o: firmware/targets/stm32g4/main.c build/stm32g4/fw-config
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_FLAGS) $(FW_GW_DEFS) -DIG_FW_GATEWAY=1 -DIG_FW_ROBOT='"$(FW_ROBOT)"' -DIG_FW_ROBOT_DESC=ig_robot_desc_$(FW_ROBOT) \
	    -DIG_FW_RATE_HZ=$(FW_GW_RATE_HZ)u -DIG_FW_BUILD_INFO='"impactguard gateway robot=$(FW_ROBOT) rate_hz=$(FW_GW_RATE_HZ)"' -MMD -MP -c $< -o $@
build/arm-gw/obj/hal/stm32g4/ig_%_gateway.o: hal/stm32g4/ig_%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_FLAGS) $(FW_GW_DEFS) -MMD -MP -c $< -o $@
build/stm32g4/impactguard_gateway.elf: $(FW_GW_OBJS) build/arm/lib/libig_fs.a $(FW_LD)
	@mkdir -p $(@D)
	$(ARM_CC) -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -nostdlib -Wl,--gc-sections \
	    -Wl,--fatal-warnings -T $(FW_LD) -Wl,-Map,build/stm32g4/impactguard_gateway.map -o $@ \
	    $(FW_GW_OBJS) build/arm/lib/libig_fs.a -lgcc

FIRMWARE_TARGETS += build/stm32g4/impactguard.elf build/stm32g4/impactguard.bin build/stm32g4/impactguard.hex \
                    build/stm32g4/impactguard_gateway.elf
TEST_SCRIPTS += hal/stm32g4/check_firmware.sh
BENCH_CMDS += hal/stm32g4/check_firmware.sh --bench
