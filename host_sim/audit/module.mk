# host_sim/audit: the speed-limit audits (docs/audit.md): library code in
# libig (host), the command line in ig_audit_main.c -> build/ig-audit.
AUDIT_LIB_SRCS := $(addprefix host_sim/audit/,ig_audit_rng.c ig_audit_candump.c ig_audit_speed.c ig_audit_plot.c ig_audit_design.c ig_audit_design_report.c ig_audit_report.c ig_audit_log.c ig_audit_log_report.c ig_audit_loggen.c)
HOST_SRCS += $(AUDIT_LIB_SRCS)

# build/ig-audit (explicit rule: host_program is defined after the module.mk includes)
build/ig-audit: build/host/obj/host_sim/audit/ig_audit_main.o build/host/lib/libig_tables.a build/host/lib/libig.a
	@mkdir -p $(@D)
	$(CC) -o $@ $< $(LIBS_host) $(LIBS_host) $(HOST_LDLIBS) -lpthread
HOST_PROGS += build/ig-audit

# the candump log reader under libFuzzer
FUZZ_TARGETS += candump_log

# bench: a 1,000,000-configuration design sweep (the whole run, 2 threads)
BENCH_CMDS += host_sim/audit/bench_audit.sh
