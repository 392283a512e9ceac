# firmware/app: the freestanding glue of one monitor cycle (HAL -> protocol
# -> monitor -> protocol -> HAL).
FS_SRCS += firmware/app/ig_app.c firmware/app/ig_app_busload.c firmware/app/ig_drive_supervision.c firmware/app/ig_gateway.c
# The root Makefile includes */module.mk and */*/module.mk only, so the
# Linux target's module.mk (one level deeper) is pulled in from here.
ifndef IG_FW_LINUX_MK
include firmware/targets/linux/module.mk
endif
