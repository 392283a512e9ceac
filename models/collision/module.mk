# models/collision: the paper's 6-DOF collision model and the injury criteria (host, double).
HOST_SRCS += models/collision/ig_collision.c models/collision/ig_collision_params.c models/collision/ig_injury.c \
             models/collision/ig_paper_cells.c \
             models/collision/ig_collision_cli.c

# bench (time per simulation); host_program is defined after the module.mk
# includes, so the rule is spelled out.
BENCH_COLLISION_OBJ := build/host/obj/models/collision/bench/bench_collision.o
build/bench_collision: $(BENCH_COLLISION_OBJ) build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(BENCH_COLLISION_OBJ) build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
HOST_PROGS += build/bench_collision
BENCH_CMDS += build/bench_collision
