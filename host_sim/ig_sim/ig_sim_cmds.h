/* ig-sim subcommands. Each takes the arguments after its name
 * (argv[0] is the subcommand name) and returns the process exit status:
 * 0 success, 1 a result that fails its check (where documented), 2 bad
 * arguments or unreadable input (one-line error on stderr naming the
 * argument and the accepted range). Each lives in its own cmd_*.c. */
#ifndef IG_SIM_CMDS_H
#define IG_SIM_CMDS_H

int ig_sim_cmd_collide(int argc, char **argv); /* models/collision (issue 3) */
int ig_sim_cmd_table(int argc, char **argv);   /* models/collision (issue 3) */
int ig_sim_cmd_iso(int argc, char **argv);     /* models/iso15066 (issue 3) */
int ig_sim_cmd_map(int argc, char **argv);     /* models/safety_map (issue 3) */
int ig_sim_cmd_reflect(int argc, char **argv); /* models/rbd (issue 4) */
int ig_sim_cmd_urdf2c(int argc, char **argv);  /* models/urdf (issue 4) */
int ig_sim_cmd_limit(int argc, char **argv);   /* firmware/monitor (issue 5) */
int ig_sim_cmd_validate(int argc, char **argv); /* models/collision vs the paper (issue 13) */

#endif
