# firmware/targets/linux: build/impactguard, the Linux controller target
# (host code): argument and config-file parsing, the candump-format logger
# and the fixed-step loop on SocketCAN. Included from firmware/app/module.mk.
#
# The root Makefile defines host_program and LIBS_host after including the
# module.mk files, so the rule is written out here with literal library
# paths (recipe variables are expanded late and are fine).
IG_FW_LINUX_MK := 1
HOST_SRCS  += firmware/targets/linux/ig_config_file.c firmware/targets/linux/ig_config_checks.c firmware/targets/linux/ig_canlog.c
# the bus-synchronous cycle source (impactguard --tick sync, docs/simulator.md)
HOST_SRCS  += firmware/targets/linux/ig_tick_sync.c
# the CiA 402 gateway on two interfaces (--can-controller / --can-drives)
HOST_SRCS  += firmware/targets/linux/ig_gateway_linux.c
HOST_PROGS += build/impactguard
build/impactguard: build/host/obj/firmware/targets/linux/main_linux.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(filter %.o,$^) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread
FUZZ_TARGETS += config

# The peer the vcan suite runs against build/impactguard (drives + motion
# controller of the native profile, through the same Linux HAL).
HOST_PROGS += build/hil/ig_vcan_peer
build/hil/ig_vcan_peer: build/host/obj/tests/hil/ig_vcan_peer.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(filter %.o,$^) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread

# vcan suite: build/impactguard on vcan0 (inside user-mode Linux when the
# kernel has no CAN) against can-utils and build/hil/ig_vcan_peer.
TEST_SCRIPTS += tests/hil/test_hal_linux_vcan.sh
# restart latch: SIGKILL -> FAULT (restart) until one reset, SIGTERM -> fresh start
TEST_SCRIPTS += tests/hil/test_restart_latch_vcan.sh

# Wake-up lateness of the Linux tick (make bench).
HOST_PROGS += build/hil/ig_tick_bench
build/hil/ig_tick_bench: build/host/obj/tests/hil/ig_tick_bench.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(filter %.o,$^) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread
BENCH_CMDS += build/hil/ig_tick_bench --rate 1000 --cycles 3000
