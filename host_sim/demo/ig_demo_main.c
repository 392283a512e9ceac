/* build/ig-demo: the main job in a minute (`make demo`).
 *
 * A Panda is asked to sweep its flange at 1.5 m/s toward a seated human's
 * face (host_sim/scenarios/demo_face.scn, human_side.txt). The scenario is
 * run twice in-process, in lockstep on the simulated bus: once without the
 * monitor (the contact that would have happened) and once with the monitor
 * (firmware/app over hal/sim, the same code as the targets). A live view
 * shows the run with the monitor in real time (progress, requested and
 * allowed speed, reflected mass, predicted nasal/larynx/chest forces
 * against tolerance, alpha, state); then a summary compares both contacts
 * with their injury indices, and build/demo/demo.svg plots speed against
 * allowed speed and predicted force against tolerance over time.
 *
 *   ig-demo [--transport auto|vcan|uml|sim] [--scenario FILE] [--human FILE]
 *           [--fast] [--svg FILE]
 * --fast skips the real-time pacing of the live view (sim transport).
 *
 * Transport of the run with the monitor (auto: the first that works, and
 * it says which):
 *   vcan  the machine's own vcan0: build/impactguard (1 kHz timer) and
 *         build/ig-plant (real-time pacing) as processes, through
 *         tests/hil/with_vcan.sh (WITH_VCAN_MODE=host) and demo_bus.sh;
 *   uml   the same processes inside user-mode Linux, bus-synchronous
 *         (impactguard --tick sync, ig-plant --pace sync; docs/simulator.md);
 *   sim   in-process, in lockstep on the simulated bus (hal/sim).
 * The run without the monitor (the counterfactual) is always in-process: no
 * monitor, no bus needed. A bus run that fails falls back to sim and says
 * so. Only the default scenario and human go over the bus. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "host_sim/common/ig_cli_args.h"
#include "host_sim/plant/ig_plant_contact.h"
#include "host_sim/plant/ig_plant_lockstep.h"

#define MAX_SAMPLES 20000

typedef struct {
    double t, v_req, v_meas, v_allowed, mass, f_nasal, f_larynx, f_chest, alpha;
    int state;
} sample;

static ig_plant_lockstep g_free;
static ig_plant_lockstep g_mon;
static ig_scenario g_scn;
static sample g_s[MAX_SAMPLES];
static size_t g_n;

/* ---- the run over vcan / UML -------------------------------------------- */

static void sleep_until(double t0, double t);
static double mono_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static ig_plant_contact_event g_bus_contact;

static bool run_ok(const char *cmd)
{
    int rc = system(cmd);
    return rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
}

static bool parse_contact_line(const char *line, ig_plant_contact_event *c)
{
    char region[32];
    double tol = 0.0;
    memset(c, 0, sizeof *c);
    int n = sscanf(line,
                   "ig-plant: contact region=%31s t_s=%lf speed_m_s=%lf mass_kg=%lf peak_force_N=%lf tolerance_N=%lf "
                   "hic36=%lf a3ms_head_g=%lf neck_moment_Nm=%lf neck_shear_N=%lf chest_deflection_mm=%lf",
                   region, &c->t_s, &c->speed_m_s, &c->mass_kg, &c->ind.peak_force_N, &tol, &c->ind.hic36,
                   &c->ind.a3ms_head_g, &c->ind.neck_moment_Nm, &c->ind.neck_shear_N, &c->ind.chest_deflection_mm);
    if (n != 11) {
        return false;
    }
    for (int r = 0; r < IG_REGION_COUNT; r++) {
        if (strcmp(region, ig_plant_region_name((ig_region)r)) == 0) {
            c->region = (ig_region)r;
        }
    }
    c->tolerance_N = tol;
    c->within_tolerance = c->ind.peak_force_N <= tol;
    c->happened = true;
    return true;
}

/* Runs demo_bus.sh through with_vcan.sh in `mode` (host|uml), relaying the
 * live view; fills g_s from the trace. True when the run completed. */
