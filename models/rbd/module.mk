# models/rbd: robot descriptions, kinematics, mass matrix, reflected mass.
FS_SRCS      += models/rbd/ig_robot.c $(sort $(wildcard models/rbd/robots/ig_robot_*.c)) models/rbd/robots/ig_surface_shipped.c models/rbd/ig_surface.c \
                models/rbd/bench/ig_rbd_bench_configs.c
FS_REAL_SRCS += models/rbd/ig_rbd.c models/rbd/ig_rbd_reflect.c models/rbd/bench/ig_rbd_bench_run.c

# host benchmark (time per evaluation) and its callgrind instruction count.
# (host_program is defined after the module.mk includes, so spelled out.)
BENCH_RBD_OBJ := build/host/obj/models/rbd/bench/bench_rbd.o
build/bench_rbd: $(BENCH_RBD_OBJ) build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(BENCH_RBD_OBJ) build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
HOST_PROGS   += build/bench_rbd
BENCH_CMDS   += build/bench_rbd
BENCH_CMDS   += models/rbd/bench/bench_rbd_instr.sh
