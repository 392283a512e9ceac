/* One vocabulary of body regions (issue 14 item 5): the canonical names of
 * models/core/ig_body.h, their ISO/TS 15066 regions, and every CLI, JSON
 * value and document using them; old spellings accepted with a note on
 * stderr only where scripts may use them (ig-sim collide/table --part,
 * ig-sim iso --region). Runs build/ig-sim (made by `make all`). */
#include "models/core/ig_body.h"
#include "models/iso15066/ig_iso15066.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <string.h>

static void test_canonical_names_and_iso_mapping(void)
{
    static const char *const expect[IG_REGION_COUNT] = {"frontal", "nasal", "larynx", "chest"};
    for (int32_t r = 0; r < (int32_t)IG_REGION_COUNT; r++) {
        IG_CHECK_STR(ig_region_name(r), expect[r]);
        IG_CHECK_EQ_INT(ig_region_parse(expect[r]), r);
        IG_CHECK_EQ_INT(ig_region_parse_old_spelling(expect[r]), IG_REGION_COUNT);
        /* the core's ISO column is the ISO module's mapping */
        IG_CHECK_STR(ig_region_iso15066_name(r), ig_iso15066_region_name(ig_iso15066_region_for((ig_region)r)));
        /* and the ISO module calls that ISO region by the canonical name */
        IG_CHECK_STR(ig_iso15066_region_canonical_name(ig_iso15066_region_for((ig_region)r)), expect[r]);
    }
    IG_CHECK_STR(ig_region_name(-1), "none");
    IG_CHECK_STR(ig_region_name((int32_t)IG_REGION_COUNT), "none");
    IG_CHECK_STR(ig_region_iso15066_name(-1), "none");
    IG_CHECK_STR(ig_region_iso15066_name(IG_REGION_NASAL), "face");
    IG_CHECK_EQ_INT(ig_region_parse("nose"), IG_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_region_parse(NULL), IG_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_region_parse("nasalx"), IG_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_region_parse_old_spelling("nose"), IG_REGION_NASAL);
    IG_CHECK_EQ_INT(ig_region_parse_old_spelling("neck"), IG_REGION_LARYNX);
    IG_CHECK_EQ_INT(ig_region_parse_old_spelling(NULL), IG_REGION_COUNT);
    /* ISO-only regions keep their ISO names */
    IG_CHECK_STR(ig_iso15066_region_canonical_name(IG_ISO_HAND_FINGERS), "hand_fingers");
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        IG_CHECK_EQ_INT(ig_iso15066_region_parse(ig_iso15066_region_canonical_name((ig_iso_region)i)), i);
    }
}

static void test_collide_and_table_take_canonical_names(void)
{
    char out[8192], err[4096];
    static const char *const names[IG_REGION_COUNT] = {"frontal", "nasal", "larynx", "chest"};
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        char cmd[256], want[64];
        snprintf(cmd, sizeof cmd, "build/ig-sim collide --part %s --mass 4 --speed 0.5 --json", names[r]);
        IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, out, sizeof out, err, sizeof err), 0);
        snprintf(want, sizeof want, "\"part\":\"%s\"", names[r]);
        IG_CHECK_MSG(strstr(out, want) != NULL, cmd);
        snprintf(want, sizeof want, "\"iso_region\":\"%s\"", ig_region_iso15066_name(r));
        IG_CHECK_MSG(strstr(out, want) != NULL, cmd);
        IG_CHECK_MSG(err[0] == '\0', "no note for a canonical name");
    }
    IG_CHECK_EQ_INT(ig_test_proc_run_split("build/ig-sim table --part larynx --json", out, sizeof out, err, sizeof err),
                    0);
    IG_CHECK(strstr(out, "\"part\":\"larynx\"") != NULL);
}