static bool run_bus(const char *mode, const char *pace)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "WITH_VCAN_MODE=%s WITH_VCAN_STREAM=1 WITH_VCAN_TIMEOUT=150 tests/hil/with_vcan.sh "
             "tests/hil/demo_bus.sh build/demo %s 2>&1",
             mode, pace);
    remove("build/demo/trace.csv");
    FILE *p = popen(cmd, "r");
    if (p == NULL) {
        return false;
    }
    char line[1024];
    bool have_result = false;
    /* the plant may run faster than real time (bus-synchronous): its view
     * lines are shown paced at half real time so they can be read */
    double t0 = -1.0;
    memset(&g_bus_contact, 0, sizeof g_bus_contact);
    while (fgets(line, sizeof line, p) != NULL) {
        if (strncmp(line, "ig-plant: contact ", 18) == 0) {
            (void)parse_contact_line(line, &g_bus_contact);
        } else if (strncmp(line, "ig-plant: result ", 17) == 0) {
            have_result = true;
            printf("  %s", line + 10);
        } else {
            double t_line;
            if (sscanf(line, "%lf s ", &t_line) == 1) {
                if (t0 < 0.0) {
                    t0 = mono_now_s() - 2.0 * t_line;
                }
                sleep_until(t0, 2.0 * t_line);
            }
            fputs(line, stdout);
        }
        fflush(stdout);
    }
    int rc = pclose(p);
    FILE *t = fopen("build/demo/trace.csv", "r");
    g_n = 0;
    if (t != NULL) {
        char row[512];
        if (fgets(row, sizeof row, t) != NULL) { /* header */
            while (g_n < MAX_SAMPLES && fgets(row, sizeof row, t) != NULL) {
                sample *s = &g_s[g_n];
                if (sscanf(row, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d", &s->t, &s->v_req, &s->v_meas, &s->v_allowed,
                           &s->mass, &s->f_nasal, &s->f_larynx, &s->f_chest, &s->alpha, &s->state) == 10) {
                    /* DIAG_FD forces saturate at 6553.5 N ("at least"): like
                     * the unbounded in-process value, not plotted */
                    s->f_nasal = s->f_nasal >= 6553.0 ? 99999.0 : s->f_nasal;
                    s->f_larynx = s->f_larynx >= 6553.0 ? 99999.0 : s->f_larynx;
                    s->f_chest = s->f_chest >= 6553.0 ? 99999.0 : s->f_chest;
                    g_n++;
                }
            }
        }
        fclose(t);
    }
    /* exit 1 = the scenario's expectation failed: still a completed run */
    bool done = have_result && rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) <= 1 && g_n > 0;
    return done;
}

static void sleep_until(double t0, double t)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    double el = (double)now.tv_sec + 1e-9 * (double)now.tv_nsec - t0;
    if (t > el) {
        usleep((useconds_t)((t - el) * 1e6));
    }
}

static void print_contact(const char *title, const ig_plant_contact_event *c)
{
    if (!c->happened) {
        printf("  %-26s no contact\n", title);
        return;
    }
    const ig_injury_indices *i = &c->ind;
    printf("  %-26s %s at t=%.3f s: %.3f m/s, reflected mass %.2f kg\n", title, ig_plant_region_name(c->region),
           c->t_s, c->speed_m_s, c->mass_kg);
    printf("  %-26s peak force %6.1f N against %.0f N -> %s\n", "", i->peak_force_N, c->tolerance_N,
           c->within_tolerance ? "within tolerance" : "EXCEEDS the tolerance");
    printf("  %-26s HIC36 %.3f, head a3ms %.1f g, neck moment %.2f Nm, neck shear %.0f N, chest CC %.1f mm\n", "",
           i->hic36, i->a3ms_head_g, i->neck_moment_Nm, i->neck_shear_N, i->chest_deflection_mm);
}

static double ymap(double v, double lo, double hi, double y0, double h)
{
    return y0 + h - (v - lo) / (hi - lo) * h;
}

/* the element (named point or capsule of the surface) that limited at the
 * smallest alpha of the in-process run, for the plot ("" if not known: the
 * bus transport's STATUS frames carry the named point only) */
static char g_lim_at_min[48];

/* "link7a s=0", "flange" or "-": the limiting element of one step */
static const char *limiting_text(const ig_monitor_state *st, const ig_robot_desc *d, const ig_monitor_outputs *o,
                                 char *buf, size_t cap)
{
    if ((o->limiting_point >= 0) && (o->limiting_point < (int)d->n_points)) {
        (void)snprintf(buf, cap, "%s", d->points[o->limiting_point].name);
    } else if (o->limiting_capsule >= 0) {
        (void)snprintf(buf, cap, "%s s=%.0f", ig_monitor_capsule_name(st, (uint8_t)o->limiting_capsule),
                       (double)o->limiting_capsule_s);
    } else {
        (void)snprintf(buf, cap, "-");
    }
    return buf;
}

