/* ig_rbd_reflect: queries on Lambda_v^-1, the surface model and the energy
 * bound (templated; contracts in ig_rbd_reflect_tmpl.h). Method in
 * docs/monitor.md ("The surface", "What the arm can bring"). */
#include "models/rbd/ig_rbd_reflect.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"
#include "models/core/ig_real.h"

#include <stddef.h>
#include <stdint.h>

typedef IG_SFX(ig_rbd_model) reflect_model;
typedef IG_SFX(ig_rbd_state) reflect_state;
typedef IG_SFX(ig_rbd_surface) rbd_surface;
typedef IG_SFX(ig_rbd_twists) rbd_twists;

#define ZERO IG_R(0.0)
#define ONE IG_R(1.0)

#if defined(IG_REAL_FLOAT)
#define INFLATE(x) ((x) * (IG_R(1.0) + (ig_real)IG_RBD_REFLECT_MARGIN_REL))
#else
#define INFLATE(x) (x)
#endif

static inline ig_real rmin(ig_real a, ig_real b)
{
    return (b < a) ? b : a;
}

static inline ig_real rabs(ig_real x)
{
    return (x < ZERO) ? -x : x;
}

static bool finite_d(double x)
{
    const double d = x - x;
    return (x == x) && (d == 0.0);
}

ig_status IG_SFX(ig_rbd_surface_init)(rbd_surface *sf, const ig_robot_desc *d, const ig_surface_desc *sd)
{
    if ((sf == NULL) || (d == NULL)) {
        return IG_E_ARG;
    }
    static reflect_model check; /* init time only: the description must be a valid one */
    ig_status st = IG_SFX(ig_rbd_model_init)(&check, d);
    if (st != IG_OK) {
        return st;
    }
    const uint32_t nj = (uint32_t)d->n_joints;
    const uint32_t nc = (sd != NULL) ? (uint32_t)sd->n_capsules : nj;
    if ((nc == 0u) || (nc > (uint32_t)IG_MAX_CAPSULES)) {
        return IG_E_CONFIG;
    }
    /* validate everything before writing */
    for (uint32_t j = 0u; (sd != NULL) && (j < nj); j++) {
        const double a = sd->joint_accel_max_rad_s2[j];
        if (!finite_d(a)) {
            return IG_E_NONFINITE;
        }
        if (!(a > 0.0)) {
            return IG_E_CONFIG;
        }
    }
    for (uint32_t c = 0u; (sd != NULL) && (c < nc); c++) {
        const ig_capsule_desc *cd = &sd->capsules[c];
        for (uint32_t k = 0u; k < 3u; k++) {
            if (!finite_d(cd->a_m[k]) || !finite_d(cd->b_m[k])) {
                return IG_E_NONFINITE;
            }
        }
        if (!finite_d(cd->radius_m)) {
            return IG_E_NONFINITE;
        }
        if (!(cd->radius_m >= 0.0) || (cd->radius_m > 1.0) ||
            ((cd->link >= d->n_joints) && (cd->link != (uint8_t)IG_LINK_FLANGE))) {
            return IG_E_CONFIG;
        }
    }
    sf->n_capsules = (uint8_t)nc;
    sf->n_joints = d->n_joints;
    sf->from_skeleton = (sd == NULL);
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        double a = 0.0;
        if (j < nj) {
            a = (sd != NULL) ? sd->joint_accel_max_rad_s2[j] : IG_SURFACE_DEFAULT_ACCEL_RAD_S2;
        }
        sf->accel_max[j] = (ig_real)a;
    }
    for (uint32_t c = 0u; c < (uint32_t)IG_MAX_CAPSULES; c++) {
        double a[3] = {0.0, 0.0, 0.0};
        double b[3] = {0.0, 0.0, 0.0};
        double r = 0.0;
        uint8_t link = 0u;
        const char *name = "";
        if ((c < nc) && (sd != NULL)) {
            const ig_capsule_desc *cd = &sd->capsules[c];
            ig_rbd_offset_to_aligned_d(d, cd->link, cd->a_m, a, &link);
            ig_rbd_offset_to_aligned_d(d, cd->link, cd->b_m, b, &link);
            r = cd->radius_m;
            name = (cd->name != NULL) ? cd->name : "";
        } else if (c < nc) {
            /* the default: joint origin c to the next joint origin (the flange) */
            const double *next = ((c + 1u) < nj) ? d->joints[c + 1u].origin_xyz_m : d->flange_xyz_m;
            const double zero3[3] = {0.0, 0.0, 0.0};
            ig_rbd_offset_to_aligned_d(d, (uint8_t)c, zero3, a, &link);
            ig_rbd_offset_to_aligned_d(d, (uint8_t)c, next, b, &link);
            r = IG_SURFACE_DEFAULT_RADIUS_M;
            name = d->joints[c].name;
        } else {
            /* unused: zeros */
        }
        sf->link[c] = link;
        for (uint32_t k = 0u; k < 3u; k++) {
            sf->a_m[c][k] = (ig_real)a[k];
            sf->b_m[c][k] = (ig_real)b[k];
        }
        sf->radius_m[c] = (ig_real)r;
        sf->name[c] = name;
    }
    return IG_OK;
}

