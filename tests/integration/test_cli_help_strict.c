/* Every binary's command line (issue 12 finding 8, issue 14 item 6):
 * - `--help` exits 0 and prints to stdout, for every binary and ig-sim
 *   subcommand;
 * - every option the documents name for a binary (in a `...` span or a
 *   code-block line that starts with the binary) appears in its --help;
 * - numbers are decimal where the docs say so (`--mass 0x10` is not 16 kg)
 *   and a repeated option is an error naming it, not last-wins;
 * - the shared strict parser (host_sim/common/ig_cli_args.h) itself.
 * Runs the programs of `make all`. */
#include "host_sim/common/ig_cli_args.h"
#include "host_sim/plant/ig_plant_human.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char g_out[65536];
static char g_err[16384];

static int run(const char *cmd)
{
    return ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err);
}

/* binaries (as the docs name them) and the command that prints their help */
typedef struct {
    const char *doc_name;
    const char *help_cmd;
} binary;

/* ig-sim's subcommands are read from `ig-sim --help` (so a new one is
 * covered without editing this list); the others are fixed. */
static const binary k_fixed[] = {
    {"impactguard", "build/impactguard --help"},
    {"ig-plant", "build/ig-plant --help"},
    {"ig-demo", "build/ig-demo --help"},
    {"ig-audit design", "build/ig-audit design --help"},
    {"ig-audit log", "build/ig-audit log --help"},
    {"ig-audit", "build/ig-audit --help"},
    {"ig-mapgen", "build/ig-mapgen --help"},
    {"ig-proto-busload", "build/ig-proto-busload --help"},
    {"ig-proto-encode", "build/ig-proto-encode --help"},
    {"ig-proto-dbcinfo", "build/ig-proto-dbcinfo --help"},
};
#define MAX_BINARIES 32u
static binary k_binaries[MAX_BINARIES];
static char g_names[MAX_BINARIES][2][64];
static size_t N_BINARIES;

static int run(const char *cmd);

/* the fixed binaries, then "ig-sim SUB" for each subcommand ig-sim lists,
 * then "ig-sim" itself (longest names first for binary_of) */
static void list_binaries(void)
{
    N_BINARIES = 0u;
    for (size_t i = 0; i < sizeof k_fixed / sizeof k_fixed[0]; i++) {
        k_binaries[N_BINARIES++] = k_fixed[i];
    }
    IG_CHECK_EQ_INT(run("build/ig-sim --help"), 0);
    const char *p = strstr(g_out, "commands:");
    IG_CHECK(p != NULL);
    unsigned subs = 0u;
    while ((p != NULL) && ((p = strchr(p, '\n')) != NULL) && (N_BINARIES + 1u < MAX_BINARIES)) {
        p++;
        char name[32];
        if ((p[0] != ' ') || (sscanf(p, " %31[a-z0-9_-]", name) != 1)) {
            continue;
        }
        snprintf(g_names[N_BINARIES][0], sizeof g_names[0][0], "ig-sim %s", name);
        snprintf(g_names[N_BINARIES][1], sizeof g_names[0][1], "build/ig-sim %s --help", name);
        k_binaries[N_BINARIES].doc_name = g_names[N_BINARIES][0];
        k_binaries[N_BINARIES].help_cmd = g_names[N_BINARIES][1];
        N_BINARIES++;
        subs++;
    }
    IG_CHECK_GE(subs, 7u); /* collide, table, iso, map, reflect, urdf2c, limit, ... */
    k_binaries[N_BINARIES].doc_name = "ig-sim";
    k_binaries[N_BINARIES].help_cmd = "build/ig-sim --help";
    N_BINARIES++;
}

static char g_help[MAX_BINARIES][32768];

static void test_every_help_exits_0(void)
{
    list_binaries();
    for (size_t b = 0; b < N_BINARIES; b++) {
        const int rc = run(k_binaries[b].help_cmd);
        IG_CHECK_MSG(rc == 0, k_binaries[b].help_cmd);
        IG_CHECK_MSG(strstr(g_out, "usage") != NULL, k_binaries[b].help_cmd);
        memcpy(g_help[b], g_out, sizeof g_help[b] - 1u);
        g_help[b][sizeof g_help[b] - 1u] = '\0';
    }
}

