# firmware/monitor: the safety monitor's fixed-cost step (freestanding, float).
FS_SRCS += firmware/monitor/ig_monitor.c firmware/monitor/ig_monitor_config.c \
           firmware/monitor/ig_monitor_limit.c firmware/monitor/ig_monitor_vectors.c

# bench: one step per shipped robot (time and callgrind instructions)
# (an explicit rule: host_program is defined after the module.mk includes)
build/bench-monitor: build/host/obj/firmware/monitor/bench/bench_monitor.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS)
HOST_PROGS += build/bench-monitor
BENCH_CMDS += firmware/monitor/bench/bench_monitor.sh
