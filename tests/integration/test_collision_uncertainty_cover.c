/* The model-uncertainty factor covers the paper (issue 13): in every
 * peak-force cell of Tables III, V, VII-X, including the withheld VIII and
 * IX through the outside check's ratios, F_model x U >= spread x F_paper,
 * spread = the paper's worst crash-test/simulation force ratio (1.467).
 * And every exceedance the paper states (Sec. 4.3-4.4) is seen by the
 * factored model. Cells and statements: models/collision/ig_paper_cells.c. */
#include "models/collision/ig_paper_cells.h"
#include "models/core/ig_model_uncertainty.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void test_every_force_cell_is_covered(void)
{
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    const double u = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    int vii_to_x = 0;
    int failed = 0;
    for (size_t i = 0; i < n; i++) {
        if (cells[i].q != IG_PAPER_Q_FORCE) {
            continue;
        }
        ig_paper_eval e;
        IG_CHECK_EQ_INT(ig_paper_cell_evaluate(NULL, &cells[i], u, IG_PAPER_SPREAD, &e), IG_OK);
        const char *t = cells[i].table;
        if ((strcmp(t, "VII") == 0) || (strcmp(t, "VIII") == 0) || (strcmp(t, "IX") == 0) || (strcmp(t, "X") == 0)) {
            vii_to_x++;
        }
        printf("%-5s %-7s %-7s %6.2f kg %4.1f m/s  model %8.1f N  paper %8.1f N%s  ratio %.3f  FxU/(1.467 F_paper) %.3f%s\n",
               t, ig_collision_site_name(cells[i].site), cells[i].contact == IG_CONTACT_FREE ? "free" : "clamped",
               cells[i].mass_kg, cells[i].speed_m_s, e.model, e.paper, cells[i].withheld ? " (implied)" : "", e.ratio,
               e.covered, e.covers ? "" : "  NOT COVERED");
        failed += e.covers ? 0 : 1;
        IG_CHECK_GE(e.covered, 1.0);
    }
    printf("force cells not covered: %d\n", failed);
    /* Tables VII-X: 8 peak-force cells each (4 speeds, both cases) */
    IG_CHECK_EQ_INT(vii_to_x, 32);
}

static void test_stated_exceedances_are_seen(void)
{
    const ig_paper_statement *st = NULL;
    size_t n = ig_paper_statements(&st);
    IG_CHECK_GT(n, 0u);
    for (size_t i = 0; i < n; i++) {
        double v = 0.0;
        bool holds = false, covers = false;
        IG_CHECK_EQ_INT(ig_paper_statement_evaluate(NULL, &st[i], (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT, &v,
                                                    &holds, &covers),
                        IG_OK);
        printf("Sec. %s: %s: model %.4g, %s\n", st[i].where, st[i].text, v, holds ? "holds" : "DOES NOT HOLD");
        IG_CHECK(covers);
        IG_CHECK(holds);
    }
}

static void test_a_smaller_factor_is_caught(void)
{
    /* the check can fail: the factor of model version psh-6dof-1.1 before
     * issue 13 (1.65) leaves the constrained nose uncovered */
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    int uncovered = 0;
    for (size_t i = 0; i < n; i++) {
        ig_paper_eval e;
        if ((cells[i].q == IG_PAPER_Q_FORCE) && (ig_paper_cell_evaluate(NULL, &cells[i], 1.65, IG_PAPER_SPREAD, &e) == IG_OK) &&
            !e.covers) {
            uncovered++;
        }
    }
    IG_CHECK_GT(uncovered, 0);
    /* bad arguments are refused */
    ig_paper_eval e;
    IG_CHECK_EQ_INT(ig_paper_cell_evaluate(NULL, &cells[0], 0.5, IG_PAPER_SPREAD, &e), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_paper_cell_evaluate(NULL, &cells[0], NAN, IG_PAPER_SPREAD, &e), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_paper_cell_evaluate(NULL, NULL, 2.0, IG_PAPER_SPREAD, &e), IG_E_ARG);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_every_force_cell_is_covered);
    IG_RUN(test_stated_exceedances_are_seen);
    IG_RUN(test_a_smaller_factor_is_caught);
    return ig_test_finish();
}