/* The binary a text starts with (after an optional "build/"), longest
 * name first; -1 if none. */
static int binary_of(const char *t)
{
    while ((*t == ' ') || (*t == '$')) {
        t++;
    }
    if (strncmp(t, "build/", 6) == 0) {
        t += 6;
    }
    for (size_t b = 0; b < N_BINARIES; b++) {
        const size_t n = strlen(k_binaries[b].doc_name);
        if ((strncmp(t, k_binaries[b].doc_name, n) == 0) && ((t[n] == ' ') || (t[n] == '\0'))) {
            return (int)b;
        }
    }
    return -1;
}

static unsigned g_checked;

/* Checks every --option in text[0..len) against binary b's help. */
static void check_options(const char *doc, int b, const char *text, size_t len)
{
    for (size_t i = 0; i + 2 < len; i++) {
        if ((text[i] != '-') || (text[i + 1] != '-') || !islower((unsigned char)text[i + 2]) ||
            ((i > 0) && (text[i - 1] != ' ') && (text[i - 1] != '[') && (text[i - 1] != '|') && (text[i - 1] != '('))) {
            continue;
        }
        char opt[64];
        size_t n = 0;
        while ((i + n < len) && (n + 1 < sizeof opt) &&
               (islower((unsigned char)text[i + n]) || isdigit((unsigned char)text[i + n]) || (text[i + n] == '-'))) {
            opt[n] = text[i + n];
            n++;
        }
        opt[n] = '\0';
        while ((n > 2) && (opt[n - 1] == '-')) {
            opt[--n] = '\0';
        }
        /* the option as a whole word in the help */
        bool found = false;
        for (const char *p = strstr(g_help[b], opt); p != NULL; p = strstr(p + 1, opt)) {
            const char after = p[n];
            if (!(islower((unsigned char)after) || isdigit((unsigned char)after) || (after == '-'))) {
                found = true;
                break;
            }
        }
        char msg[256];
        snprintf(msg, sizeof msg, "%s names %s for %s, its --help does not", doc, opt, k_binaries[b].doc_name);
        IG_CHECK_MSG(found, msg);
        g_checked++;
        i += n;
    }
}

static void test_documented_options_are_in_the_help(void)
{
    static const char *const docs[] = {"README.md", "docs/configuration.md", "docs/simulator.md", "docs/audit.md",
                                       "docs/protocol.md", "docs/monitor.md", "docs/architecture.md", "docs/hal.md",
                                       "docs/model.md"};
    static char buf[400000];
    for (size_t d = 0; d < sizeof docs / sizeof docs[0]; d++) {
        const size_t len = ig_test_proc_read_file(docs[d], buf, sizeof buf);
        IG_CHECK_MSG(len > 0u, docs[d]);
        bool in_block = false;
        int table_binary = -1; /* option tables: "| `--x ...` |" rows under a binary's heading */
        for (size_t pos = 0; pos < len;) {
            size_t end = pos;
            while ((end < len) && (buf[end] != '\n')) {
                end++;
            }
            const char *line = buf + pos;
            const size_t ll = end - pos;
            if ((ll >= 3) && (strncmp(line, "```", 3) == 0)) {
                in_block = !in_block;
            } else if (in_block) {
                char tmp[1024];
                snprintf(tmp, sizeof tmp, "%.*s", (int)((ll < 1023) ? ll : 1023), line);
                const int b = binary_of(tmp);
                if (b >= 0) {
                    check_options(docs[d], b, tmp, strlen(tmp));
                }
            } else {
                if ((ll > 1) && (line[0] == '#')) {
                    char tmp[256];
                    snprintf(tmp, sizeof tmp, "%.*s", (int)((ll < 255) ? ll : 255), line);
                    const char *tick = strchr(tmp, '`');
                    table_binary = (tick != NULL) ? binary_of(tick + 1) : -1;
                    if ((table_binary < 0) && (strstr(tmp, "Configuring `impactguard`") != NULL)) {
                        table_binary = 0;
                    }
                }
                /* `...` spans that start with a binary */
                for (size_t i = 0; i < ll; i++) {
                    if (line[i] != '`') {
                        continue;
                    }
                    size_t j = i + 1;
                    while ((j < ll) && (line[j] != '`')) {
                        j++;
                    }
                    if (j >= ll) {
                        break;
                    }
                    char span[1024];
                    snprintf(span, sizeof span, "%.*s", (int)((j - i - 1 < 1023) ? (j - i - 1) : 1023), line + i + 1);
                    const int b = binary_of(span);
                    if (b >= 0) {
                        check_options(docs[d], b, span, strlen(span));
                    } else if ((table_binary >= 0) && (strncmp(line, "| `--", 5) == 0) && (i == 2)) {
                        check_options(docs[d], table_binary, span, strlen(span));
                    }
                    i = j;
                }
            }
            pos = (end < len) ? end + 1 : end;
        }
    }
    printf("checked %u documented options\n", g_checked);
    IG_CHECK_GT(g_checked, 40); /* the scan found the documented options */
}

