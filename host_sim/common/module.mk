# host_sim/common: the strict option and number parser every host program
# uses (impactguard, ig-sim, ig-plant, ig-demo, ig-audit, the config file).
HOST_SRCS += host_sim/common/ig_cli_args.c