ig_real IG_SFX(ig_rbd_quad_form)(const ig_real a[6], const ig_real u[3])
{
    return (a[0] * u[0] * u[0]) + (a[1] * u[1] * u[1]) + (a[2] * u[2] * u[2]) +
           (IG_R(2.0) * ((a[3] * u[0] * u[1]) + (a[4] * u[0] * u[2]) + (a[5] * u[1] * u[2])));
}

static ig_real bilinear(const ig_real a[6], const ig_real u[3], const ig_real w[3])
{
    return (a[0] * u[0] * w[0]) + (a[1] * u[1] * w[1]) + (a[2] * u[2] * w[2]) +
           (a[3] * ((u[0] * w[1]) + (u[1] * w[0]))) + (a[4] * ((u[0] * w[2]) + (u[2] * w[0]))) +
           (a[5] * ((u[1] * w[2]) + (u[2] * w[1])));
}

ig_real IG_SFX(ig_rbd_mass_from_quad)(ig_real q)
{
    const ig_real inv_cap = (ig_real)(1.0 / IG_RBD_MASS_CAP_KG);
#if defined(IG_REAL_FLOAT)
    const ig_real qs = (q * (ONE - (ig_real)IG_RBD_REFLECT_MARGIN_REL)) - (ig_real)IG_RBD_FLOAT_ABS_MARGIN_PER_KG;
#else
    const ig_real qs = q;
#endif
    ig_real m = (ig_real)IG_RBD_MASS_CAP_KG;
    if (qs > inv_cap) { /* false for NaN */
        m = ONE / qs;
    }
    return m;
}

ig_real IG_SFX(ig_rbd_arc_masses)(const ig_real lambda_inv[6], const ig_real u1[3], const ig_real u2[3], ig_real *m_u1,
                                  ig_real *m_u2)
{
    ig_real d = (u1[0] * u2[0]) + (u1[1] * u2[1]) + (u1[2] * u2[2]);
    ig_real e2[3];
    e2[0] = u2[0] - (d * u1[0]);
    e2[1] = u2[1] - (d * u1[1]);
    e2[2] = u2[2] - (d * u1[2]);
    ig_real s = IG_SFX(ig_sqrt)((e2[0] * e2[0]) + (e2[1] * e2[1]) + (e2[2] * e2[2]));
    ig_real qa = IG_SFX(ig_rbd_quad_form)(lambda_inv, u1);
    ig_real q2 = IG_SFX(ig_rbd_quad_form)(lambda_inv, u2);
    ig_real qmin = rmin(qa, q2);
    *m_u1 = IG_SFX(ig_rbd_mass_from_quad)(qa);
    *m_u2 = IG_SFX(ig_rbd_mass_from_quad)(q2);
    /* the fixed cost path is taken every time; only the selection depends on the data */
    const ig_real s_min = IG_R(1.0e-3);
    ig_real inv_s = (s > s_min) ? (ONE / s) : ZERO;
    e2[0] *= inv_s;
    e2[1] *= inv_s;
    e2[2] *= inv_s;
    ig_real b = bilinear(lambda_inv, u1, e2);
    ig_real c = IG_SFX(ig_rbd_quad_form)(lambda_inv, e2);
    ig_real half_diff = IG_R(0.5) * (qa - c);
    ig_real rad = IG_SFX(ig_sqrt)((half_diff * half_diff) + (b * b));
    ig_real lmin = (IG_R(0.5) * (qa + c)) - rad;
    /* eigenvector of [[qa, b], [b, c]] for lmin: take the better-conditioned form */
    ig_real w1a = b;
    ig_real w2a = lmin - qa;
    ig_real w1b = lmin - c;
    ig_real w2b = b;
    bool use_a = ((w1a * w1a) + (w2a * w2a)) >= ((w1b * w1b) + (w2b * w2b));
    ig_real w1 = use_a ? w1a : w1b;
    ig_real w2 = use_a ? w2a : w2b;
    bool inside = false;
    if ((s > s_min) && (((w1 * w1) + (w2 * w2)) > ZERO)) {
        /* u2 = (d, s) in the (u1, e2) basis; w = alpha*u1 + beta*u2 */
        ig_real beta = w2 / s;
        ig_real alpha = w1 - (beta * d);
        inside = ((alpha >= ZERO) && (beta >= ZERO)) || ((alpha <= ZERO) && (beta <= ZERO));
    } else if ((s > s_min) && (rad <= ZERO)) {
        inside = true; /* isotropic in the plane: every direction is the same */
    } else {
        inside = false;
    }
    if (inside) {
        qmin = rmin(qmin, lmin);
    }
    return IG_SFX(ig_rbd_mass_from_quad)(qmin);
}

