# hal/stm32g4: the STM32G474 backend. The FDCAN driver is plain freestanding
# C against a register block passed by pointer, so it is also in libig and
# tested on the host against a fake block (tests/unit/test_fdcan_*.c).
# The MCU-only parts (start-up, runtime, board, HAL glue) are linked only
# into the images (firmware/targets/stm32g4/module.mk, tests/target/module.mk).
FS_SRCS += hal/stm32g4/ig_fdcan.c
# the MCU-only sources are freestanding firmware too: make check runs cppcheck
# MISRA and clang-tidy (as Cortex-M4F C) over them (scripts/check_gates.sh,
# docs/misra.md); the target's main.c is added by its own module.mk
MCU_GATE_SRCS += hal/stm32g4/ig_stm32g4_startup.c hal/stm32g4/ig_stm32g4_board.c hal/stm32g4/ig_crt0.c \
                 hal/stm32g4/ig_rt.c
ifndef IG_FW_STM32G4_MK
include firmware/targets/stm32g4/module.mk
endif
