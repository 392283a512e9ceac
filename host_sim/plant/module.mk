# host_sim/plant: the plant simulator (drives, motion controller, human,
# faults, wire layer, in-process lockstep), build/ig-plant, the demo and the
# HIL suites (docs/simulator.md).
PLANT_LIB_SRCS := $(addprefix host_sim/plant/,ig_plant_rng.c ig_plant_scenario.c ig_plant_drive.c \
                  ig_plant_human.c ig_plant_motion.c ig_plant_contact.c ig_plant.c ig_plant_wire.c ig_plant_canio.c \
                  ig_plant_lockstep.c ig_plant_faultwatch.c ig_plant_drives.c)
HOST_SRCS += $(PLANT_LIB_SRCS)
FUZZ_TARGETS += scenario human

# build/ig-plant (over SocketCAN) and build/ig-demo (in-process lockstep).
# Explicit rules: the root Makefile defines host_program after the includes.
build/ig-plant: build/host/obj/host_sim/plant/ig_plant_main.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
build/ig-demo: build/host/obj/host_sim/demo/ig_demo_main.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
HOST_PROGS += build/ig-plant build/ig-demo
DEMO_CMD := build/ig-demo

# HIL over vcan (one with_vcan.sh run; user-mode Linux when the kernel has no
# vcan, then bus-synchronous pacing: docs/simulator.md)
TEST_SCRIPTS += tests/hil/hil_vcan.sh tests/hil/test_second_sender_vcan.sh
# the CiA 402 gateway on vcan0 + vcan1 with a python-can CANopen master
TEST_SCRIPTS += tests/hil/test_cia402_gateway.sh
.PHONY: hil
hil: build/impactguard build/ig-plant build/hil/ig-hil-check
	@tests/hil/hil_vcan.sh

# build/hil/ig-hil-check: the HIL suite's independent limit check and figures
HOST_PROGS += build/hil/ig-hil-check
build/hil/ig-hil-check: build/host/obj/tests/hil/ig_hil_check.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< build/host/lib/libig_tables.a build/host/lib/libig.a build/host/lib/libig_tables.a build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
