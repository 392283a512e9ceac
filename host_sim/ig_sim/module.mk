# host_sim/ig_sim: the ig-sim command line (dispatcher in main.c, one file per subcommand).
IG_SIM_SRCS += $(filter-out host_sim/ig_sim/main.c,$(sort $(wildcard host_sim/ig_sim/cmd_*.c)))
