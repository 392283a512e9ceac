/* Validation of the collision model against every published cell of the
 * paper (Park, Song, Haddadin, Robotica): Tables III and V (simulation
 * columns), VII and X, as typed in models/collision/ig_paper_cells.c.
 *
 * Tolerance (issue 15, item 6): the stated accuracy of docs/model.md
 * ("Stated accuracy"), the same for every cell: 10 % of the paper's value
 * plus half a unit of its last printed digit. Never a window per kind of
 * cell. A cell outside it must be one of the listed disagreements (each
 * with its cause, in the table and in docs/model.md), and a listed cell
 * must still be outside it (a stale entry fails too), so the list is
 * exactly the remaining disagreement. Prints every comparison as a
 * markdown row. */
#include "models/collision/ig_paper_cells.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void check_table(const char *table)
{
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    int seen = 0;
    for (size_t i = 0; i < n; i++) {
        const ig_paper_cell *c = &cells[i];
        if (c->withheld || (strcmp(c->table, table) != 0)) {
            continue;
        }
        seen++;
        ig_paper_eval e;
        IG_CHECK_EQ_INT(ig_paper_cell_evaluate(NULL, c, 1.0, 1.0, &e), IG_OK);
        double tol = IG_PAPER_ACCURACY_REL * c->paper + 0.5 * c->printed_unit;
        printf("| %s | %s %s | %.2f kg %.1f m/s | %.4g | %.4g | %.3f | %s |\n", table, ig_collision_site_name(c->site),
               ig_paper_quantity_name(c->q), c->mass_kg, c->speed_m_s, c->paper, e.model, e.ratio,
               e.accurate ? "within" : (c->disagreement ? c->disagreement : "OUTSIDE, not listed"));
        /* independent of the module's verdict: the tolerance itself */
        IG_CHECK_EQ_INT(e.accurate ? 1 : 0, (fabs(e.model - c->paper) <= tol) ? 1 : 0);
        if (c->disagreement == NULL) {
            IG_CHECK_LE(fabs(e.model - c->paper), tol); /* the stated accuracy holds */
        } else {
            IG_CHECK_GT(fabs(e.model - c->paper), tol); /* a listed disagreement that is gone: update the list */
        }
    }
    IG_CHECK_GT(seen, 0);
}

static void test_table_iii_sim_columns(void)
{
    check_table("III");
}

static void test_table_v_sim_columns(void)
{
    check_table("V");
}

static void test_table_vii_frontal_bone(void)
{
    check_table("VII");
}

static void test_table_x_chest(void)
{
    check_table("X");
}

static void test_every_published_cell_is_there(void)
{
    /* Table III: 6 speeds x 5 columns; V: 6 x 4; VII: 4 x 7; X: 4 x 7 */
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    int count[4] = {0, 0, 0, 0};
    const char *names[4] = {"III", "V", "VII", "X"};
    for (size_t i = 0; i < n; i++) {
        for (int t = 0; t < 4; t++) {
            count[t] += (strcmp(cells[i].table, names[t]) == 0) ? 1 : 0;
        }
    }
    IG_CHECK_EQ_INT(count[0], 30);
    IG_CHECK_EQ_INT(count[1], 24);
    IG_CHECK_EQ_INT(count[2], 28);
    IG_CHECK_EQ_INT(count[3], 28);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    printf("| table | cell | where | paper | ours | ratio | stated accuracy |\n|---|---|---|---|---|---|---|\n");
    IG_RUN(test_table_vii_frontal_bone);
    IG_RUN(test_table_x_chest);
    IG_RUN(test_table_iii_sim_columns);
    IG_RUN(test_table_v_sim_columns);
    IG_RUN(test_every_published_cell_is_there);
    return ig_test_finish();
}
