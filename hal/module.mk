# hal: the HAL interface (ig_hal.h), the simulated backend (freestanding)
# and the Linux SocketCAN backend (host only).
FS_SRCS   += hal/ig_hal.c hal/sim/ig_sim_bus.c
HOST_SRCS += hal/linux/ig_hal_linux.c
