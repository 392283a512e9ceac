/* ig-sim urdf2c: a URDF file -> a C robot description (models/urdf).
 *
 *   ig-sim urdf2c ROBOT.urdf --name NAME [--tip LINK]
 *                 [--point NAME:LINK:x,y,z:radius ...] [--out FILE.c]
 *
 * Without --out the C text goes to stdout, written in one piece after the
 * whole description was built and validated; with --out it goes to a
 * temporary file renamed over FILE.c, so a refused URDF never leaves a
 * partial description. Exit 0 on success, 2 on bad arguments or a refused
 * URDF (one line: "FILE:LINE: <ELEMENT>: what is wrong"). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "models/urdf/ig_urdf.h"
#include "models/urdf/ig_urdf_write.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: ig-sim urdf2c ROBOT.urdf --name NAME [--tip LINK] [--point NAME:LINK:x,y,z:radius ...] "
            "[--out FILE.c]\n"
            "  --name NAME   registry name, a lower-case C identifier; the symbol is ig_robot_desc_NAME\n"
            "  --tip LINK    the link that ends the chain (default: the end of the unique moving chain)\n"
            "  --point P     a monitored point (up to %u; replaces the defaults flange, wrist, elbow):\n"
            "                offset x,y,z in m in LINK's frame, contact radius in m (0, 10]\n"
            "  --out FILE.c  write there (atomically) instead of stdout\n"
            "The surface ig_surface_desc_NAME: a containing capsule per <collision> cylinder, sphere\n"
            "or box; a link with none, or with a <mesh> (not read: noted on stderr), gets the default\n"
            "along the skeleton. At most %u capsules per robot.\n",
            (unsigned)IG_MAX_POINTS, (unsigned)IG_MAX_CAPSULES);
}

int ig_sim_cmd_urdf2c(int argc, char **argv)
{
    static ig_urdf_options opt;
    static ig_urdf_robot robot;
    static ig_urdf_error err;
    const char *urdf = NULL;
    const char *out_path = NULL;
    memset(&opt, 0, sizeof opt);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const bool has_value = (i + 1) < argc;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--name") == 0) {
            if (!has_value) {
                fprintf(stderr, "ig-sim urdf2c: --name needs a value (a lower-case C identifier)\n");
                return 2;
            }
            opt.name = argv[++i];
        } else if (strcmp(a, "--tip") == 0) {
            if (!has_value) {
                fprintf(stderr, "ig-sim urdf2c: --tip needs a value (a link name of the URDF)\n");
                return 2;
            }
            opt.tip_link = argv[++i];
        } else if (strcmp(a, "--out") == 0) {
            if (!has_value) {
                fprintf(stderr, "ig-sim urdf2c: --out needs a value (the C file to write)\n");
                return 2;
            }
            out_path = argv[++i];
        } else if (strcmp(a, "--point") == 0) {
            if (!has_value) {
                fprintf(stderr, "ig-sim urdf2c: --point needs a value NAME:LINK:x,y,z:radius\n");
                return 2;
            }
            if (opt.n_points >= IG_MAX_POINTS) {
                fprintf(stderr, "ig-sim urdf2c: --point given more than %u times (accepted: 1..%u)\n",
                        (unsigned)IG_MAX_POINTS, (unsigned)IG_MAX_POINTS);
                return 2;
            }
            const char *v = argv[++i];
            const ig_status st = ig_urdf_parse_point_option(v, &opt.points[opt.n_points]);
            if (st != IG_OK) {
                fprintf(stderr,
                        "ig-sim urdf2c: --point '%s': expected NAME:LINK:x,y,z:radius (NAME of [A-Za-z0-9_-], "
                        "|x|,|y|,|z| <= 10 m, radius in (0, 10] m)\n",
                        v);
                return 2;
            }
            opt.n_points++;
        } else if ((a[0] == '-') && (a[1] != '\0')) {
            fprintf(stderr, "ig-sim urdf2c: unknown option '%s' (accepted: --name, --tip, --point, --out, --help)\n",
                    a);
            return 2;
        } else if (urdf == NULL) {
            urdf = a;
        } else {
            fprintf(stderr, "ig-sim urdf2c: a second URDF file '%s' (accepted: exactly one)\n", a);
            return 2;
        }
    }
    if (urdf == NULL) {
        fprintf(stderr, "ig-sim urdf2c: missing the URDF file (usage: ig-sim urdf2c ROBOT.urdf --name NAME ...)\n");
        return 2;
    }
    if (opt.name == NULL) {
        fprintf(stderr, "ig-sim urdf2c: missing --name (a lower-case C identifier, e.g. --name my_arm)\n");
        return 2;
    }
    ig_status st = ig_urdf_load_file(urdf, &opt, &robot, &err);
    if (st != IG_OK) {
        char line[1024];
        ig_urdf_error_format(&err, line, sizeof line);
        fprintf(stderr, "ig-sim urdf2c: %s\n", line);
        return 2;
    }
    for (uint32_t k = 0u; (k < robot.n_mesh_links) && (k < IG_URDF_MAX_MESH_NOTES); k++) {
        fprintf(stderr,
                "ig-sim urdf2c: note: %s:%u: link '%s' has a <mesh> collision: not read (its bounding capsule "
                "needs the mesh file); its moving link gets the default capsule along the skeleton (radius %g m)\n",
                robot.file, (unsigned)robot.mesh_lines[k], robot.mesh_links[k], IG_SURFACE_DEFAULT_RADIUS_M);
    }
    if (robot.n_mesh_links > IG_URDF_MAX_MESH_NOTES) {
        fprintf(stderr, "ig-sim urdf2c: note: %u more <mesh> collisions, each treated the same way\n",
                (unsigned)(robot.n_mesh_links - IG_URDF_MAX_MESH_NOTES));
    }
    if (out_path != NULL) {
        char msg[512];
        st = ig_urdf_write_c_file(&robot, out_path, msg, sizeof msg);
        if (st != IG_OK) {
            fprintf(stderr, "ig-sim urdf2c: --out %s\n", msg);
            return 2;
        }
        printf("ig-sim urdf2c: wrote %s (ig_robot_desc_%s: %u joints, %u points, chain %s -> %s)\n", out_path,
               robot.name, (unsigned)robot.desc.n_joints, (unsigned)robot.desc.n_points, robot.root_link,
               robot.tip_link);
        return 0;
    }
    char *text = NULL;
    size_t len = 0u;
    if (ig_urdf_write_c_text(&robot, &text, &len) != IG_OK) {
        fprintf(stderr, "ig-sim urdf2c: out of memory\n");
        return 2;
    }
    const bool ok = (fwrite(text, 1u, len, stdout) == len) && (fflush(stdout) == 0);
    free(text);
    if (!ok) {
        fprintf(stderr, "ig-sim urdf2c: writing to stdout failed\n");
        return 2;
    }
    return 0;
}