/* Every option a program's parser names (the "--x" in its string literals,
 * comments left out) is in its --help: the other direction of the check
 * above, so an option added to a parser without its help line fails here. */
static void test_every_parsed_option_is_in_the_help(void)
{
    static const struct {
        const char *src;
        const char *help_cmd;
    } k_sources[] = {
        {"firmware/targets/linux/main_linux.c", "build/impactguard --help"},
        {"host_sim/plant/ig_plant_main.c", "build/ig-plant --help"},
        {"host_sim/demo/ig_demo_main.c", "build/ig-demo --help"},
        {"host_sim/audit/ig_audit_main.c", "build/ig-audit --help"},
        {"host_sim/ig_sim/cmd_collide.c", "build/ig-sim collide --help"},
        {"models/collision/ig_collision_cli.c", "build/ig-sim collide --help"},
        {"host_sim/ig_sim/cmd_table.c", "build/ig-sim table --help"},
        {"host_sim/ig_sim/cmd_iso.c", "build/ig-sim iso --help"},
        {"host_sim/ig_sim/cmd_reflect.c", "build/ig-sim reflect --help"},
        {"host_sim/ig_sim/cmd_urdf2c.c", "build/ig-sim urdf2c --help"},
        {"host_sim/ig_sim/cmd_limit.c", "build/ig-sim limit --help"},
        {"models/safety_map/ig_safety_map_gen_collision.c", "build/ig-mapgen --help"},
    };
    static char src[200000];
    unsigned checked = 0u;
    for (size_t f = 0; f < sizeof k_sources / sizeof k_sources[0]; f++) {
        const size_t len = ig_test_proc_read_file(k_sources[f].src, src, sizeof src);
        IG_CHECK_MSG(len > 0u, k_sources[f].src);
        IG_CHECK_EQ_INT(run(k_sources[f].help_cmd), 0);
        static char help[65536];
        memcpy(help, g_out, sizeof help - 1u);
        help[sizeof help - 1u] = '\0';
        bool in_comment = false, in_lit = false;
        for (size_t i = 0; i < len; i++) {
            if (in_comment) {
                if ((src[i] == '*') && (src[i + 1] == '/')) {
                    in_comment = false;
                    i++;
                }
                continue;
            }
            if (!in_lit && (src[i] == '/') && (src[i + 1] == '*')) {
                in_comment = true;
                i++;
                continue;
            }
            if ((src[i] == '"') && ((i == 0) || (src[i - 1] != '\\') || (src[i - 2] == '\\'))) {
                in_lit = !in_lit;
                continue;
            }
            if (!in_lit || (src[i] != '-') || (src[i + 1] != '-') || !islower((unsigned char)src[i + 2])) {
                continue;
            }
            const char prev = src[i - 1];
            if ((prev != '"') && (prev != ' ') && (prev != '[') && (prev != '|') && (prev != '(')) {
                continue;
            }
            char opt[64];
            size_t n = 0;
            while ((n + 1 < sizeof opt) &&
                   (islower((unsigned char)src[i + n]) || isdigit((unsigned char)src[i + n]) || (src[i + n] == '-'))) {
                opt[n] = src[i + n];
                n++;
            }
            opt[n] = '\0';
            i += n - 1u;
            if (strcmp(opt, "--help") == 0) {
                continue;
            }
            bool found = false;
            for (const char *p = strstr(help, opt); p != NULL; p = strstr(p + 1, opt)) {
                const char after = p[n];
                if (!(islower((unsigned char)after) || isdigit((unsigned char)after) || (after == '-'))) {
                    found = true;
                    break;
                }
            }
            char msg[256];
            snprintf(msg, sizeof msg, "%s parses %s, '%s' does not list it", k_sources[f].src, opt,
                     k_sources[f].help_cmd);
            IG_CHECK_MSG(found, msg);
            checked++;
        }
    }
    printf("checked %u parsed options\n", checked);
    IG_CHECK_GT(checked, 60);
}