void IG_SFX(ig_rbd_point_velocities)(const reflect_state *rbd, uint8_t p, const ig_real dq_a[], const ig_real dq_b[],
                                     ig_real va[3], ig_real vb[3])
{
    ig_real a0 = ZERO;
    ig_real a1 = ZERO;
    ig_real a2 = ZERO;
    ig_real b0 = ZERO;
    ig_real b1 = ZERO;
    ig_real b2 = ZERO;
    const bool ok = (rbd != NULL) && rbd->valid && (p < rbd->n_points) && ((uint32_t)p < (uint32_t)IG_MAX_POINTS);
    IG_ASSERT(ok);
    if (ok) {
        const uint32_t k = (uint32_t)rbd->point_link[p];
        const ig_real *j0 = rbd->point_jv[p][0];
        const ig_real *j1 = rbd->point_jv[p][1];
        const ig_real *j2 = rbd->point_jv[p][2];
        for (uint32_t j = 0u; (j <= k) && (j < (uint32_t)IG_MAX_JOINTS); j++) {
            const ig_real da = dq_a[j];
            const ig_real db = dq_b[j];
            a0 += j0[j] * da;
            a1 += j1[j] * da;
            a2 += j2[j] * da;
            b0 += j0[j] * db;
            b1 += j1[j] * db;
            b2 += j2[j] * db;
        }
    }
    va[0] = a0;
    va[1] = a1;
    va[2] = a2;
    vb[0] = b0;
    vb[1] = b1;
    vb[2] = b2;
}

void IG_SFX(ig_rbd_link_twists)(const reflect_model *m, const reflect_state *s, const ig_real dq[], rbd_twists *t)
{
    const bool ok = (m != NULL) && (s != NULL) && s->valid && (s->n_joints == m->n_joints);
    IG_ASSERT(ok);
    const uint32_t n = ok ? (uint32_t)s->n_joints : 0u;
    ig_real w0 = ZERO;
    ig_real w1 = ZERO;
    ig_real w2 = ZERO;
    ig_real n0 = ZERO;
    ig_real n1 = ZERO;
    ig_real n2 = ZERO;
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        if (j < n) {
            const ig_real *z = s->joint_axis[j];
            const ig_real *o = s->link_pos_m[j];
            const ig_real q = dq[j];
            if (m->joint_is_prismatic[j]) {
                n0 += z[0] * q;
                n1 += z[1] * q;
                n2 += z[2] * q;
            } else {
                /* z x (p - o) = z x p + o x z */
                w0 += z[0] * q;
                w1 += z[1] * q;
                w2 += z[2] * q;
                n0 += ((o[1] * z[2]) - (o[2] * z[1])) * q;
                n1 += ((o[2] * z[0]) - (o[0] * z[2])) * q;
                n2 += ((o[0] * z[1]) - (o[1] * z[0])) * q;
            }
            t->w[j][0] = w0;
            t->w[j][1] = w1;
            t->w[j][2] = w2;
            t->n[j][0] = n0;
            t->n[j][1] = n1;
            t->n[j][2] = n2;
        } else {
            for (uint32_t k = 0u; k < 3u; k++) {
                t->w[j][k] = ZERO;
                t->n[j][k] = ZERO;
            }
        }
    }
}

