/* ig-sim reflect (host_sim/ig_sim/cmd_reflect.c, included here so that its
 * output streams can be captured): results on the closed-form arm and the
 * Panda check value, and every error path (one line on stderr, exit 2). */
#include "host_sim/ig_sim/cmd_reflect.c"

#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int rc;
    char out[8192];
    char err[1024];
    int err_lines;
} cli_result;

static void slurp(FILE *f, char *buf, size_t cap)
{
    rewind(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    fclose(f);
}

static cli_result run(const char *const *args)
{
    cli_result r;
    char *argv[32];
    int argc = 0;
    argv[argc++] = (char *)"reflect";
    for (int i = 0; args[i] != NULL; i++) {
        argv[argc++] = (char *)args[i];
    }
    argv[argc] = NULL;
    FILE *out = tmpfile();
    FILE *err = tmpfile();
    r.rc = reflect_run(argc, argv, out, err);
    slurp(out, r.out, sizeof r.out);
    slurp(err, r.err, sizeof r.err);
    r.err_lines = 0;
    for (const char *p = r.err; *p; p++) {
        r.err_lines += (*p == '\n');
    }
    return r;
}

/* the number after "KEY": (first element if an array) */
static double json_number(const char *json, const char *key, int index)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(json, pat);
    if (p == NULL) {
        return NAN;
    }
    p += strlen(pat);
    if (*p == '[') {
        p++;
        for (int i = 0; i < index; i++) {
            p = strchr(p, ',');
            if (p == NULL) {
                return NAN;
            }
            p++;
        }
    }
    return strtod(p, NULL);
}

static void test_kr6_json_is_67_kg(void)
{
    const char *args[] = {"--robot", "test_kr6", "--q", "0", "--dir", "0,2,0", "--json", NULL};
    cli_result r = run(args);
    IG_CHECK_EQ_INT(r.rc, 0);
    IG_CHECK_NEAR(json_number(r.out, "reflected_mass_kg", 0), 67.0, 1e-9);
    IG_CHECK_GE(json_number(r.out, "reflected_mass_firmware_kg", 0), 67.0);
    IG_CHECK_NEAR(json_number(r.out, "position_m", 0), 1.0, 1e-12);
    IG_CHECK_NEAR(json_number(r.out, "mc_eigenvalues_kg", 0), 67.0, 1e-9);
    IG_CHECK_EQ_DBL(json_number(r.out, "mc_eigenvalues_kg", 2), IG_RBD_MASS_CAP_KG);
    IG_CHECK(strstr(r.out, "\"capped\": false") != NULL);
}

static void test_dq_gives_velocity_and_its_direction(void)
{
    /* test_1link at q = 0: tip at (0.5, 0, 0), dq = 2 rad/s -> v = (0, 1, 0) m/s,
     * reflected mass along the tangent = the point mass, 2 kg */
    const char *args[] = {"--robot", "test_1link", "--q", "0", "--dq", "2", "--json", NULL};
    cli_result r = run(args);
    IG_CHECK_EQ_INT(r.rc, 0);
    IG_CHECK_NEAR(json_number(r.out, "velocity_m_s", 1), 1.0, 1e-12);
    IG_CHECK_NEAR(json_number(r.out, "reflected_mass_kg", 0), 2.0, 1e-12);
    IG_CHECK(strstr(r.out, "\"direction_source\": \"velocity\"") != NULL);
}

static void test_panda_ready_pose_and_text_output(void)
{
    /* robots.md check value: flange at about (0.307, 0.000, 0.590) m */
    const char *args[] = {"--robot", "panda", "--q", "0,-0.7853981634,0,-2.3561944902,0,1.5707963268,0.7853981634",
                          "--json", NULL};
    cli_result r = run(args);
    IG_CHECK_EQ_INT(r.rc, 0);
    IG_CHECK_NEAR(json_number(r.out, "position_m", 0), 0.307, 0.0005);
    IG_CHECK_NEAR(json_number(r.out, "position_m", 1), 0.000, 0.0005);
    IG_CHECK_NEAR(json_number(r.out, "position_m", 2), 0.590, 0.0005);
    /* no direction: the worst-direction mass, equal to the largest eigenvalue */
    IG_CHECK_NEAR(json_number(r.out, "reflected_mass_kg", 0), json_number(r.out, "mc_eigenvalues_kg", 2), 1e-6);
    const char *text[] = {"--robot", "panda", "--q", "0,-0.78,0,-2.35,0,1.57,0.78", "--point", "elbow", "--dir",
                          "1,0,0", NULL};
    r = run(text);
    IG_CHECK_EQ_INT(r.rc, 0);
    IG_CHECK(strstr(r.out, "position_m") != NULL);
    IG_CHECK(strstr(r.out, "mc_eigenvalues_kg") != NULL);
    IG_CHECK(strstr(r.out, "point elbow") != NULL);
}

