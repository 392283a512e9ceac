# models/safety_map: the freestanding lookup (in libig) and the host-side
# generator of models/generated/ig_safety_map_data.c.
FS_SRCS   += models/safety_map/ig_safety_map.c
HOST_SRCS += models/safety_map/ig_safety_map_gen.c models/safety_map/ig_safety_map_gen_collision.c

# build/ig-mapgen links libig.a only, never the generated tables, so it can
# (re)generate them.
MAPGEN_MAIN_OBJ := build/host/obj/models/safety_map/ig_mapgen_main.o
build/ig-mapgen: $(MAPGEN_MAIN_OBJ) build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(MAPGEN_MAIN_OBJ) build/host/lib/libig.a $(HOST_LDLIBS) -lpthread
HOST_PROGS += build/ig-mapgen

# The generated tables (checked in; kept out of libig.a).
TABLE_SRCS += models/generated/ig_safety_map_data.c

# Regenerate them when the model changes: the prerequisites are the objects
# of the collision model, models/core and this module (their .d files carry
# the headers), NOT libig.a, so a change elsewhere in the tree does not
# trigger the ~20 s regeneration. build/ig-mapgen is order-only for the same
# reason. The generator rewrites the file only if its content differs; the
# touch marks it up to date either way. Several engineers' makes share this
# tree: flock lets one generator run at a time, and under the lock the
# recipe re-checks that some prerequisite is still newer than the file, so
# a make that waited for another's run does not repeat it. The file gets
# the time the run STARTED, so objects rebuilt during a run still count as
# newer and trigger the next one. (This rule must
# stay below the collision and core module.mk in include order: it reads
# their lists.)
MAP_MODEL_SRCS := $(filter models/collision/% models/core/% models/safety_map/%,$(FS_SRCS) $(HOST_SRCS))
MAP_MODEL_REAL := $(filter models/collision/% models/core/%,$(FS_REAL_SRCS))
MAP_MODEL_OBJS := $(MAP_MODEL_SRCS:%.c=build/host/obj/%.o) $(MAP_MODEL_REAL:%.c=build/host/objd/%.o) \
                  $(MAPGEN_MAIN_OBJ)
models/generated/ig_safety_map_data.c: $(MAP_MODEL_OBJS) | build/ig-mapgen
	@flock build/mapgen.lock sh -c 'for o in $^; do if [ "$$o" -nt $@ ]; then \
	    echo "build/ig-mapgen --quiet --out models/generated"; touch build/mapgen.start; \
	    build/ig-mapgen --quiet --out models/generated && touch -r build/mapgen.start $@; exit $$?; fi; done'

# bench: the time to regenerate the whole map, and one lookup
# (explicit rule: host_program is defined after the module.mk files are read)
MAP_BENCH_OBJ := build/host/obj/models/safety_map/bench/ig_map_bench.o
build/ig-map-bench: $(MAP_BENCH_OBJ) build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $(MAP_BENCH_OBJ) $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread
HOST_PROGS += build/ig-map-bench
BENCH_CMDS += build/ig-map-bench