void IG_SFX(ig_rbd_capsule_ends)(const rbd_surface *sf, const reflect_state *s, uint8_t c, ig_real a[3], ig_real b[3])
{
    const bool ok = (sf != NULL) && (s != NULL) && (c < sf->n_capsules) && ((uint32_t)c < (uint32_t)IG_MAX_CAPSULES) &&
                    (sf->link[c] < s->n_joints);
    IG_ASSERT(ok);
    for (uint32_t i = 0u; i < 3u; i++) {
        a[i] = ZERO;
        b[i] = ZERO;
    }
    if (ok) {
        const uint32_t k = (uint32_t)sf->link[c];
        const ig_real *r = s->link_rot[k];
        const ig_real *o = s->link_pos_m[k];
        const ig_real *pa = sf->a_m[c];
        const ig_real *pb = sf->b_m[c];
        for (uint32_t i = 0u; i < 3u; i++) {
            const ig_real *ri = &r[(size_t)i * 3u];
            a[i] = o[i] + ((ri[0] * pa[0]) + (ri[1] * pa[1]) + (ri[2] * pa[2]));
            b[i] = o[i] + ((ri[0] * pb[0]) + (ri[1] * pb[1]) + (ri[2] * pb[2]));
        }
    }
}

static ig_real point_speed(const ig_real w[3], const ig_real n[3], const ig_real p[3])
{
    const ig_real v0 = ((w[1] * p[2]) - (w[2] * p[1])) + n[0];
    const ig_real v1 = ((w[2] * p[0]) - (w[0] * p[2])) + n[1];
    const ig_real v2 = ((w[0] * p[1]) - (w[1] * p[0])) + n[2];
    return IG_SFX(ig_sqrt)((v0 * v0) + (v1 * v1) + (v2 * v2));
}

ig_real IG_SFX(ig_rbd_capsule_speed_bound)(const rbd_surface *sf, uint8_t c, const ig_real a[3], const ig_real b[3],
                                           const rbd_twists *t, uint8_t *fast_end)
{
    const bool ok = (sf != NULL) && (c < sf->n_capsules) && ((uint32_t)c < (uint32_t)IG_MAX_CAPSULES);
    IG_ASSERT(ok);
    const uint32_t cc = ok ? (uint32_t)c : 0u;
    const uint32_t k = ok ? (uint32_t)sf->link[cc] : 0u;
    const ig_real *w = t->w[k];
    const ig_real *n = t->n[k];
    const ig_real sa = point_speed(w, n, a);
    const ig_real sb = point_speed(w, n, b);
    const ig_real wn = IG_SFX(ig_sqrt)((w[0] * w[0]) + (w[1] * w[1]) + (w[2] * w[2]));
    const bool b_faster = sb > sa;
    if (fast_end != NULL) {
        *fast_end = b_faster ? 1u : 0u;
    }
    const ig_real r = ok ? sf->radius_m[cc] : ZERO;
    return INFLATE((b_faster ? sb : sa) + (wn * r));
}

static inline ig_real point_speed2(const ig_real w[3], const ig_real n[3], const ig_real p[3])
{
    const ig_real v0 = ((w[1] * p[2]) - (w[2] * p[1])) + n[0];
    const ig_real v1 = ((w[2] * p[0]) - (w[0] * p[2])) + n[1];
    const ig_real v2 = ((w[0] * p[1]) - (w[1] * p[0])) + n[2];
    return (v0 * v0) + (v1 * v1) + (v2 * v2);
}

void IG_SFX(ig_rbd_twist_norms)(const rbd_twists *t, ig_real wn[IG_MAX_JOINTS])
{
    for (uint32_t k = 0u; k < (uint32_t)IG_MAX_JOINTS; k++) {
        const ig_real *w = t->w[k];
        wn[k] = IG_SFX(ig_sqrt)((w[0] * w[0]) + (w[1] * w[1]) + (w[2] * w[2]));
    }
}