static void test_old_spellings_work_with_a_note(void)
{
    char out[8192], err[4096];
    IG_CHECK_EQ_INT(ig_test_proc_run_split("build/ig-sim collide --part nose --mass 4 --speed 0.5 --json", out,
                                           sizeof out, err, sizeof err),
                    0);
    IG_CHECK(strstr(out, "\"part\":\"nasal\"") != NULL);
    IG_CHECK(strstr(err, "note") != NULL);
    IG_CHECK(strstr(err, "nasal") != NULL);
    IG_CHECK_EQ_INT(ig_test_proc_run_split("build/ig-sim table --part neck --json", out, sizeof out, err, sizeof err),
                    0);
    IG_CHECK(strstr(out, "\"part\":\"larynx\"") != NULL);
    IG_CHECK(strstr(err, "larynx") != NULL);
}

static void test_iso_uses_the_vocabulary_and_shows_the_iso_region(void)
{
    char out[8192], err[4096];
    IG_CHECK_EQ_INT(
        ig_test_proc_run_split("build/ig-sim iso --region nasal --mass 4 --json", out, sizeof out, err, sizeof err), 0);
    IG_CHECK(strstr(out, "\"region\":\"nasal\"") != NULL);
    IG_CHECK(strstr(out, "\"iso_region\":\"face\"") != NULL);
    IG_CHECK(err[0] == '\0');
    IG_CHECK_EQ_INT(
        ig_test_proc_run_split("build/ig-sim iso --region face --mass 4 --json", out, sizeof out, err, sizeof err), 0);
    IG_CHECK(strstr(out, "\"region\":\"nasal\"") != NULL);
    IG_CHECK(strstr(err, "note") != NULL);
    IG_CHECK_EQ_INT(ig_test_proc_run_split("build/ig-sim iso --region larynx --mass 4", out, sizeof out, err, sizeof err),
                    0);
    IG_CHECK(strstr(out, "larynx (ISO/TS 15066 region neck)") != NULL);
    IG_CHECK_EQ_INT(ig_test_proc_run_split("build/ig-sim iso --region hand_fingers --mass 4 --json", out, sizeof out,
                                           err, sizeof err),
                    0);
    IG_CHECK(strstr(out, "\"region\":\"hand_fingers\"") != NULL);
    IG_CHECK(err[0] == '\0');
}

/* The documents and the build use only the canonical names in commands. */
static void test_docs_use_the_canonical_names(void)
{
    static const char *const files[] = {"README.md", "Makefile", "docs/configuration.md", "docs/simulator.md",
                                        "docs/audit.md", "docs/protocol.md", "docs/model.md"};
    static const char *const banned[] = {"--part nose", "--part neck", "--region face", "--region neck",
                                         "--region skull_forehead", "site[nose]", "nose ", "nose,"};
    static char buf[400000];
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        const size_t n = ig_test_proc_read_file(files[f], buf, sizeof buf);
        IG_CHECK_MSG(n > 0u, files[f]);
        for (size_t b = 0; b < sizeof banned / sizeof banned[0]; b++) {
            char msg[160];
            snprintf(msg, sizeof msg, "%s uses the old spelling '%s'", files[f], banned[b]);
            IG_CHECK_MSG(strstr(buf, banned[b]) == NULL, msg);
        }
    }
    /* the table of names with their ISO regions is in docs/configuration.md */
    IG_CHECK(ig_test_proc_read_file("docs/configuration.md", buf, sizeof buf) > 0u);
    for (int32_t r = 0; r < (int32_t)IG_REGION_COUNT; r++) {
        char row[96];
        snprintf(row, sizeof row, "| `%s` | ", ig_region_name(r));
        IG_CHECK_MSG(strstr(buf, row) != NULL, row);
        snprintf(row, sizeof row, "`%s`", ig_region_iso15066_name(r));
        IG_CHECK_MSG(strstr(buf, row) != NULL, row);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_canonical_names_and_iso_mapping);
    IG_RUN(test_collide_and_table_take_canonical_names);
    IG_RUN(test_old_spellings_work_with_a_note);
    IG_RUN(test_iso_uses_the_vocabulary_and_shows_the_iso_region);
    IG_RUN(test_docs_use_the_canonical_names);
    return ig_test_finish();
}
