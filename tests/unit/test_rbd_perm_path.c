/* The rigid-body update's specialisation of fixed rotations that are signed
 * permutations (ig_rbd_model.fixed_is_perm, set at init: joint frames
 * turned by multiples of 90 degrees, as in every shipped arm) gives the same
 * state as the general 3x3 path, bit for bit (the products it skips have
 * exact zero terms), in float and double; and init recognises the shipped
 * arms' fixed rotations as such. The general path itself is checked against
 * independent computations in test_rbd_independent.c. */
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <string.h>

static ig_rbd_model_f g_mf;
static ig_rbd_model_f g_mf_gen;
static ig_rbd_model_d g_md;
static ig_rbd_model_d g_md_gen;
static ig_rbd_state_f g_sf;
static ig_rbd_state_f g_sf_gen;
static ig_rbd_state_d g_sd;
static ig_rbd_state_d g_sd_gen;

/* every float of the state compared with == (so -0 equals +0) */
#define SAME_ARRAY(a, b, count, bad)          \
    do {                                      \
        for (size_t k_ = 0; k_ < (count); k_++) { \
            if (!((a)[k_] == (b)[k_])) {      \
                (bad)++;                      \
            }                                 \
        }                                     \
    } while (0)

static void test_shipped_arms_use_the_permutation_path(void)
{
    const char *names[] = {"panda", "panda_hand", "iiwa14", "ur5e", "test_1link", "test_2link", "test_kr6"};
    for (int n = 0; n < 7; n++) {
        const ig_robot_desc *d = ig_robot_find(names[n]);
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&g_mf, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&g_md, d), IG_OK);
        for (unsigned i = 0; i < d->n_joints; i++) {
            IG_CHECK(g_mf.fixed_is_perm[i]);
            IG_CHECK(g_md.fixed_is_perm[i]);
            /* a signed permutation: entries exactly 0 or +-1 */
            for (unsigned k = 0; k < 9; k++) {
                const double v = g_md.fixed_rot[i][k];
                IG_CHECK(v == 0.0 || v == 1.0 || v == -1.0);
            }
        }
    }
}

static void test_permutation_path_equals_general_path(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 4242u);
    long bad = 0;
    long compared = 0;
    for (size_t r = 0; r < ig_robot_count(); r++) {
        const ig_robot_desc *d = ig_robot_at(r);
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&g_mf, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&g_md, d), IG_OK);
        ig_inertial pl = {1.5, {0.01, -0.02, 0.05}, {0.004, 0.005, 0.003, 0.0, 0.0, 0.0}};
        IG_CHECK_EQ_INT(ig_rbd_set_payload_f(&g_mf, &pl), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&g_md, &pl), IG_OK);
        g_mf_gen = g_mf;
        g_md_gen = g_md;
        for (unsigned i = 0; i < IG_MAX_JOINTS; i++) {
            g_mf_gen.fixed_is_perm[i] = false;
            g_md_gen.fixed_is_perm[i] = false;
        }
        for (int t = 0; t < 300; t++) {
            float qf[IG_MAX_JOINTS] = {0};
            double qd[IG_MAX_JOINTS] = {0};
            for (unsigned j = 0; j < d->n_joints; j++) {
                qd[j] = ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
                qf[j] = (float)qd[j];
                if (qf[j] < (float)d->joints[j].pos_min || qf[j] > (float)d->joints[j].pos_max) {
                    qf[j] = (float)(0.5 * (d->joints[j].pos_min + d->joints[j].pos_max));
                }
            }
            IG_CHECK_EQ_INT(ig_rbd_update_f(&g_mf, qf, &g_sf), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_f(&g_mf_gen, qf, &g_sf_gen), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_d(&g_md, qd, &g_sd), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_d(&g_md_gen, qd, &g_sd_gen), IG_OK);
            SAME_ARRAY(&g_sf.link_rot[0][0], &g_sf_gen.link_rot[0][0], (size_t)IG_MAX_JOINTS * 9u, bad);
            SAME_ARRAY(&g_sf.link_pos_m[0][0], &g_sf_gen.link_pos_m[0][0], (size_t)IG_MAX_JOINTS * 3u, bad);
            SAME_ARRAY(&g_sf.point_jv[0][0][0], &g_sf_gen.point_jv[0][0][0], (size_t)IG_MAX_POINTS * 3u * IG_MAX_JOINTS, bad);
            SAME_ARRAY(&g_sf.mass_matrix[0][0], &g_sf_gen.mass_matrix[0][0], (size_t)IG_MAX_JOINTS * IG_MAX_JOINTS, bad);
            SAME_ARRAY(&g_sf.lambda_inv[0][0], &g_sf_gen.lambda_inv[0][0], (size_t)IG_MAX_POINTS * 6u, bad);
            SAME_ARRAY(&g_sd.link_rot[0][0], &g_sd_gen.link_rot[0][0], (size_t)IG_MAX_JOINTS * 9u, bad);
            SAME_ARRAY(&g_sd.point_jv[0][0][0], &g_sd_gen.point_jv[0][0][0], (size_t)IG_MAX_POINTS * 3u * IG_MAX_JOINTS, bad);
            SAME_ARRAY(&g_sd.mass_matrix[0][0], &g_sd_gen.mass_matrix[0][0], (size_t)IG_MAX_JOINTS * IG_MAX_JOINTS, bad);
            SAME_ARRAY(&g_sd.lambda_inv[0][0], &g_sd_gen.lambda_inv[0][0], (size_t)IG_MAX_POINTS * 6u, bad);
            compared++;
        }
    }
    printf("  %ld configurations, %ld differing values\n", compared, bad);
    IG_CHECK_EQ_INT(bad, 0);
    IG_CHECK_GT(compared, 0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_shipped_arms_use_the_permutation_path);
    IG_RUN(test_permutation_path_equals_general_path);
    return ig_test_finish();
}
