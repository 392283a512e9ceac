# host_sim/audit: the speed-limit audits (docs/audit.md): library code in
# libig (host), the command line in ig_audit_main.c -> build/ig-audit.
AUDIT_LIB_SRCS := $(addprefix host_sim/audit/,ig_audit_rng.c ig_audit_candump.c ig_audit_speed.c ig_audit_plot.c ig_audit_design.c ig_audit_design_report.c ig_audit_report.c)
HOST_SRCS += $(AUDIT_LIB_SRCS)