static void expect_refused(const char *cmd, const char *must_name)
{
    const int rc = run(cmd);
    IG_CHECK_MSG(rc == 2, cmd);
    IG_CHECK_MSG(strstr(g_err, must_name) != NULL, cmd);
}

static void test_numbers_are_decimal(void)
{
    expect_refused("build/ig-sim collide --part nasal --mass 0x10 --speed 1", "--mass");
    expect_refused("build/ig-sim collide --part nasal --mass 4 --speed 0x1p-1", "--speed");
    expect_refused("build/ig-sim table --part nasal --mass 0x43", "--mass");
    expect_refused("build/ig-sim iso --region nasal --mass 0x4", "--mass");
    expect_refused("build/ig-sim reflect --robot panda --q 0,0,0,-1,0,1,0x0 --dir 1,0,0", "--q");
    expect_refused("build/ig-sim limit --robot panda --q 0,-0.785,0,-2.356,0,1.571,0.785 --dq-cmd 0x1,0,0,0,0,0,0",
                   "--dq-cmd");
    expect_refused("build/ig-audit design --robot panda --payload 0x1", "--payload");
    expect_refused("build/ig-audit design --robot panda --samples 1e3", "--samples");
    expect_refused("build/impactguard --can vcan0 --robot panda --rate 0x3e8", "--rate");
    expect_refused("build/ig-plant --can vcan0 --scenario x --seed 0x10", "--seed");
    expect_refused("build/ig-plant --can vcan0 --scenario x --ext-window 0x1,1", "--ext-window");
    expect_refused("build/ig-mapgen --threads 0x2 --out build/none", "--threads");
    /* the human file's numbers too (docs/simulator.md: decimal) */
    static ig_plant_human h;
    char herr[256];
    const char *hex = "position 0x1p-1 0.47 -0.25\n";
    IG_CHECK(ig_plant_human_parse(hex, strlen(hex), "h.txt", &h, herr, sizeof herr) != IG_OK);
    IG_CHECK(strncmp(herr, "h.txt:1:", 8) == 0);
    const char *dec = "position 0.5 0.47 -0.25\n";
    IG_CHECK_EQ_INT(ig_plant_human_parse(dec, strlen(dec), "h.txt", &h, herr, sizeof herr), IG_OK);
    /* decimal forms stay accepted */
    IG_CHECK_EQ_INT(run("build/ig-sim collide --part nasal --mass 4.0e0 --speed .5 --json"), 0);
}

static void test_repeated_options_are_errors(void)
{
    expect_refused("build/ig-sim collide --part nasal --mass 4 --mass 67 --speed 1", "--mass given twice");
    expect_refused("build/ig-sim iso --region nasal --region chest --mass 4", "--region given twice");
    expect_refused("build/impactguard --can vcan0 --robot panda --rate 1000 --rate 250", "--rate given twice");
    expect_refused("build/ig-plant --can vcan0 --scenario x --seed 1 --seed 2", "--seed given twice");
    expect_refused("build/ig-demo --svg a.svg --svg b.svg", "--svg given twice");
    expect_refused("build/ig-audit log x.log --robot panda --robot ur5e", "--robot given twice");
    expect_refused("build/ig-audit design --robot panda --seed 1 --seed 2", "--seed given twice");
    expect_refused("build/ig-mapgen --out build/none --out build/none2", "--out given twice");
    /* urdf2c's --point is one per monitored point: repeatable */
    IG_CHECK(run("build/ig-sim urdf2c x.urdf --name x --point a:l:0,0,0:0.1 --point b:l:0,0,0:0.1") == 2);
    IG_CHECK(strstr(g_err, "twice") == NULL);
}

