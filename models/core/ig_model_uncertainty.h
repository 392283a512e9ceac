/* ig_model_uncertainty: the factor every contact force predicted by the
 * collision model (models/collision, the paper's 6-DOF model) is multiplied
 * by before it is compared with a tolerance. Freestanding (no includes).
 *
 * Requirement (issue 13): in every peak-force cell the paper publishes or
 * that an outside check gives, F_model x U >= s x F_paper, s the paper's
 * own worst crash-test/simulation spread. So U >= s / r_min, r_min the
 * smallest ours/paper force ratio. Terms (docs/model.md, "Model
 * uncertainty factor"; checked cell by cell by `ig-sim validate` and
 * tests/integration/test_collision_uncertainty_cover.c):
 *  1. s = 1.467: the paper against its crash tests, force columns
 *     Exp./Sim. of Tables III and V (Park, Song, Haddadin): worst Table V,
 *     0.2 m/s, 0.22 / 0.15 (chest; head: only Table III 2.0 m/s exceeds
 *     the simulation, 3.43 / 3.34 = 1.027). There is no crash test for the
 *     nose or the larynx; s is applied to every site.
 *  2. r_min = 0.655: our model against the paper's simulation, over every
 *     force cell of Tables III, V, VII, X (published) and VIII, IX
 *     (withheld in our copy; ratios from the outside check of issue 13,
 *     model psh-6dof-1.1: nose free 0.87-0.90, neck free 1.00-1.07, nose
 *     constrained 0.70-0.71, neck constrained 0.71-0.77, each group taken
 *     at its lower end). Smallest: Table V, 4.2 m/s, 4.25 kg, 2024 / 3090
 *     = 0.655 (the paper's robot was driven through the contact harder than
 *     our mass-scaled drive); next the constrained nose, 0.70, and the
 *     constrained larynx, 0.71. Unexplained after the hypothesis tests of
 *     docs/model.md; no model change.
 *  3. s / r_min = 1.467 / 0.655 = 2.239, rounded up to the next 0.05:
 *     2.25. One factor for every region and contact case: the largest
 *     shortfalls come from the robot's drive and stop, which act on every
 *     site (docs/model.md, "One factor or one per region").
 * It is an empirical spread (12 crash tests of one dummy, one outside
 * check), not a statistical bound. */
#ifndef IG_MODEL_UNCERTAINTY_H
#define IG_MODEL_UNCERTAINTY_H

#define IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT 2.25

#endif