void IG_SFX(ig_rbd_capsule_speed_bounds)(const rbd_surface *sf, const reflect_state *s, uint8_t c, const rbd_twists *ta,
                                         const ig_real wn_a[], const rbd_twists *tb, const ig_real wn_b[],
                                         ig_real *speed_a, ig_real *speed_b, uint8_t *fast_end_b)
{
    const bool ok = (c < sf->n_capsules) && ((uint32_t)c < (uint32_t)IG_MAX_CAPSULES) && (sf->link[c] < s->n_joints);
    IG_ASSERT(ok);
    const uint32_t cc = ok ? (uint32_t)c : 0u;
    const uint32_t k = ok ? (uint32_t)sf->link[cc] : 0u;
    const ig_real r = ok ? sf->radius_m[cc] : ZERO;
    /* the ends in the base frame (as ig_rbd_capsule_ends) */
    ig_real a[3];
    ig_real b[3];
    const ig_real *rot = s->link_rot[k];
    const ig_real *o = s->link_pos_m[k];
    const ig_real *pa = sf->a_m[cc];
    const ig_real *pb = sf->b_m[cc];
    for (uint32_t i = 0u; i < 3u; i++) {
        const ig_real *ri = &rot[(size_t)i * 3u];
        a[i] = o[i] + ((ri[0] * pa[0]) + (ri[1] * pa[1]) + (ri[2] * pa[2]));
        b[i] = o[i] + ((ri[0] * pb[0]) + (ri[1] * pb[1]) + (ri[2] * pb[2]));
    }
    /* the norm is largest at an end: compare squares, one root */
    const ig_real aa = point_speed2(ta->w[k], ta->n[k], a);
    const ig_real ab = point_speed2(ta->w[k], ta->n[k], b);
    const ig_real ba = point_speed2(tb->w[k], tb->n[k], a);
    const ig_real bb = point_speed2(tb->w[k], tb->n[k], b);
    const bool b_faster = bb > ba;
    *fast_end_b = b_faster ? 1u : 0u;
    *speed_a = INFLATE(IG_SFX(ig_sqrt)((ab > aa) ? ab : aa) + (wn_a[k] * r));
    *speed_b = INFLATE(IG_SFX(ig_sqrt)(b_faster ? bb : ba) + (wn_b[k] * r));
}

void IG_SFX(ig_rbd_link_energy_roots)(const reflect_state *s, const ig_real dq[], ig_real root_e[IG_MAX_JOINTS])
{
    const bool ok = (s != NULL) && s->valid;
    IG_ASSERT(ok);
    const uint32_t n = ok ? (uint32_t)s->n_joints : 0u;
    ig_real e = ZERO;
    for (uint32_t i = 0u; i < (uint32_t)IG_MAX_JOINTS; i++) {
        if (i < n) {
            /* (U^T dq)_i = sum_{j <= i} U_ji dq_j (U upper) */
            ig_real w = ZERO;
            for (uint32_t j = 0u; j <= i; j++) {
                w += s->chol_u[j][i] * dq[j];
            }
            e += w * w;
            root_e[i] = INFLATE(IG_SFX(ig_sqrt)(e));
        } else {
            root_e[i] = ZERO;
        }
    }
}

void IG_SFX(ig_rbd_accel_energy_roots)(const rbd_surface *sf, const reflect_state *s, ig_real window_s,
                                       ig_real root_e[IG_MAX_JOINTS])
{
    const bool ok = (sf != NULL) && (s != NULL) && s->valid;
    IG_ASSERT(ok);
    const uint32_t n = ok ? (uint32_t)s->n_joints : 0u;
    ig_real e = ZERO;
    for (uint32_t i = 0u; i < (uint32_t)IG_MAX_JOINTS; i++) {
        if (i < n) {
            /* |(U^T delta)_i| <= sum_{j <= i} |U_ji| accel_j window */
            ig_real w = ZERO;
            for (uint32_t j = 0u; j <= i; j++) {
                w += rabs(s->chol_u[j][i]) * (sf->accel_max[j] * window_s);
            }
            e += w * w;
            root_e[i] = INFLATE(IG_SFX(ig_sqrt)(e));
        } else {
            root_e[i] = ZERO;
        }
    }
}