static int write_svg(const char *path, double tol_nasal, double t_contact_free, double t_contact_mon)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return -1;
    }
    double tmax = g_n > 0 ? g_s[g_n - 1].t : 1.0;
    const double W = 900, H = 620, x0 = 70, pw = 800, ph = 230;
    double vmax = 1.6, fmax = 0.0;
    for (size_t i = 0; i < g_n; i++) {
        if (g_s[i].f_nasal < 99999.0) {
            fmax = fmax > g_s[i].f_nasal ? fmax : g_s[i].f_nasal;
        }
    }
    fmax = fmax < tol_nasal * 1.3 ? tol_nasal * 1.3 : fmax * 1.1;
    fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
               "font-size='12'>\n<rect width='100%%' height='100%%' fill='white'/>\n", W, H);
    fprintf(f, "<text x='%.0f' y='22' font-size='15'>impactguard demo: Panda sweeping toward a seated human's face "
               "(requested 1.5 m/s)</text>\n", x0);
    const double py[2] = {50, 340};
    const char *ttl[2] = {"flange speed (m/s)", "predicted worst-case force (N)"};
    for (int k = 0; k < 2; k++) {
        fprintf(f, "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#888'/>\n", x0, py[k], pw,
                ph);
        fprintf(f, "<text x='%.0f' y='%.0f'>%s</text>\n", x0, py[k] - 6, ttl[k]);
        for (int g = 0; g <= 4; g++) {
            double val = (k == 0 ? vmax : fmax) * g / 4.0;
            fprintf(f, "<text x='%.0f' y='%.1f' text-anchor='end'>%.*f</text>\n", x0 - 4,
                    ymap(val, 0, k == 0 ? vmax : fmax, py[k], ph) + 4, k == 0 ? 2 : 0, val);
        }
        for (int g = 0; g <= 6; g++) {
            double t = tmax * g / 6.0;
            fprintf(f, "<text x='%.1f' y='%.0f' text-anchor='middle'>%.1f s</text>\n", x0 + pw * g / 6.0,
                    py[k] + ph + 14, t);
        }
    }
    /* series */
    struct {
        int panel;
        size_t off;
        const char *color;
        const char *label;
    } ser[] = {
        {0, offsetof(sample, v_req), "#d62728", "requested (controller)"},
        {0, offsetof(sample, v_allowed), "#2ca02c", "allowed (monitor)"},
        {0, offsetof(sample, v_meas), "#1f77b4", "actual"},
        {1, offsetof(sample, f_nasal), "#9467bd", "nasal bone"},
        {1, offsetof(sample, f_larynx), "#ff7f0e", "larynx"},
        {1, offsetof(sample, f_chest), "#8c564b", "chest"},
    };
    for (size_t k = 0; k < sizeof ser / sizeof ser[0]; k++) {
        double hi = ser[k].panel == 0 ? vmax : fmax;
        fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.5' points='", ser[k].color);
        size_t step = g_n / 1500u + 1u;
        for (size_t i = 0; i < g_n; i += step) {
            double v = *(const double *)((const char *)&g_s[i] + ser[k].off);
            if (v >= 99999.0) {
                continue; /* unbounded prediction: not plotted */
            }
            if (v > hi) {
                v = hi;
            }
            fprintf(f, "%.1f,%.1f ", x0 + pw * g_s[i].t / tmax, ymap(v, 0, hi, py[ser[k].panel], ph));
        }
        fprintf(f, "'/>\n<text x='%.0f' y='%.0f' fill='%s'>%s</text>\n", x0 + pw - 170,
                py[ser[k].panel] + 16 + 14 * (double)(k % 3), ser[k].color, ser[k].label);
    }
    double yt = ymap(tol_nasal, 0, fmax, py[1], ph);
    fprintf(f, "<line x1='%.0f' x2='%.0f' y1='%.1f' y2='%.1f' stroke='#9467bd' stroke-dasharray='6,4'/>\n", x0,
            x0 + pw, yt, yt);
    fprintf(f, "<text x='%.0f' y='%.1f' fill='#9467bd'>nasal tolerance %.0f N</text>\n", x0 + 6, yt - 4, tol_nasal);
    double marks[2] = {t_contact_free, t_contact_mon};
    const char *mlab[2] = {"contact without monitor", "contact with monitor"};
    for (int k = 0; k < 2; k++) {
        if (marks[k] < 0) {
            continue;
        }
        double x = x0 + pw * marks[k] / tmax;
        fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.0f' y2='%.0f' stroke='#444' stroke-dasharray='2,3'/>\n", x, x,
                py[0], py[1] + ph);
        fprintf(f, "<text x='%.1f' y='%.0f' font-size='10' fill='#444'>%s</text>\n", x + 3, py[0] + ph - 6 - 12 * k,
                mlab[k]);
    }
    if (g_lim_at_min[0] != '\0') {
        fprintf(f, "<text x='%.0f' y='%.0f' font-size='11' fill='#444'>limiting at the smallest alpha: %s "
                   "(named point or capsule of the surface, s = position along it)</text>\n",
                x0, py[1] + ph + 34, g_lim_at_min);
    }
    fprintf(f, "</svg>\n");
    fclose(f);
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-demo [--transport auto|vcan|uml|sim] [--scenario FILE] [--human FILE] [--fast] [--svg FILE]\n"
               "  --transport T    the run with the monitor: auto (the first that works), vcan, uml, sim\n"
               "  --scenario FILE  the scenario (default host_sim/scenarios/demo_face.scn; in-process)\n"
               "  --human FILE     the human (default host_sim/scenarios/human_side.txt; in-process)\n"
               "  --fast           no real-time pacing of the live view (sim transport)\n"
               "  --svg FILE       the plot (default build/demo/demo.svg)\n"
               "  --help, -h       this text\n"
               "Each option at most once.\n");
}