static void test_strict_parser(void)
{
    static const char *const good[] = {"0", "5", "-0.25", ".5", "5.", "1e-3", "+2", "1E3", "12345678.25"};
    static const char *const bad[] = {"", " 5", "5 ", "0x10", "0x1p4", "inf", "nan", "-inf", "1e", "1e+", ".", "-",
                                      "1,5", "5kg", "1..2", "e3", "--1"};
    double v = 0.0;
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        IG_CHECK_MSG(ig_args_decimal(good[i], -1e9, 1e9, &v), good[i]);
    }
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        IG_CHECK_MSG(!ig_args_decimal(bad[i], -1e9, 1e9, &v), bad[i]);
    }
    IG_CHECK(!ig_args_decimal(NULL, 0, 1, &v));
    IG_CHECK(!ig_args_decimal("1e400", -1e308, 1e308, &v));
    IG_CHECK(!ig_args_decimal("2", 0, 1, &v));
    uint64_t u = 0;
    IG_CHECK(ig_args_uint("010", 0, 100, &u) && (u == 10u));
    IG_CHECK(!ig_args_uint("0x10", 0, 100, &u));
    IG_CHECK(!ig_args_uint("-1", 0, 100, &u));
    IG_CHECK(!ig_args_uint("+1", 0, 100, &u));
    IG_CHECK(!ig_args_uint("99999999999999999999999", 0, UINT64_MAX, &u));
    int64_t s = 0;
    IG_CHECK(ig_args_integer("0x7FF", 0, 0x7FF, &s) && (s == 0x7FF));
    IG_CHECK(ig_args_integer("010", 0, 100, &s) && (s == 10)); /* never octal */
    IG_CHECK(ig_args_integer("-5", -10, 10, &s) && (s == -5));
    IG_CHECK(!ig_args_integer("0x", 0, 100, &s));
    IG_CHECK(!ig_args_integer("-0x5", -10, 10, &s));
    IG_CHECK(!ig_args_integer("1.0", 0, 10, &s));
    uint32_t h = 0;
    IG_CHECK(ig_args_hex("080", 0x7FF, &h) && (h == 0x80u));
    IG_CHECK(ig_args_hex("0x80", 0x7FF, &h) && (h == 0x80u));
    IG_CHECK(!ig_args_hex("800", 0x7FF, &h));
    IG_CHECK(!ig_args_hex("-1", 0x7FF, &h));
    double l[3];
    IG_CHECK_EQ_INT(ig_args_decimal_list("1,-2.5,3e1", l, 3), 3);
    IG_CHECK_EQ_DBL(l[2], 30.0);
    IG_CHECK_EQ_INT(ig_args_decimal_list("1,,3", l, 3), -1);
    IG_CHECK_EQ_INT(ig_args_decimal_list("1,0x3", l, 3), -1);
    IG_CHECK_EQ_INT(ig_args_decimal_list("1,nan", l, 3), -2);
    IG_CHECK_EQ_INT(ig_args_decimal_list("1,2,3,4", l, 3), 4);
    char *argv[] = {"p", "--a", "1", "--b", "--a", "2", NULL};
    char err[200];
    IG_CHECK(!ig_args_check_repeats(6, argv, 1, "p", NULL, err, sizeof err));
    IG_CHECK(strstr(err, "--a given twice") != NULL);
    static const char *const rep[] = {"--a", NULL};
    IG_CHECK(ig_args_check_repeats(6, argv, 1, "p", rep, err, sizeof err));
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_every_help_exits_0);
    IG_RUN(test_documented_options_are_in_the_help);
    IG_RUN(test_every_parsed_option_is_in_the_help);
    IG_RUN(test_numbers_are_decimal);
    IG_RUN(test_repeated_options_are_errors);
    IG_RUN(test_strict_parser);
    return ig_test_finish();
}