static void test_payload_makes_it_heavier(void)
{
    const char *a0[] = {"--robot", "ur5e", "--q", "0.1,-1.2,1.0,-0.5,0.7,0.2", "--dir", "1,0.2,0", "--json", NULL};
    const char *a1[] = {"--robot", "ur5e", "--q", "0.1,-1.2,1.0,-0.5,0.7,0.2", "--dir", "1,0.2,0", "--payload", "2.5",
                        "--json", NULL};
    cli_result r0 = run(a0);
    cli_result r1 = run(a1);
    IG_CHECK_EQ_INT(r0.rc, 0);
    IG_CHECK_EQ_INT(r1.rc, 0);
    IG_CHECK_GT(json_number(r1.out, "reflected_mass_kg", 0), json_number(r0.out, "reflected_mass_kg", 0) + 1.0);
}

static void test_help(void)
{
    const char *args[] = {"--help", NULL};
    cli_result r = run(args);
    IG_CHECK_EQ_INT(r.rc, 0);
    IG_CHECK(strstr(r.out, "usage: ig-sim reflect") != NULL);
}

static void test_error_paths_exit_2_with_one_line(void)
{
    static const char *const cases[][12] = {
        {"--robot", "test_kr6", "--q", "0,1", NULL},                      /* too many joints */
        {"--robot", "panda", "--q", "0,0,0", NULL},                       /* too few */
        {"--robot", "test_kr6", "--q", "0,1,2,3,4,5,6,7,8", NULL},        /* far too many */
        {"--robot", "test_kr6", "--q", "nan", NULL},                      /* NaN */
        {"--robot", "test_kr6", "--q", "inf", NULL},                      /* infinite */
        {"--robot", "test_kr6", "--q", "abc", NULL},                      /* malformed */
        {"--robot", "test_2link", "--q", "0,,1", NULL},                   /* malformed list */
        {"--robot", "test_2link", "--q", "0 1", NULL},                    /* wrong separator */
        {"--robot", "test_kr6", "--q", "3.2", NULL},                      /* out of limits */
        {"--robot", "panda", "--q", "0,0,0,0,0,0,0", NULL},               /* panda q4 max is -0.0698 */
        {"--robot", "test_kr6", "--q", "0", "--dir", "0,0,0", NULL},      /* zero direction */
        {"--robot", "test_kr6", "--q", "0", "--dir", "1,nan,0", NULL},    /* NaN direction */
        {"--robot", "test_kr6", "--q", "0", "--dir", "1,0", NULL},        /* short direction */
        {"--robot", "test_kr6", "--q", "0", "--dq", "0", NULL},           /* zero velocity */
        {"--robot", "test_kr6", "--q", "0", "--dq", "9", NULL},           /* beyond the speed limit */
        {"--robot", "test_kr6", "--q", "0", "--dq", "1", "--dir", "1,0,0", NULL}, /* both */
        {"--robot", "nosuch", "--q", "0", NULL},                          /* unknown robot */
        {"--robot", "panda", "--q", "0,0,0,-1,0,1,0", "--point", "nose", NULL}, /* unknown point */
        {"--robot", "test_kr6", "--q", "0", "--payload", "-1", NULL},     /* negative payload */
        {"--robot", "test_kr6", "--q", "0", "--payload", "1e6", NULL},    /* absurd payload */
        {"--robot", "test_kr6", "--q", "0", "--payload", "nan", NULL},    /* NaN payload */
        {"--robot", "test_kr6", NULL},                                    /* missing --q */
        {"--q", "0", NULL},                                               /* missing --robot */
        {"--robot", "test_kr6", "--q", NULL},                             /* missing value */
        {"--robot", "test_kr6", "--q", "0", "--frobnicate", NULL},        /* unknown option */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_result r = run(cases[i]);
        if (!IG_CHECK_EQ_INT(r.rc, 2) || !IG_CHECK_EQ_INT(r.err_lines, 1)) {
            fprintf(stderr, "  case %zu: rc %d, stderr '%s'\n", i, r.rc, r.err);
        }
        IG_CHECK(strncmp(r.err, "ig-sim reflect: ", 16) == 0);
        IG_CHECK_EQ_U(strlen(r.out), 0u);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_kr6_json_is_67_kg);
    IG_RUN(test_dq_gives_velocity_and_its_direction);
    IG_RUN(test_panda_ready_pose_and_text_output);
    IG_RUN(test_payload_makes_it_heavier);
    IG_RUN(test_help);
    IG_RUN(test_error_paths_exit_2_with_one_line);
    return ig_test_finish();
}