int main(int argc, char **argv)
{
    const char *scn_path = "host_sim/scenarios/demo_face.scn";
    const char *human_path = "host_sim/scenarios/human_side.txt";
    const char *svg_path = "build/demo/demo.svg";
    bool fast = false;
    const char *transport = "auto";
    bool custom = false;
    char arg_err[256];
    if (!ig_args_check_repeats(argc, argv, 1, "ig-demo", NULL, arg_err, sizeof arg_err)) {
        fprintf(stderr, "%s\n", arg_err);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--help") == 0) || (strcmp(argv[i], "-h") == 0)) {
            usage(stdout);
            return 0;
        }
        if (i + 1 < argc && strcmp(argv[i], "--transport") == 0) {
            transport = argv[++i];
            if (strcmp(transport, "auto") != 0 && strcmp(transport, "vcan") != 0 && strcmp(transport, "uml") != 0 &&
                strcmp(transport, "sim") != 0) {
                fprintf(stderr, "ig-demo: --transport: expected auto, vcan, uml or sim\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--fast") == 0) {
            fast = true;
        } else if (i + 1 < argc && strcmp(argv[i], "--scenario") == 0) {
            scn_path = argv[++i];
            custom = true;
        } else if (i + 1 < argc && strcmp(argv[i], "--human") == 0) {
            human_path = argv[++i];
            custom = true;
        } else if (i + 1 < argc && strcmp(argv[i], "--svg") == 0) {
            svg_path = argv[++i];
        } else {
            fprintf(stderr, "ig-demo: unknown argument or missing value '%s' (--transport auto|vcan|uml|sim, "
                            "--scenario FILE, --human FILE, --svg FILE, --fast, --help)\n",
                    argv[i]);
            return 2;
        }
    }
    char err[400];
    if (ig_scenario_load(scn_path, &g_scn, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-demo: %s\n", err);
        return 2;
    }
    ig_plant_human human;
    if (ig_plant_human_load(human_path, &human, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-demo: %s\n", err);
        return 2;
    }
    const ig_robot_desc *robot = ig_robot_find(g_scn.robot[0] != '\0' ? g_scn.robot : "panda");
    if (robot == NULL) {
        fprintf(stderr, "ig-demo: unknown robot '%s'\n", g_scn.robot);
        return 2;
    }
    printf("impactguard demo: %s asked to move its flange at 1.5 m/s toward a seated human's face\n", robot->name);
    printf("scenario %s, human %s\n", scn_path, human_path);
    mkdir("build", 0777);
    mkdir("build/demo", 0777);
    /* which transport: the machine's vcan, else user-mode Linux, else in-process */
    const char *bus_mode = NULL;
    if (strcmp(transport, "sim") != 0 && custom) {
        printf("transport: --scenario/--human given: only the default scenario runs over a bus\n");
    } else if (strcmp(transport, "sim") != 0) {
        bool want_vcan = strcmp(transport, "auto") == 0 || strcmp(transport, "vcan") == 0;
        bool want_uml = strcmp(transport, "auto") == 0 || strcmp(transport, "uml") == 0;
        if (access("build/impactguard", X_OK) != 0 || access("build/ig-plant", X_OK) != 0) {
            printf("transport: build/impactguard or build/ig-plant missing: no bus run\n");
        } else if (want_vcan && run_ok("WITH_VCAN_MODE=host tests/hil/with_vcan.sh true >/dev/null 2>&1")) {
            bus_mode = "host";
        } else if (want_uml && (run_ok("command -v linux.uml >/dev/null 2>&1") || access("/usr/bin/linux.uml", X_OK) == 0)) {
            if (want_vcan) {
                printf("transport: this kernel has no vcan\n");
            }
            bus_mode = "uml";
        } else {
            printf("transport: no vcan on this kernel and user-mode Linux is not installed\n");
        }
    }

    /* 1. without the monitor */
    if (ig_plant_lockstep_init(&g_free, robot, &g_scn, &human, 1u, false, true) != IG_OK) {
        fprintf(stderr, "ig-demo: cannot set up the run without the monitor\n");
        return 1;
    }
    while (ig_plant_lockstep_cycle(&g_free)) {
    }
    /* 2. with the monitor, live: over the bus when there is one */
    bool bus_done = false;
    if (bus_mode != NULL) {
        bool uml = strcmp(bus_mode, "uml") == 0;
        printf("transport: %s: the real build/impactguard and build/ig-plant as processes on vcan0, CAN FD, %s\n",
               uml ? "user-mode Linux (this kernel has no CAN)" : "this machine's vcan0",
               uml ? "bus-synchronous pacing (the plant is the time master; the monitor runs one cycle per SYNC): "
                     "user-mode Linux cannot keep 1 kHz in real time"
                   : "1 kHz real time");
        if (uml) {
            printf("           booting user-mode Linux (about 15 s) ...\n");
        }
        printf("live view from the plant's diagnostics (shown at half real time)\n\n");
        fflush(stdout);
        bus_done = run_bus(bus_mode, uml ? "sync" : "rt");
        if (!bus_done) {
            printf("\ntransport: the run over %s did not complete; falling back to the in-process simulated bus\n",
                   uml ? "user-mode Linux" : "vcan");
        }
    }
    if (bus_done) {
        printf("\n\nsummary (run with the monitor: over %s)\n", strcmp(bus_mode, "uml") == 0 ? "vcan0 in user-mode Linux" : "vcan0");
        print_contact("without the monitor:", &g_free.plant.contact);
        print_contact("with the monitor:", &g_bus_contact);
        double amin = 1.0;
        int last_state = -1;
        for (size_t i = 0; i < g_n; i++) {
            if (g_s[i].state == (int)IG_MONITOR_RUN && g_s[i].alpha < amin) {
                amin = g_s[i].alpha;
            }
            last_state = g_s[i].state;
        }
        printf("  monitor: final state %s, smallest alpha %.3f (from its STATUS frames)\n",
               last_state >= 0 ? ig_monitor_state_name((ig_monitor_state_id)last_state) : "-", amin);
        if (write_svg(svg_path, IG_TOL_NASAL_FORCE_N, g_free.plant.contact.happened ? g_free.plant.contact.t_s : -1.0,
                      g_bus_contact.happened ? g_bus_contact.t_s : -1.0) == 0) {
            printf("  plot: %s\n", svg_path);
        } else {
            printf("  plot: cannot write %s\n", svg_path);
        }
        return g_bus_contact.happened ? (g_bus_contact.within_tolerance ? 0 : 1) : 0;
    }
    printf("transport: in-process simulated CAN bus (hal/sim, lockstep, CAN FD); the same firmware/app code as "
           "build/impactguard\n\n");
    if (ig_plant_lockstep_init(&g_mon, robot, &g_scn, &human, 1u, true, true) != IG_OK) {
        fprintf(stderr, "ig-demo: the monitor refused its configuration\n");
        return 1;
    }
    bool tty = isatty(1) != 0;
    struct timespec ts0;
    clock_gettime(CLOCK_MONOTONIC, &ts0);
    double t0 = (double)ts0.tv_sec + 1e-9 * (double)ts0.tv_nsec;
    double pace = fast ? 0.0 : 4.0; /* 4x slower than real time: readable, well within a minute */
    uint64_t k = 0;
    printf("    t    progress  v_req  v_allow  v_act  m_refl   F_nasal/340  F_larynx/337  F_chest/1150  alpha  "
           "state  limiting\n");
    double lim_alpha = 2.0;
    while (ig_plant_lockstep_cycle(&g_mon)) {
        const ig_plant *p = &g_mon.plant;
        const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&g_mon);
        sample s;
        s.t = p->t_s;
        s.v_req = p->motion.cart_speed_ref_m_s;
        s.v_meas = ig_plant_point_speed(p, 0);
        s.v_allowed = (double)o->point[0].v_allowed_m_s;
        s.mass = (double)o->point[0].reflected_mass_kg;
        s.f_nasal = (double)o->predicted_force_N[IG_REGION_NASAL];
        s.f_larynx = (double)o->predicted_force_N[IG_REGION_LARYNX];
        s.f_chest = (double)o->predicted_force_N[IG_REGION_CHEST];
        /* the monitor reports an unbounded prediction (no direction known, or
         * outside RUN) as a huge value: shown as ">99999" and not plotted */
        s.f_nasal = s.f_nasal < 99999.0 ? s.f_nasal : 99999.0;
        s.f_larynx = s.f_larynx < 99999.0 ? s.f_larynx : 99999.0;
        s.f_chest = s.f_chest < 99999.0 ? s.f_chest : 99999.0;
        s.alpha = (double)o->alpha;
        s.state = (int)o->state;
        if ((o->state == IG_MONITOR_RUN) && (s.alpha < lim_alpha)) {
            lim_alpha = s.alpha;
            (void)limiting_text(&g_mon.app.monitor, robot, o, g_lim_at_min, sizeof g_lim_at_min);
        }
        if (g_n < MAX_SAMPLES) {
            g_s[g_n++] = s;
        }
        if (k++ % 20u == 0u) {
            if (pace > 0.0) {
                sleep_until(t0, s.t * pace);
            }
            int pct = (int)(100.0 * s.t / g_scn.duration_s);
            char sn[16], sl[16], sc[16];
            char el[48];
            printf("%s%5.2f s  %3d%%  %5.2f  %7.3f  %5.3f  %5.2f kg  %8s     %8s      %8s    %5.3f  %s  %s%s",
                   tty ? "\r" : "", s.t, pct, s.v_req, s.v_allowed, s.v_meas, s.mass,
                   ig_plant_force_text(sn, sizeof sn, s.f_nasal), ig_plant_force_text(sl, sizeof sl, s.f_larynx),
                   ig_plant_force_text(sc, sizeof sc, s.f_chest), s.alpha, ig_monitor_state_name(o->state),
                   limiting_text(&g_mon.app.monitor, robot, o, el, sizeof el),
                   tty ? "   " : "\n");
            if (tty && k % 500u == 1u) {
                printf("\n");
            }
            fflush(stdout);
        }
    }
    printf("\n\nsummary\n");
    print_contact("without the monitor:", &g_free.plant.contact);
    print_contact("with the monitor:", &g_mon.plant.contact);
    const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&g_mon);
    double amin = 1.0;
    for (size_t i = 0; i < g_n; i++) {
        if (g_s[i].state == (int)IG_MONITOR_RUN && g_s[i].alpha < amin) {
            amin = g_s[i].alpha;
        }
    }
    printf("  monitor: final state %s, fault %s, smallest alpha %.3f, model-uncertainty factor %.2f\n",
           ig_monitor_state_name(o->state), ig_monitor_fault_name(o->fault), amin,
           (double)g_mon.cfg.monitor.model_uncertainty_factor);
    if (write_svg(svg_path, IG_TOL_NASAL_FORCE_N, g_free.plant.contact.happened ? g_free.plant.contact.t_s : -1.0,
                  g_mon.plant.contact.happened ? g_mon.plant.contact.t_s : -1.0) == 0) {
        printf("  plot: %s\n", svg_path);
    } else {
        printf("  plot: cannot write %s\n", svg_path);
    }
    bool ok = g_mon.plant.contact.happened ? g_mon.plant.contact.within_tolerance : true;
    return ok ? 0 : 1;
}
