/* ig_model_uncertainty: the factor every contact force predicted by the
 * collision model (models/collision, the paper's 6-DOF model) is multiplied
 * by before it is compared with a tolerance. Freestanding (no includes).
 *
 * Derivation (docs/model.md, "Model uncertainty factor"):
 *  1. The paper against its crash tests (Park, Song, Haddadin, Tables III
 *     and V, force columns Sim./Exp.): where the experiment's force exceeds
 *     the simulation's, the worst ratio is Table V at 0.2 m/s,
 *     0.22 / 0.15 = 1.467 (chest; 1.44 at 0.7 m/s, 1.29 at 1.0 m/s; head:
 *     only Table III 2.0 m/s, 3.43 / 3.34 = 1.027).
 *  2. Our model against the paper's simulation (Tables III, V, VII, X,
 *     force cells): where the paper's force exceeds ours, the worst ratio
 *     is the unconstrained frontal bone, 2.51 / 2.279 = 1.101 (Table VII,
 *     1.5 m/s); every chest force cell is within 1.05 of ours or above it.
 *  Worst case of both, taken together regardless of site: 1.467 * 1.101 =
 *  1.616, rounded up to 1.65. It is an empirical spread from 12 crash tests,
 *  not a statistical bound. */
#ifndef IG_MODEL_UNCERTAINTY_H
#define IG_MODEL_UNCERTAINTY_H

#define IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT 1.65

#endif
