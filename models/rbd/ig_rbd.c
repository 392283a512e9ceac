/* ig_rbd: kinematics, CRBA mass matrix and reflected mass (templated:
 * compiled once as float, once as double; contracts in ig_rbd_tmpl.h).
 *
 * Method, briefly:
 *  - init (double): every link frame is re-oriented so that its joint axis
 *    is local z (A_i with A_i e_z = axis_i); the fixed joint transforms,
 *    centres of mass, inertias and point offsets are re-expressed once, so
 *    a cycle does one 3x3 product and one rotation about z per joint. A
 *    fixed rotation within 1e-14 of a signed permutation (rpy angles that
 *    are multiples of pi/2: every shipped arm) is stored exactly as one and
 *    applied by re-indexing instead of the product (the same values; tested
 *    in tests/unit/test_rbd_perm_path.c); each link's inertia about its
 *    joint origin and its first moment are precomputed.
 *  - one sincos per joint per cycle, used by the kinematics and the CRBA.
 *  - mass matrix: composite rigid body algorithm for a serial chain
 *    (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 6: CRBA,
 *    M_ij = S_i^T I^c_j S_j for i <= j). The composite of links j..n-1 is
 *    built backwards in the link frames (turned from frame j+1 into frame j
 *    by a rotation about z and the fixed rotation: a few products, no 3x3
 *    rotation of an inertia per link into the base frame), kept about joint
 *    j's origin o_j (mass, first moment, rotational inertia), so the
 *    diagonal entries - the small wrist inertias - are not differences of
 *    large numbers; that keeps the float version accurate. Its momentum
 *    column goes to the base frame once per joint for the off-diagonal
 *    entries. Reflected rotor inertias J_rotor N^2 are added
 *    to the diagonal (the usual simplified drive model, gyroscopic coupling
 *    of the rotors neglected: Spong 1987, "Modeling and control of elastic
 *    joint robots").
 *  - Lambda_v^-1 = J M^-1 J^T = Y^T Y with Y = U^-1 J^T (M = U U^T, U upper,
 *    factored once from the last joint, so Y has rows only for the joints
 *    that move the point), positive semi-definite by construction even
 *    after rounding.
 *  - the per-cycle code writes each entry of the state once and never
 *    clears or copies the whole state: on the MCU, memset/memcpy of a
 *    struct this size (a byte loop in the firmware runtime) cost more than
 *    the evaluation.
 * Every loop runs over the model's joint/point counts (bounded by
 * IG_MAX_JOINTS / IG_MAX_POINTS); nothing depends on the data. */
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_rbd_reflect.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"
#include "models/core/ig_real.h"

#include <stddef.h>
#include <stdint.h>

typedef IG_SFX(ig_rbd_model) rbd_model;
typedef IG_SFX(ig_rbd_state) rbd_state;

#define ZERO IG_R(0.0)
#define ONE IG_R(1.0)

/* Cholesky acceptance: a pivot must exceed this fraction of its diagonal
 * entry. Loss of more than ~1/PIVOT_REL of the entry to rounding means M is
 * not positive definite to working precision. */
#if defined(IG_REAL_DOUBLE)
#define PIVOT_REL 1.0e-12
#else
#define PIVOT_REL 1.0e-5f
#endif

/* Float conservatism (ig_rbd.h): shrink a quadratic form u^T A u (1/kg). */
static ig_real shrink_quadratic(ig_real q)
{
#if defined(IG_REAL_FLOAT)
    return (q * (IG_R(1.0) - (ig_real)IG_RBD_FLOAT_REL_MARGIN)) - (ig_real)IG_RBD_FLOAT_ABS_MARGIN_PER_KG;
#else
    return q;
#endif
}

/* 1/q with q floored at 1/cap; NaN also goes to the cap (comparison fails). */
static ig_real mass_from_quadratic(ig_real q)
{
    const ig_real floor_q = ONE / (ig_real)IG_RBD_MASS_CAP_KG;
    ig_real qs = shrink_quadratic(q);
    if (!(qs > floor_q)) {
        qs = floor_q;
    }
    return ONE / qs;
}

/* ---------------- init-time helpers (double) ---------------- */

static void mat3_mul_d(const double a[9], const double b[9], double out[9])
{
    for (uint32_t r = 0u; r < 3u; r++) {
        for (uint32_t c = 0u; c < 3u; c++) {
            out[(r * 3u) + c] = (a[(r * 3u) + 0u] * b[c]) + (a[(r * 3u) + 1u] * b[3u + c]) +
                                (a[(r * 3u) + 2u] * b[6u + c]);
        }
    }
}

/* a^T b */
static void mat3_tmul_d(const double a[9], const double b[9], double out[9])
{
    for (uint32_t r = 0u; r < 3u; r++) {
        for (uint32_t c = 0u; c < 3u; c++) {
            out[(r * 3u) + c] = (a[r] * b[c]) + (a[3u + r] * b[3u + c]) + (a[6u + r] * b[6u + c]);
        }
    }
}

static void mat3_vec_d(const double a[9], const double v[3], double out[3])
{
    for (uint32_t r = 0u; r < 3u; r++) {
        out[r] = (a[(r * 3u) + 0u] * v[0]) + (a[(r * 3u) + 1u] * v[1]) + (a[(r * 3u) + 2u] * v[2]);
    }
}

static void mat3_tvec_d(const double a[9], const double v[3], double out[3])
{
    for (uint32_t r = 0u; r < 3u; r++) {
        out[r] = (a[r] * v[0]) + (a[3u + r] * v[1]) + (a[6u + r] * v[2]);
    }
}

/* URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll). */
static void rpy_to_rot_d(const double rpy[3], double r[9])
{
    double sr;
    double cr;
    double sp;
    double cp;
    double sy;
    double cy;
    ig_sincos_d(rpy[0], &sr, &cr);
    ig_sincos_d(rpy[1], &sp, &cp);
    ig_sincos_d(rpy[2], &sy, &cy);
    r[0] = cy * cp;
    r[1] = (cy * sp * sr) - (sy * cr);
    r[2] = (cy * sp * cr) + (sy * sr);
    r[3] = sy * cp;
    r[4] = (sy * sp * sr) + (cy * cr);
    r[5] = (sy * sp * cr) - (cy * sr);
    r[6] = -sp;
    r[7] = cp * sr;
    r[8] = cp * cr;
}

#if defined(IG_REAL_DOUBLE)
/* Defined once (in the double object); rbd's own calls keep using the static
 * function above, so their code is unchanged. */
void ig_rbd_rpy_to_rot_d(const double rpy_rad[3], double r[9])
{
    rpy_to_rot_d(rpy_rad, r);
}
#endif

/* A rotation taking e_z to the unit vector a (Rodrigues about e_z x a). */
static void rot_z_to_axis_d(const double a[3], double r[9])
{
    double c = a[2];
    if (c > (1.0 - 1.0e-15)) {
        for (uint32_t i = 0u; i < 9u; i++) {
            r[i] = ((i % 4u) == 0u) ? 1.0 : 0.0;
        }
    } else if (c < (-1.0 + 1.0e-15)) {
        /* half turn about x */
        for (uint32_t i = 0u; i < 9u; i++) {
            r[i] = 0.0;
        }
        r[0] = 1.0;
        r[4] = -1.0;
        r[8] = -1.0;
    } else {
        /* k = e_z x a = (-a_y, a_x, 0); R = I + [k]x + [k]x^2 / (1 + c) */
        double kx = -a[1];
        double ky = a[0];
        double f = 1.0 / (1.0 + c);
        r[0] = 1.0 - (f * ky * ky);
        r[1] = f * kx * ky;
        r[2] = ky;
        r[3] = f * kx * ky;
        r[4] = 1.0 - (f * kx * kx);
        r[5] = -kx;
        r[6] = -ky;
        r[7] = kx;
        r[8] = 1.0 - (f * ((kx * kx) + (ky * ky)));
    }
}

static void inertia_to_mat_d(const double in6[6], double m9[9])
{
    m9[0] = in6[0];
    m9[4] = in6[1];
    m9[8] = in6[2];
    m9[1] = in6[3];
    m9[3] = in6[3];
    m9[2] = in6[4];
    m9[6] = in6[4];
    m9[5] = in6[5];
    m9[7] = in6[5];
}

/* R I R^T for a symmetric I given as xx yy zz xy xz yz. */
static void rotate_inertia_d(const double r[9], const double in6[6], double out6[6])
{
    double i9[9];
    double t[9];
    double rt[9];
    double o[9];
    inertia_to_mat_d(in6, i9);
    mat3_mul_d(r, i9, t);
    for (uint32_t a = 0u; a < 3u; a++) {
        for (uint32_t b = 0u; b < 3u; b++) {
            rt[(a * 3u) + b] = r[(b * 3u) + a];
        }
    }
    mat3_mul_d(t, rt, o);
    out6[0] = o[0];
    out6[1] = o[4];
    out6[2] = o[8];
    out6[3] = 0.5 * (o[1] + o[3]);
    out6[4] = 0.5 * (o[2] + o[6]);
    out6[5] = 0.5 * (o[5] + o[7]);
}

static bool finite3_d(const double v[3])
{
    return ig_isfinite_d(v[0]) && ig_isfinite_d(v[1]) && ig_isfinite_d(v[2]);
}

/* Physical inertial: finite, mass in [0, mass_max], and the tensor about the
 * COM is that of some mass distribution: Sigma = tr(I)/2 E - I (the second
 * moment of the distribution) is positive semi-definite, which also makes I
 * positive semi-definite and gives the triangle inequalities. Checked by the
 * principal minors of Sigma + tol E, tol = 1e-9 + 1e-6 tr(I). */
static ig_status check_inertial_d(const ig_inertial *in, double mass_max)
{
    if (!ig_isfinite_d(in->mass_kg) || !finite3_d(in->com_m)) {
        return IG_E_NONFINITE;
    }
    for (uint32_t i = 0u; i < 6u; i++) {
        if (!ig_isfinite_d(in->inertia_kgm2[i])) {
            return IG_E_NONFINITE;
        }
    }
    if ((in->mass_kg < 0.0) || (in->mass_kg > mass_max)) {
        return IG_E_RANGE;
    }
    const double *t = in->inertia_kgm2;
    double tr = t[0] + t[1] + t[2];
    double tol = 1.0e-9 + (1.0e-6 * ig_fabs_d(tr));
    double h = 0.5 * tr;
    double s_xx = (h - t[0]) + tol;
    double s_yy = (h - t[1]) + tol;
    double s_zz = (h - t[2]) + tol;
    double s_xy = -t[3];
    double s_xz = -t[4];
    double s_yz = -t[5];
    double m_xy = (s_xx * s_yy) - (s_xy * s_xy);
    double m_xz = (s_xx * s_zz) - (s_xz * s_xz);
    double m_yz = (s_yy * s_zz) - (s_yz * s_yz);
    double det = (s_xx * ((s_yy * s_zz) - (s_yz * s_yz))) - (s_xy * ((s_xy * s_zz) - (s_yz * s_xz))) +
                 (s_xz * ((s_xy * s_yz) - (s_yy * s_xz)));
    /* minors are compared against scaled tolerances: they are products */
    double tol2 = tol * tol;
    double tol3 = tol2 * tol;
    bool ok = (s_xx >= 0.0) && (s_yy >= 0.0) && (s_zz >= 0.0) && (m_xy >= -tol2) && (m_xz >= -tol2) &&
              (m_yz >= -tol2) && (det >= -tol3) && (tr >= 0.0);
    return ok ? IG_OK : IG_E_RANGE;
}

typedef struct {
    double m;
    double c[3];
    double i6[6];
} body_d;

/* Adds body b (already in the common frame) to acc, as a sum of masses and
 * inertias about the common COM (parallel-axis theorem). */
static void body_add_d(body_d *acc, const body_d *b)
{
    double mt = acc->m + b->m;
    double c[3] = {0.0, 0.0, 0.0};
    if (mt > 0.0) {
        for (uint32_t k = 0u; k < 3u; k++) {
            c[k] = ((acc->m * acc->c[k]) + (b->m * b->c[k])) / mt;
        }
    }
    double out[6];
    for (uint32_t k = 0u; k < 6u; k++) {
        out[k] = acc->i6[k] + b->i6[k];
    }
    const body_d *parts[2] = {acc, b}; // cppcheck-suppress misra-c2012-9.3 ; both elements are initialised (cppcheck 2.10 false positive)
    for (uint32_t p = 0u; p < 2u; p++) {
        double d0 = parts[p]->c[0] - c[0];
        double d1 = parts[p]->c[1] - c[1];
        double d2 = parts[p]->c[2] - c[2];
        double mm = parts[p]->m;
        out[0] += mm * ((d1 * d1) + (d2 * d2));
        out[1] += mm * ((d0 * d0) + (d2 * d2));
        out[2] += mm * ((d0 * d0) + (d1 * d1));
        out[3] -= mm * d0 * d1;
        out[4] -= mm * d0 * d2;
        out[5] -= mm * d1 * d2;
    }
    acc->m = mt;
    for (uint32_t k = 0u; k < 3u; k++) {
        acc->c[k] = c[k];
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        acc->i6[k] = out[k];
    }
}

/* Alignment rotation of joint i: A with A e_z = unit axis. */
static void joint_alignment_d(const ig_joint_desc *j, double a[9])
{
    double ax[3] = {j->axis[0], j->axis[1], j->axis[2]};
    double n = ig_sqrt_d((ax[0] * ax[0]) + (ax[1] * ax[1]) + (ax[2] * ax[2]));
    for (uint32_t k = 0u; k < 3u; k++) {
        ax[k] /= n;
    }
    rot_z_to_axis_d(ax, a);
}

/* Stores body b (given in the original frame of link i) into the model in
 * link i's aligned frame. */
static void store_link_d(rbd_model *m, uint32_t i, const double align[9], const body_d *b)
{
    double c[3];
    double i6[6];
    double at[9];
    for (uint32_t r = 0u; r < 3u; r++) {
        for (uint32_t k = 0u; k < 3u; k++) {
            at[(r * 3u) + k] = align[(k * 3u) + r];
        }
    }
    mat3_vec_d(at, b->c, c);
    rotate_inertia_d(at, b->i6, i6);
    m->link_mass_kg[i] = (ig_real)b->m;
    for (uint32_t k = 0u; k < 3u; k++) {
        m->link_com_m[i][k] = (ig_real)c[k];
        const double mc = b->m * c[k];
        m->link_moment_kgm[i][k] = (ig_real)mc;
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        m->link_inertia_kgm2[i][k] = (ig_real)i6[k];
    }
    /* about the joint origin (parallel axes): I_o = I_c + m (|c|^2 E - c c^T);
     * every diagonal term a sum of non-negative parts */
    const double mm = b->m;
    double io[6];
    io[0] = i6[0] + (mm * ((c[1] * c[1]) + (c[2] * c[2])));
    io[1] = i6[1] + (mm * ((c[0] * c[0]) + (c[2] * c[2])));
    io[2] = i6[2] + (mm * ((c[0] * c[0]) + (c[1] * c[1])));
    io[3] = i6[3] - (mm * c[0] * c[1]);
    io[4] = i6[4] - (mm * c[0] * c[2]);
    io[5] = i6[5] - (mm * c[1] * c[2]);
    for (uint32_t k = 0u; k < 6u; k++) {
        m->link_inertia_o_kgm2[i][k] = (ig_real)io[k];
    }
}

/* Rotation entries this close to 0 or +-1 are rounding of an exact value
 * (rpy angles that are multiples of pi/2 give cos = 6e-17 in double). */
#define PERM_SNAP_TOL 1.0e-14

/* If r is a signed permutation to within PERM_SNAP_TOL per entry, snaps it
 * to exactly that (so the general product and the re-indexing agree) and
 * returns true; otherwise leaves r as it is and returns false. */
static bool snap_signed_perm_d(double r[9])
{
    bool ok = true;
    uint32_t row_count[3] = {0u, 0u, 0u};
    uint32_t col_count[3] = {0u, 0u, 0u};
    for (uint32_t k = 0u; k < 9u; k++) {
        const double a = ig_fabs_d(r[k]);
        if (ig_fabs_d(a - 1.0) <= PERM_SNAP_TOL) {
            row_count[k / 3u]++;
            col_count[k % 3u]++;
        } else if (!(a <= PERM_SNAP_TOL)) {
            ok = false;
        } else {
            /* a zero */
        }
    }
    for (uint32_t k = 0u; k < 3u; k++) {
        ok = ok && (row_count[k] == 1u) && (col_count[k] == 1u);
    }
    if (ok) {
        for (uint32_t k = 0u; k < 9u; k++) {
            const double a = ig_fabs_d(r[k]);
            r[k] = (a <= PERM_SNAP_TOL) ? 0.0 : ((r[k] > 0.0) ? 1.0 : -1.0);
        }
    }
    return ok;
}

/* Stores fixed rotation i (row-major, double) and its permutation form. */
static void store_fixed_rot_d(rbd_model *m, uint32_t i, double fr[9])
{
    const bool perm = snap_signed_perm_d(fr);
    m->fixed_is_perm[i] = perm;
    for (uint32_t k = 0u; k < 9u; k++) {
        m->fixed_rot[i][k] = (ig_real)fr[k];
    }
    for (uint32_t a = 0u; a < 3u; a++) {
        m->perm_col[i][a] = (uint8_t)a;
        m->perm_col_sign[i][a] = ONE;
        m->perm_row[i][a] = (uint8_t)a;
        m->perm_row_sign[i][a] = ONE;
    }
    if (perm) {
        for (uint32_t a = 0u; a < 3u; a++) {
            for (uint32_t c = 0u; c < 3u; c++) {
                const double v = fr[(a * 3u) + c];
                if (v != 0.0) {
                    m->perm_row[i][a] = (uint8_t)c;
                    m->perm_row_sign[i][a] = (ig_real)v;
                    m->perm_col[i][c] = (uint8_t)a;
                    m->perm_col_sign[i][c] = (ig_real)v;
                }
            }
        }
    }
    /* (F S F^T)_ab = s_a s_b S_{p_a p_b}, entries in the order xx yy zz xy xz yz */
    static const uint8_t ea[6] = {0u, 1u, 2u, 0u, 0u, 1u};
    static const uint8_t eb[6] = {0u, 1u, 2u, 1u, 2u, 2u};
    for (uint32_t e = 0u; e < 6u; e++) {
        const uint32_t pa = (uint32_t)m->perm_row[i][ea[e]];
        const uint32_t pb = (uint32_t)m->perm_row[i][eb[e]];
        uint32_t src = pa; /* diagonal */
        if (pa != pb) {
            /* off-diagonal pair {0,1} -> 3, {0,2} -> 4, {1,2} -> 5 */
            src = 2u + pa + pb;
        }
        m->perm_sym_src[i][e] = (uint8_t)src;
        m->perm_sym_sign[i][e] = m->perm_row_sign[i][ea[e]] * m->perm_row_sign[i][eb[e]];
    }
}

static void body_from_inertial_d(const ig_inertial *in, body_d *b)
{
    b->m = in->mass_kg;
    for (uint32_t k = 0u; k < 3u; k++) {
        b->c[k] = in->com_m[k];
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        b->i6[k] = in->inertia_kgm2[k];
    }
}

/* A body given in the flange frame, expressed in the last link's frame. */
static void flange_body_to_link_d(const ig_robot_desc *d, const ig_inertial *in, body_d *b)
{
    double rf[9];
    double c[3];
    rpy_to_rot_d(d->flange_rpy_rad, rf);
    mat3_vec_d(rf, in->com_m, c);
    b->m = in->mass_kg;
    for (uint32_t k = 0u; k < 3u; k++) {
        b->c[k] = c[k] + d->flange_xyz_m[k];
    }
    rotate_inertia_d(rf, in->inertia_kgm2, b->i6);
}

/* Last link = its own inertial + the fixed tool + the payload. */
static void store_last_link_d(rbd_model *m, const ig_inertial *payload_or_null)
{
    const ig_robot_desc *d = m->desc;
    uint32_t last = (uint32_t)d->n_joints - 1u;
    body_d acc;
    body_d part;
    double align[9];
    body_from_inertial_d(&d->joints[last].link, &acc);
    if (d->has_tool) {
        flange_body_to_link_d(d, &d->tool, &part);
        body_add_d(&acc, &part);
    }
    if (payload_or_null != NULL) {
        flange_body_to_link_d(d, payload_or_null, &part);
        body_add_d(&acc, &part);
    }
    joint_alignment_d(&d->joints[last], align);
    store_link_d(m, last, align, &acc);
}

static ig_status check_desc_d(const ig_robot_desc *d)
{
    if ((d->n_joints < 1u) || (d->n_joints > (uint8_t)IG_MAX_JOINTS) || (d->n_points < 1u) ||
        (d->n_points > (uint8_t)IG_MAX_POINTS)) {
        return IG_E_CONFIG;
    }
    double total_mass = 0.0;
    for (uint32_t i = 0u; i < (uint32_t)d->n_joints; i++) {
        const ig_joint_desc *j = &d->joints[i];
        if ((j->type != IG_JOINT_REVOLUTE) && (j->type != IG_JOINT_PRISMATIC)) {
            return IG_E_CONFIG;
        }
        if (!finite3_d(j->origin_xyz_m) || !finite3_d(j->origin_rpy_rad) || !finite3_d(j->axis) ||
            !ig_isfinite_d(j->pos_min) || !ig_isfinite_d(j->pos_max) || !ig_isfinite_d(j->vel_max) ||
            !ig_isfinite_d(j->rotor_inertia_kgm2)) {
            return IG_E_NONFINITE;
        }
        double n2 = (j->axis[0] * j->axis[0]) + (j->axis[1] * j->axis[1]) + (j->axis[2] * j->axis[2]);
        if ((n2 < (0.999 * 0.999)) || (n2 > (1.001 * 1.001))) {
            return IG_E_CONFIG;
        }
        if (!(j->pos_min < j->pos_max) || !(j->vel_max > 0.0) || (j->rotor_inertia_kgm2 < 0.0)) {
            return IG_E_CONFIG;
        }
        ig_status st = check_inertial_d(&j->link, 1.0e4);
        if (st != IG_OK) {
            return (st == IG_E_NONFINITE) ? IG_E_NONFINITE : IG_E_CONFIG;
        }
        total_mass += j->link.mass_kg;
    }
    if (!finite3_d(d->flange_xyz_m) || !finite3_d(d->flange_rpy_rad)) {
        return IG_E_NONFINITE;
    }
    if (d->has_tool) {
        ig_status st = check_inertial_d(&d->tool, 1.0e4);
        if (st != IG_OK) {
            return (st == IG_E_NONFINITE) ? IG_E_NONFINITE : IG_E_CONFIG;
        }
        total_mass += d->tool.mass_kg;
    }
    if (!(total_mass > 0.0)) {
        return IG_E_CONFIG;
    }
    for (uint32_t p = 0u; p < (uint32_t)d->n_points; p++) {
        const ig_point_desc *pt = &d->points[p];
        if (!finite3_d(pt->offset_m) || !ig_isfinite_d(pt->radius_m)) {
            return IG_E_NONFINITE;
        }
        if (!(pt->radius_m > 0.0) ||
            ((pt->link != (uint8_t)IG_LINK_FLANGE) && (pt->link >= d->n_joints))) {
            return IG_E_CONFIG;
        }
    }
    return IG_OK;
}

ig_status IG_SFX(ig_rbd_model_init)(rbd_model *m, const ig_robot_desc *d)
{
    if ((m == NULL) || (d == NULL)) {
        return IG_E_ARG;
    }
    ig_status st = check_desc_d(d);
    if (st != IG_OK) {
        return st;
    }
    /* Nothing below can fail (the description is valid), so the model is
     * built in place: *m is still written only on IG_OK, without a
     * model-sized temporary on the stack. */
    double prev_align[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    double aligns[IG_MAX_JOINTS][9];
    uint32_t n = (uint32_t)d->n_joints;
    m->desc = d;
    m->n_joints = d->n_joints;
    m->n_points = d->n_points;
    m->has_payload = false;
    for (uint32_t i = 0u; i < (uint32_t)IG_MAX_JOINTS; i++) {
        /* unused joints stay zero: the struct is fully defined */
        m->joint_is_prismatic[i] = false;
        m->link_mass_kg[i] = ZERO;
        m->rotor_inertia_kgm2[i] = ZERO;
        m->pos_min[i] = ZERO;
        m->pos_max[i] = ZERO;
        for (uint32_t k = 0u; k < 9u; k++) {
            m->fixed_rot[i][k] = ZERO;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            m->fixed_pos_m[i][k] = ZERO;
            m->link_com_m[i][k] = ZERO;
        }
        for (uint32_t k = 0u; k < 6u; k++) {
            m->link_inertia_kgm2[i][k] = ZERO;
            m->link_inertia_o_kgm2[i][k] = ZERO;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            m->link_moment_kgm[i][k] = ZERO;
        }
        double ident[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
        store_fixed_rot_d(m, i, ident);
    }
    for (uint32_t i = 0u; i < n; i++) {
        const ig_joint_desc *j = &d->joints[i];
        double rf[9];
        double t[9];
        double fr[9];
        double fp[3];
        body_d b;
        joint_alignment_d(j, aligns[i]);
        rpy_to_rot_d(j->origin_rpy_rad, rf);
        /* aligned parent -> aligned child: A_{i-1}^T R_f A_i, A_{i-1}^T p_f */
        mat3_tmul_d(prev_align, rf, t);
        mat3_mul_d(t, aligns[i], fr);
        mat3_tvec_d(prev_align, j->origin_xyz_m, fp);
        store_fixed_rot_d(m, i, fr);
        for (uint32_t k = 0u; k < 3u; k++) {
            m->fixed_pos_m[i][k] = (ig_real)fp[k];
        }
        m->joint_is_prismatic[i] = (j->type == IG_JOINT_PRISMATIC);
        m->rotor_inertia_kgm2[i] = (ig_real)j->rotor_inertia_kgm2;
        m->pos_min[i] = (ig_real)j->pos_min;
        m->pos_max[i] = (ig_real)j->pos_max;
        body_from_inertial_d(&j->link, &b);
        store_link_d(m, i, aligns[i], &b);
        for (uint32_t k = 0u; k < 9u; k++) {
            prev_align[k] = aligns[i][k];
        }
    }
    /* flange relative to the aligned last link */
    double rfl[9];
    double frl[9];
    double pfl[3];
    rpy_to_rot_d(d->flange_rpy_rad, rfl);
    mat3_tmul_d(aligns[n - 1u], rfl, frl);
    mat3_tvec_d(aligns[n - 1u], d->flange_xyz_m, pfl);
    for (uint32_t k = 0u; k < 9u; k++) {
        m->flange_rot[k] = (ig_real)frl[k];
    }
    for (uint32_t k = 0u; k < 3u; k++) {
        m->flange_pos_m[k] = (ig_real)pfl[k];
    }
    for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
        m->point_link[p] = 0u;
        for (uint32_t k = 0u; k < 3u; k++) {
            m->point_offset_m[p][k] = ZERO;
        }
    }
    for (uint32_t p = 0u; p < (uint32_t)d->n_points; p++) {
        const ig_point_desc *pt = &d->points[p];
        double off[3];
        if (pt->link == (uint8_t)IG_LINK_FLANGE) {
            mat3_vec_d(frl, pt->offset_m, off);
            for (uint32_t k = 0u; k < 3u; k++) {
                off[k] += pfl[k];
            }
            m->point_link[p] = (uint8_t)(n - 1u);
        } else {
            mat3_tvec_d(aligns[pt->link], pt->offset_m, off);
            m->point_link[p] = pt->link;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            m->point_offset_m[p][k] = (ig_real)off[k];
        }
    }
    m->payload.mass_kg = 0.0;
    for (uint32_t k = 0u; k < 3u; k++) {
        m->payload.com_m[k] = 0.0;
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        m->payload.inertia_kgm2[k] = 0.0;
    }
    store_last_link_d(m, NULL);
    return IG_OK;
}

#if defined(IG_REAL_DOUBLE)
void ig_rbd_offset_to_aligned_d(const ig_robot_desc *d, uint8_t link, const double off[3], double out[3],
                                uint8_t *link_out)
{
    /* the same re-expression ig_rbd_model_init applies to the points */
    const uint32_t n = (uint32_t)d->n_joints;
    if (link == (uint8_t)IG_LINK_FLANGE) {
        double align[9];
        double rfl[9];
        double frl[9];
        double pfl[3];
        joint_alignment_d(&d->joints[n - 1u], align);
        rpy_to_rot_d(d->flange_rpy_rad, rfl);
        mat3_tmul_d(align, rfl, frl);
        mat3_tvec_d(align, d->flange_xyz_m, pfl);
        mat3_vec_d(frl, off, out);
        for (uint32_t k = 0u; k < 3u; k++) {
            out[k] += pfl[k];
        }
        *link_out = (uint8_t)(n - 1u);
    } else {
        double align[9];
        joint_alignment_d(&d->joints[link], align);
        mat3_tvec_d(align, off, out);
        *link_out = link;
    }
}
#endif

ig_status IG_SFX(ig_rbd_set_payload)(rbd_model *m, const ig_inertial *payload_or_NULL)
{
    if ((m == NULL) || (m->desc == NULL)) {
        return IG_E_ARG;
    }
    if (payload_or_NULL != NULL) {
        ig_status st = check_inertial_d(payload_or_NULL, IG_RBD_PAYLOAD_MAX_KG);
        if (st != IG_OK) {
            return st;
        }
        m->payload = *payload_or_NULL;
        m->has_payload = true;
    } else {
        m->payload.mass_kg = 0.0;
        m->has_payload = false;
    }
    store_last_link_d(m, m->has_payload ? &m->payload : NULL);
    return IG_OK;
}

/* ---------------- per-cycle evaluation (ig_real) ---------------- */

static ig_real dot3(const ig_real a[3], const ig_real b[3])
{
    return (a[0] * b[0]) + (a[1] * b[1]) + (a[2] * b[2]);
}

/* out = R v, R row-major */
static void rot_vec(const ig_real r[9], const ig_real v[3], ig_real out[3])
{
    out[0] = (r[0] * v[0]) + (r[1] * v[1]) + (r[2] * v[2]);
    out[1] = (r[3] * v[0]) + (r[4] * v[1]) + (r[5] * v[2]);
    out[2] = (r[6] * v[0]) + (r[7] * v[1]) + (r[8] * v[2]);
}

/* Symmetric 3x3 stored as xx yy zz xy xz yz. */
#define S_XX 0u
#define S_YY 1u
#define S_ZZ 2u
#define S_XY 3u
#define S_XZ 4u
#define S_YZ 5u

/* R I R^T for a symmetric I (6 entries), result symmetric (6 entries). */
static void world_inertia6(const ig_real r[9], const ig_real i6[6], ig_real o6[6])
{
    /* t = R I, row by row */
    ig_real t[9];
    for (uint32_t a = 0u; a < 3u; a++) {
        const ig_real r0 = r[(a * 3u) + 0u];
        const ig_real r1 = r[(a * 3u) + 1u];
        const ig_real r2 = r[(a * 3u) + 2u];
        t[(a * 3u) + 0u] = (r0 * i6[S_XX]) + (r1 * i6[S_XY]) + (r2 * i6[S_XZ]);
        t[(a * 3u) + 1u] = (r0 * i6[S_XY]) + (r1 * i6[S_YY]) + (r2 * i6[S_YZ]);
        t[(a * 3u) + 2u] = (r0 * i6[S_XZ]) + (r1 * i6[S_YZ]) + (r2 * i6[S_ZZ]);
    }
    /* o = t R^T: entry (a, b) = row a of t . row b of R */
    o6[S_XX] = (t[0] * r[0]) + (t[1] * r[1]) + (t[2] * r[2]);
    o6[S_YY] = (t[3] * r[3]) + (t[4] * r[4]) + (t[5] * r[5]);
    o6[S_ZZ] = (t[6] * r[6]) + (t[7] * r[7]) + (t[8] * r[8]);
    o6[S_XY] = (t[0] * r[3]) + (t[1] * r[4]) + (t[2] * r[5]);
    o6[S_XZ] = (t[0] * r[6]) + (t[1] * r[7]) + (t[2] * r[8]);
    o6[S_YZ] = (t[3] * r[6]) + (t[4] * r[7]) + (t[5] * r[8]);
}

ig_status IG_SFX(ig_rbd_update)(const rbd_model *m, const ig_real q[], rbd_state *s)
{
    /* A zero the compiler cannot treat as a constant: runs of stores of it
     * stay plain stores. (GCC turns runs of constant-zero stores into
     * memset calls, and the MCU runtime's memset is a byte loop, about 4x
     * slower.) */
    static const volatile ig_real k_store_zero = IG_R(0.0);
    static const ig_real k_identity[9] = {ONE, ZERO, ZERO, ZERO, ONE, ZERO, ZERO, ZERO, ONE};
    static const ig_real k_origin[3] = {ZERO, ZERO, ZERO};
    if ((m == NULL) || (q == NULL) || (s == NULL)) {
        return IG_E_ARG;
    }
    s->valid = false;
    const uint32_t n = (uint32_t)m->n_joints;
    const uint32_t np = (uint32_t)m->n_points;
    if ((n < 1u) || (n > (uint32_t)IG_MAX_JOINTS) || (np < 1u) || (np > (uint32_t)IG_MAX_POINTS)) {
        return IG_E_ARG;
    }
    for (uint32_t i = 0u; i < n; i++) {
        /* one test catches NaN, infinities and the range; then classify */
        const ig_real qi = q[i];
        if (!((qi >= m->pos_min[i]) && (qi <= m->pos_max[i]))) {
            return IG_SFX(ig_isfinite)(qi) ? IG_E_RANGE : IG_E_NONFINITE;
        }
    }
    /* Results go straight into *s, each entry written once, entries beyond
     * the model's counts as zeros (a deterministic state); no local copy of
     * the whole state and no clearing of it first (on the MCU a struct-sized
     * memset/memcpy cost more than the evaluation itself). */
    const ig_real zero = k_store_zero;
    s->n_joints = m->n_joints;
    s->n_points = m->n_points;

    /* forward kinematics of the aligned link frames: R_i = R_{i-1} F_i Rz(q_i),
     * o_i = o_{i-1} + R_{i-1} p_i; one sincos per joint, kept for the CRBA */
    ig_real cq[IG_MAX_JOINTS];
    ig_real sq[IG_MAX_JOINTS];
    for (uint32_t i = 0u; i < n; i++) {
        const ig_real *rp = (i == 0u) ? k_identity : s->link_rot[i - 1u];
        const ig_real *pp = (i == 0u) ? k_origin : s->link_pos_m[i - 1u];
        const ig_real *fp = m->fixed_pos_m[i];
        ig_real *r = s->link_rot[i];
        ig_real *p = s->link_pos_m[i];
        ig_real ox = pp[0] + (rp[0] * fp[0]) + (rp[1] * fp[1]) + (rp[2] * fp[2]);
        ig_real oy = pp[1] + (rp[3] * fp[0]) + (rp[4] * fp[1]) + (rp[5] * fp[2]);
        ig_real oz = pp[2] + (rp[6] * fp[0]) + (rp[7] * fp[1]) + (rp[8] * fp[2]);
        /* B = R_{i-1} F_i by columns (bXc: row X, column c). A signed
         * permutation F re-indexes and flips columns of R_{i-1}: the same
         * values as the product, whose other terms are exact zeros. */
        ig_real b00;
        ig_real b10;
        ig_real b20;
        ig_real b01;
        ig_real b11;
        ig_real b21;
        ig_real b02;
        ig_real b12;
        ig_real b22;
        if (m->fixed_is_perm[i]) {
            const uint32_t k0 = (uint32_t)m->perm_col[i][0];
            const uint32_t k1 = (uint32_t)m->perm_col[i][1];
            const uint32_t k2 = (uint32_t)m->perm_col[i][2];
            const ig_real g0 = m->perm_col_sign[i][0];
            const ig_real g1 = m->perm_col_sign[i][1];
            const ig_real g2 = m->perm_col_sign[i][2];
            b00 = g0 * rp[k0];
            b10 = g0 * rp[3u + k0];
            b20 = g0 * rp[6u + k0];
            b01 = g1 * rp[k1];
            b11 = g1 * rp[3u + k1];
            b21 = g1 * rp[6u + k1];
            b02 = g2 * rp[k2];
            b12 = g2 * rp[3u + k2];
            b22 = g2 * rp[6u + k2];
        } else {
            const ig_real *f = m->fixed_rot[i];
            b00 = (rp[0] * f[0]) + (rp[1] * f[3]) + (rp[2] * f[6]);
            b10 = (rp[3] * f[0]) + (rp[4] * f[3]) + (rp[5] * f[6]);
            b20 = (rp[6] * f[0]) + (rp[7] * f[3]) + (rp[8] * f[6]);
            b01 = (rp[0] * f[1]) + (rp[1] * f[4]) + (rp[2] * f[7]);
            b11 = (rp[3] * f[1]) + (rp[4] * f[4]) + (rp[5] * f[7]);
            b21 = (rp[6] * f[1]) + (rp[7] * f[4]) + (rp[8] * f[7]);
            b02 = (rp[0] * f[2]) + (rp[1] * f[5]) + (rp[2] * f[8]);
            b12 = (rp[3] * f[2]) + (rp[4] * f[5]) + (rp[5] * f[8]);
            b22 = (rp[6] * f[2]) + (rp[7] * f[5]) + (rp[8] * f[8]);
        }
        ig_real cs = ONE;
        ig_real sn = ZERO;
        if (m->joint_is_prismatic[i]) {
            /* the frame slides along its axis (column 2 of B) */
            const ig_real qi = q[i];
            ox += qi * b02;
            oy += qi * b12;
            oz += qi * b22;
            r[0] = b00;
            r[1] = b01;
            r[3] = b10;
            r[4] = b11;
            r[6] = b20;
            r[7] = b21;
        } else {
            IG_SFX(ig_sincos)(q[i], &sn, &cs);
            /* B Rz(q): columns 0 and 1 turn, column 2 (the axis) stays */
            r[0] = (cs * b00) + (sn * b01);
            r[1] = (cs * b01) - (sn * b00);
            r[3] = (cs * b10) + (sn * b11);
            r[4] = (cs * b11) - (sn * b10);
            r[6] = (cs * b20) + (sn * b21);
            r[7] = (cs * b21) - (sn * b20);
        }
        cq[i] = cs;
        sq[i] = sn;
        r[2] = b02;
        r[5] = b12;
        r[8] = b22;
        p[0] = ox;
        p[1] = oy;
        p[2] = oz;
        s->joint_axis[i][0] = b02;
        s->joint_axis[i][1] = b12;
        s->joint_axis[i][2] = b22;
    }
    for (uint32_t i = n; i < (uint32_t)IG_MAX_JOINTS; i++) {
        for (uint32_t k = 0u; k < 9u; k++) {
            s->link_rot[i][k] = zero;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            s->link_pos_m[i][k] = zero;
            s->joint_axis[i][k] = zero;
        }
    }
    /* P = o_{n-1}, the reference point below */
    const ig_real *rl = s->link_rot[n - 1u];
    const ig_real px = s->link_pos_m[n - 1u][0];
    const ig_real py = s->link_pos_m[n - 1u][1];
    const ig_real pz = s->link_pos_m[n - 1u][2];
    {
        const ig_real *fl = m->flange_pos_m;
        s->flange_pos_m[0] = px + ((rl[0] * fl[0]) + (rl[1] * fl[1]) + (rl[2] * fl[2]));
        s->flange_pos_m[1] = py + ((rl[3] * fl[0]) + (rl[4] * fl[1]) + (rl[5] * fl[2]));
        s->flange_pos_m[2] = pz + ((rl[6] * fl[0]) + (rl[7] * fl[1]) + (rl[8] * fl[2]));
    }

    /* Each joint's motion as a spatial vector at the reference point
     * P = o_{n-1} (the last joint's origin): angular part sw_i (z_i for a
     * revolute joint, 0 for a prismatic one) and the velocity of the point
     * of the moving body at P, sv_i ((o_i - P) x z_i, resp. z_i). Every
     * point velocity and every off-diagonal M entry is then one branch-free
     * formula. P near the wrist keeps the lever arms short where the M
     * entries are small (float accuracy). */
    ig_real sw[IG_MAX_JOINTS][3];
    ig_real sv[IG_MAX_JOINTS][3];
    for (uint32_t i = 0u; i < n; i++) {
        const ig_real *z = s->joint_axis[i];
        const ig_real zx = z[0];
        const ig_real zy = z[1];
        const ig_real zz = z[2];
        if (m->joint_is_prismatic[i]) {
            sw[i][0] = ZERO;
            sw[i][1] = ZERO;
            sw[i][2] = ZERO;
            sv[i][0] = zx;
            sv[i][1] = zy;
            sv[i][2] = zz;
        } else {
            const ig_real rx = s->link_pos_m[i][0] - px;
            const ig_real ry = s->link_pos_m[i][1] - py;
            const ig_real rz = s->link_pos_m[i][2] - pz;
            sw[i][0] = zx;
            sw[i][1] = zy;
            sw[i][2] = zz;
            sv[i][0] = (ry * zz) - (rz * zy);
            sv[i][1] = (rz * zx) - (rx * zz);
            sv[i][2] = (rx * zy) - (ry * zx);
        }
    }

    /* monitored points and their linear Jacobians (columns j <= link; the
     * other columns and unused points written as 0) */
    for (uint32_t pt = 0u; pt < (uint32_t)IG_MAX_POINTS; pt++) {
        ig_real *j0 = s->point_jv[pt][0];
        ig_real *j1 = s->point_jv[pt][1];
        ig_real *j2 = s->point_jv[pt][2];
        uint32_t first_zero = 0u;
        if (pt < np) {
            const uint32_t k = (uint32_t)m->point_link[pt];
            const ig_real *rk = s->link_rot[k];
            const ig_real *ok = s->link_pos_m[k];
            const ig_real *off = m->point_offset_m[pt];
            const ig_real x0 = ok[0] + ((rk[0] * off[0]) + (rk[1] * off[1]) + (rk[2] * off[2]));
            const ig_real x1 = ok[1] + ((rk[3] * off[0]) + (rk[4] * off[1]) + (rk[5] * off[2]));
            const ig_real x2 = ok[2] + ((rk[6] * off[0]) + (rk[7] * off[1]) + (rk[8] * off[2]));
            s->point_pos_m[pt][0] = x0;
            s->point_pos_m[pt][1] = x1;
            s->point_pos_m[pt][2] = x2;
            s->point_link[pt] = (uint8_t)k;
            /* column j: sw_j x (x - P) + sv_j for the joints that move the point */
            const ig_real rx = x0 - px;
            const ig_real ry = x1 - py;
            const ig_real rz = x2 - pz;
            for (uint32_t j = 0u; j <= k; j++) {
                const ig_real *a = sw[j];
                const ig_real *b = sv[j];
                j0[j] = ((a[1] * rz) - (a[2] * ry)) + b[0];
                j1[j] = ((a[2] * rx) - (a[0] * rz)) + b[1];
                j2[j] = ((a[0] * ry) - (a[1] * rx)) + b[2];
            }
            first_zero = k + 1u;
        } else {
            s->point_pos_m[pt][0] = zero;
            s->point_pos_m[pt][1] = zero;
            s->point_pos_m[pt][2] = zero;
            s->point_link[pt] = 0u;
        }
        for (uint32_t j = first_zero; j < (uint32_t)IG_MAX_JOINTS; j++) {
            j0[j] = zero;
            j1[j] = zero;
            j2[j] = zero;
        }
    }

    /* CRBA in the link frames (Featherstone 2008, ch. 6): the composite of
     * links j..n-1 as mass cm, first moment h = sum m (x - o_j) and
     * rotational inertia c about o_j, in frame j, built backwards: the
     * composite of j+1..n-1 is turned into frame j (E = F_{j+1} Rz(q_{j+1}):
     * a turn about z, then a signed permutation or a general rotation), its
     * reference point moved from o_{j+1} to o_j, and link j's own inertia
     * about o_j (precomputed) added. About o_j, the diagonal entries - the
     * small wrist inertias - are not differences of large numbers (float
     * accuracy). */
    ig_real cm = ZERO;
    ig_real h0 = ZERO;
    ig_real h1 = ZERO;
    ig_real h2 = ZERO;
    ig_real cxx = ZERO;
    ig_real cyy = ZERO;
    ig_real czz = ZERO;
    ig_real cxy = ZERO;
    ig_real cxz = ZERO;
    ig_real cyz = ZERO;
    for (uint32_t jj = n; jj > 0u; jj--) {
        const uint32_t j = jj - 1u;
        if (jj < n) {
            const uint32_t k = jj; /* the child joint, j + 1 */
            const ig_real c = cq[k];
            const ig_real sn = sq[k];
            /* Rz h, Rz C Rz^T; the diagonal as sums of non-negative parts
             * where C is nearly diagonal */
            ig_real hr[3];
            ig_real cr[6];
            hr[0] = (c * h0) - (sn * h1);
            hr[1] = (sn * h0) + (c * h1);
            hr[2] = h2;
            const ig_real cc = c * c;
            const ig_real ss = sn * sn;
            const ig_real cs = c * sn;
            const ig_real t = IG_R(2.0) * cs * cxy;
            cr[S_XX] = ((cc * cxx) - t) + (ss * cyy);
            cr[S_YY] = ((ss * cxx) + t) + (cc * cyy);
            cr[S_ZZ] = czz;
            cr[S_XY] = (cs * (cxx - cyy)) + ((cc - ss) * cxy);
            cr[S_XZ] = (c * cxz) - (sn * cyz);
            cr[S_YZ] = (sn * cxz) + (c * cyz);
            /* then F_k: F v, F C F^T */
            if (m->fixed_is_perm[k]) {
                const uint8_t *pv = m->perm_row[k];
                const ig_real *gv = m->perm_row_sign[k];
                const uint8_t *ps = m->perm_sym_src[k];
                const ig_real *gs = m->perm_sym_sign[k];
                h0 = gv[0] * hr[pv[0]];
                h1 = gv[1] * hr[pv[1]];
                h2 = gv[2] * hr[pv[2]];
                cxx = cr[ps[0]];
                cyy = cr[ps[1]];
                czz = cr[ps[2]];
                cxy = gs[3] * cr[ps[3]];
                cxz = gs[4] * cr[ps[4]];
                cyz = gs[5] * cr[ps[5]];
            } else {
                ig_real ho[3];
                ig_real co[6];
                rot_vec(m->fixed_rot[k], hr, ho);
                world_inertia6(m->fixed_rot[k], cr, co);
                h0 = ho[0];
                h1 = ho[1];
                h2 = ho[2];
                cxx = co[S_XX];
                cyy = co[S_YY];
                czz = co[S_ZZ];
                cxy = co[S_XY];
                cxz = co[S_XZ];
                cyz = co[S_YZ];
            }
            /* a = o_k - o_j in frame j (a prismatic joint k slides o_k along
             * F_k e_z); C_j = C_k + m (|a|^2 E - a a^T) + 2 (h.a) E - (h a^T + a h^T),
             * h_j = h_k + m a */
            const ig_real *fp = m->fixed_pos_m[k];
            ig_real ax = fp[0];
            ig_real ay = fp[1];
            ig_real az = fp[2];
            if (m->joint_is_prismatic[k]) {
                const ig_real qk = q[k];
                ax += qk * m->fixed_rot[k][2];
                ay += qk * m->fixed_rot[k][5];
                az += qk * m->fixed_rot[k][8];
            }
            const ig_real m_ax = cm * ax;
            const ig_real m_ay = cm * ay;
            const ig_real m_az = cm * az;
            const ig_real hax = h0 * ax;
            const ig_real hay = h1 * ay;
            const ig_real haz = h2 * az;
            cxx += ((m_ay * ay) + (m_az * az)) + (IG_R(2.0) * (hay + haz));
            cyy += ((m_ax * ax) + (m_az * az)) + (IG_R(2.0) * (hax + haz));
            czz += ((m_ax * ax) + (m_ay * ay)) + (IG_R(2.0) * (hax + hay));
            cxy -= (m_ax * ay) + ((h0 * ay) + (h1 * ax));
            cxz -= (m_ax * az) + ((h0 * az) + (h2 * ax));
            cyz -= (m_ay * az) + ((h1 * az) + (h2 * ay));
            h0 += m_ax;
            h1 += m_ay;
            h2 += m_az;
        }
        /* link j itself, about o_j */
        {
            const ig_real *io = m->link_inertia_o_kgm2[j];
            const ig_real *mc = m->link_moment_kgm[j];
            cxx += io[S_XX];
            cyy += io[S_YY];
            czz += io[S_ZZ];
            cxy += io[S_XY];
            cxz += io[S_XZ];
            cyz += io[S_YZ];
            h0 += mc[0];
            h1 += mc[1];
            h2 += mc[2];
            cm += m->link_mass_kg[j];
        }
        /* column j: angular momentum about o_j (aw) and linear momentum
         * (lw) of the composite for a unit rate of joint j, in the base
         * frame (R_j times the frame-j vectors) */
        const ig_real *rj = s->link_rot[j];
        ig_real awx;
        ig_real awy;
        ig_real awz;
        ig_real lwx;
        ig_real lwy;
        ig_real lwz;
        ig_real mjj;
        if (m->joint_is_prismatic[j]) {
            /* angular h x e_z = (h1, -h0, 0), linear cm e_z */
            awx = (rj[0] * h1) - (rj[1] * h0);
            awy = (rj[3] * h1) - (rj[4] * h0);
            awz = (rj[6] * h1) - (rj[7] * h0);
            lwx = rj[2] * cm;
            lwy = rj[5] * cm;
            lwz = rj[8] * cm;
            mjj = cm;
        } else {
            /* angular C e_z, linear e_z x h = (-h1, h0, 0) */
            awx = (rj[0] * cxz) + (rj[1] * cyz) + (rj[2] * czz);
            awy = (rj[3] * cxz) + (rj[4] * cyz) + (rj[5] * czz);
            awz = (rj[6] * cxz) + (rj[7] * cyz) + (rj[8] * czz);
            lwx = (rj[1] * h0) - (rj[0] * h1);
            lwy = (rj[4] * h0) - (rj[3] * h1);
            lwz = (rj[7] * h0) - (rj[6] * h1);
            mjj = czz;
        }
        s->mass_matrix[j][j] = mjj + m->rotor_inertia_kgm2[j];
        /* Off-diagonal entries, i < j: M_ij = S_i . F_j, the motion of
         * joint i against the composite's momentum at P: the angular
         * momentum about P is n = ang + (o_j - P) x lin. */
        const ig_real rjx = s->link_pos_m[j][0] - px;
        const ig_real rjy = s->link_pos_m[j][1] - py;
        const ig_real rjz = s->link_pos_m[j][2] - pz;
        const ig_real nx = awx + ((rjy * lwz) - (rjz * lwy));
        const ig_real ny = awy + ((rjz * lwx) - (rjx * lwz));
        const ig_real nz = awz + ((rjx * lwy) - (rjy * lwx));
        ig_real *mrow = s->mass_matrix[j];
        for (uint32_t i = 0u; i < j; i++) {
            const ig_real *a = sw[i];
            const ig_real *b = sv[i];
            const ig_real v = (a[0] * nx) + (a[1] * ny) + (a[2] * nz) + (b[0] * lwx) + (b[1] * lwy) + (b[2] * lwz);
            s->mass_matrix[i][j] = v;
            mrow[i] = v;
        }
    }
    /* rows and columns beyond n: zero */
    for (uint32_t i = n; i < (uint32_t)IG_MAX_JOINTS; i++) {
        for (uint32_t k = 0u; k < (uint32_t)IG_MAX_JOINTS; k++) {
            s->mass_matrix[i][k] = zero;
            s->mass_matrix[k][i] = zero;
            s->chol_u[i][k] = zero;
            s->chol_u[k][i] = zero;
        }
    }

    /* M = U U^T with U upper triangular, factored from the last joint
     * back. Then U^-1 J^T has zeros below the row of the point's link, so
     * the solves below only touch the joints that move the point. A bad
     * pivot is recorded, replaced by 1 and the work continues (fixed cost). */
    bool pd = true;
    ig_real inv_diag[IG_MAX_JOINTS] = {ONE, ONE, ONE, ONE, ONE, ONE, ONE};
    for (uint32_t jj = n; jj > 0u; jj--) {
        const uint32_t j = jj - 1u;
        ig_real *uj = s->chol_u[j];
        const ig_real mjj = s->mass_matrix[j][j];
        ig_real d = mjj;
        for (uint32_t k = jj; k < n; k++) {
            d -= uj[k] * uj[k];
        }
        if (!(d > (PIVOT_REL * mjj)) || !(d > ZERO)) {
            pd = false;
            d = ONE;
        }
        const ig_real l = IG_SFX(ig_sqrt)(d);
        const ig_real inv = ONE / l;
        uj[j] = l;
        inv_diag[j] = inv;
        for (uint32_t i = 0u; i < j; i++) {
            ig_real *ui = s->chol_u[i];
            ig_real v = s->mass_matrix[i][j];
            for (uint32_t k = jj; k < n; k++) {
                v -= ui[k] * uj[k];
            }
            ui[j] = v * inv;
            uj[i] = zero;
        }
    }

    /* Lambda_v^-1 = Y^T Y, U Y = J^T, rows 0..k (the rest are zero) */
    for (uint32_t pt = 0u; pt < (uint32_t)IG_MAX_POINTS; pt++) {
        ig_real y0[IG_MAX_JOINTS];
        ig_real y1[IG_MAX_JOINTS];
        ig_real y2[IG_MAX_JOINTS];
        ig_real xx = zero;
        ig_real yy = zero;
        ig_real zz = zero;
        ig_real xy = zero;
        ig_real xz = zero;
        ig_real yz = zero;
        const uint32_t rows = (pt < np) ? ((uint32_t)s->point_link[pt] + 1u) : 0u;
        const ig_real *j0 = s->point_jv[pt][0];
        const ig_real *j1 = s->point_jv[pt][1];
        const ig_real *j2 = s->point_jv[pt][2];
        for (uint32_t ii = rows; ii > 0u; ii--) {
            const uint32_t i = ii - 1u;
            const ig_real *ui = s->chol_u[i];
            ig_real v0 = j0[i];
            ig_real v1 = j1[i];
            ig_real v2 = j2[i];
            for (uint32_t l = ii; l < rows; l++) {
                const ig_real u = ui[l];
                v0 -= u * y0[l];
                v1 -= u * y1[l];
                v2 -= u * y2[l];
            }
            const ig_real inv = inv_diag[i];
            v0 *= inv;
            v1 *= inv;
            v2 *= inv;
            y0[i] = v0;
            y1[i] = v1;
            y2[i] = v2;
            xx += v0 * v0;
            yy += v1 * v1;
            zz += v2 * v2;
            xy += v0 * v1;
            xz += v0 * v2;
            yz += v1 * v2;
        }
        s->lambda_inv[pt][S_XX] = xx;
        s->lambda_inv[pt][S_YY] = yy;
        s->lambda_inv[pt][S_ZZ] = zz;
        s->lambda_inv[pt][S_XY] = xy;
        s->lambda_inv[pt][S_XZ] = xz;
        s->lambda_inv[pt][S_YZ] = yz;
    }
    s->valid = pd;
    return pd ? IG_OK : IG_E_NOT_PD;
}

static bool state_point_ok(const rbd_state *s, uint8_t point)
{
    bool ok = (s != NULL) && s->valid && (point < s->n_points);
    IG_ASSERT(ok);
    return ok;
}

void IG_SFX(ig_rbd_point_velocity)(const rbd_state *s, uint8_t point, const ig_real dq[], ig_real v_m_s[3])
{
    if (v_m_s == NULL) {
        IG_ASSERT(false);
        return;
    }
    v_m_s[0] = ZERO;
    v_m_s[1] = ZERO;
    v_m_s[2] = ZERO;
    if (!state_point_ok(s, point) || (dq == NULL)) {
        IG_ASSERT(dq != NULL);
        return;
    }
    const uint32_t k = (uint32_t)s->point_link[point];
    ig_real v0 = ZERO;
    ig_real v1 = ZERO;
    ig_real v2 = ZERO;
    for (uint32_t j = 0u; j <= k; j++) {
        const ig_real d = dq[j];
        v0 += s->point_jv[point][0][j] * d;
        v1 += s->point_jv[point][1][j] * d;
        v2 += s->point_jv[point][2][j] * d;
    }
    v_m_s[0] = v0;
    v_m_s[1] = v1;
    v_m_s[2] = v2;
}

ig_real IG_SFX(ig_rbd_reflected_mass_along)(const rbd_state *s, uint8_t point, const ig_real u[3])
{
    const ig_real cap = (ig_real)IG_RBD_MASS_CAP_KG;
    if (!state_point_ok(s, point)) {
        return cap;
    }
    if (u == NULL) {
        return cap;
    }
    const ig_real uu = dot3(u, u);
    if (!IG_SFX(ig_isfinite)(uu) || !(uu >= IG_R(1.0e-18))) {
        return cap;
    }
    const ig_real *a = s->lambda_inv[point];
    /* u^T A u with the off-diagonal terms doubled */
    const ig_real quad = (a[0] * u[0] * u[0]) + (a[1] * u[1] * u[1]) + (a[2] * u[2] * u[2]) +
                         (IG_R(2.0) * ((a[3] * u[0] * u[1]) + (a[4] * u[0] * u[2]) + (a[5] * u[1] * u[2])));
    return mass_from_quadratic(quad / uu);
}

/* Eigen-decomposition of the symmetric 3x3 a6 (xx yy zz xy xz yz) by cyclic
 * Jacobi rotations, a fixed 8 sweeps (3x3 converges to working precision in
 * 3-4; the rest costs little and is harmless). Eigenvalues in ev, vectors as
 * the columns of v (row-major). */
static void jacobi3(const ig_real a6[6], ig_real ev[3], ig_real v[9])
{
    ig_real a[9];
    a[0] = a6[0];
    a[4] = a6[1];
    a[8] = a6[2];
    a[1] = a6[3];
    a[3] = a6[3];
    a[2] = a6[4];
    a[6] = a6[4];
    a[5] = a6[5];
    a[7] = a6[5];
    for (uint32_t k = 0u; k < 9u; k++) {
        v[k] = ((k % 4u) == 0u) ? ONE : ZERO;
    }
    static const uint8_t pp[3] = {0u, 0u, 1u};
    static const uint8_t qq[3] = {1u, 2u, 2u};
    for (uint32_t sweep = 0u; sweep < 8u; sweep++) {
        for (uint32_t r = 0u; r < 3u; r++) {
            const uint32_t p = pp[r];
            const uint32_t q = qq[r];
            const ig_real apq = a[(p * 3u) + q];
            const ig_real scale = IG_SFX(ig_fabs)(a[(p * 3u) + p]) + IG_SFX(ig_fabs)(a[(q * 3u) + q]);
            if (!(IG_SFX(ig_fabs)(apq) > (scale * IG_REAL_EPS * IG_R(0.01)))) {
                continue;
            }
            const ig_real tau = (a[(q * 3u) + q] - a[(p * 3u) + p]) / (IG_R(2.0) * apq);
            const ig_real at = IG_SFX(ig_fabs)(tau);
            ig_real t = ONE / (at + IG_SFX(ig_sqrt)(ONE + (tau * tau)));
            if (tau < ZERO) {
                t = -t;
            }
            const ig_real c = ONE / IG_SFX(ig_sqrt)(ONE + (t * t));
            const ig_real sn = t * c;
            /* A' = G^T A G, G the rotation in the (p, q) plane */
            for (uint32_t k = 0u; k < 3u; k++) {
                const ig_real akp = a[(k * 3u) + p];
                const ig_real akq = a[(k * 3u) + q];
                a[(k * 3u) + p] = (c * akp) - (sn * akq);
                a[(k * 3u) + q] = (sn * akp) + (c * akq);
            }
            for (uint32_t k = 0u; k < 3u; k++) {
                const ig_real apk = a[(p * 3u) + k];
                const ig_real aqk = a[(q * 3u) + k];
                a[(p * 3u) + k] = (c * apk) - (sn * aqk);
                a[(q * 3u) + k] = (sn * apk) + (c * aqk);
            }
            for (uint32_t k = 0u; k < 3u; k++) {
                const ig_real vkp = v[(k * 3u) + p];
                const ig_real vkq = v[(k * 3u) + q];
                v[(k * 3u) + p] = (c * vkp) - (sn * vkq);
                v[(k * 3u) + q] = (sn * vkp) + (c * vkq);
            }
        }
    }
    ev[0] = a[0];
    ev[1] = a[4];
    ev[2] = a[8];
}

ig_status IG_SFX(ig_rbd_reflected_mass_eig)(const rbd_state *s, uint8_t point, ig_real eig_kg[3], ig_real vec[9])
{
    if ((s == NULL) || (eig_kg == NULL) || (vec == NULL) || !s->valid || (point >= s->n_points)) {
        return IG_E_ARG;
    }
    ig_real ev[3];
    ig_real v[9];
    jacobi3(s->lambda_inv[point], ev, v);
    ig_real mk[3];
    for (uint32_t k = 0u; k < 3u; k++) {
        mk[k] = mass_from_quadratic(ev[k]);
    }
    /* ascending masses: three compare-exchanges, columns of v follow */
    static const uint8_t ea[3] = {0u, 1u, 0u};
    static const uint8_t eb[3] = {1u, 2u, 1u};
    for (uint32_t r = 0u; r < 3u; r++) {
        const uint32_t i = ea[r];
        const uint32_t j = eb[r];
        if (mk[j] < mk[i]) {
            ig_real t = mk[i];
            mk[i] = mk[j];
            mk[j] = t;
            for (uint32_t k = 0u; k < 3u; k++) {
                t = v[(k * 3u) + i];
                v[(k * 3u) + i] = v[(k * 3u) + j];
                v[(k * 3u) + j] = t;
            }
        }
    }
    for (uint32_t k = 0u; k < 3u; k++) {
        eig_kg[k] = mk[k];
    }
    for (uint32_t k = 0u; k < 9u; k++) {
        vec[k] = v[k];
    }
    return IG_OK;
}

ig_status IG_SFX(ig_rbd_reflected_mass_matrix)(const rbd_state *s, uint8_t point, ig_real mc[9])
{
    ig_real mk[3];
    ig_real v[9];
    if (mc == NULL) {
        return IG_E_ARG;
    }
    ig_status st = IG_SFX(ig_rbd_reflected_mass_eig)(s, point, mk, v);
    if (st != IG_OK) {
        return st;
    }
    /* M_c = V diag(mk) V^T */
    for (uint32_t a = 0u; a < 3u; a++) {
        for (uint32_t b = 0u; b < 3u; b++) {
            mc[(a * 3u) + b] = (v[(a * 3u) + 0u] * mk[0] * v[(b * 3u) + 0u]) +
                               (v[(a * 3u) + 1u] * mk[1] * v[(b * 3u) + 1u]) +
                               (v[(a * 3u) + 2u] * mk[2] * v[(b * 3u) + 2u]);
        }
    }
    return IG_OK;
}

/* Newton steps for lambda_min (see the header). Below the smallest root,
 * with e = l1 - x, a = l2 - x >= e, b = l3 - x >= e, the cubic is
 * p = -e a b and p' = a b + e (a + b), so one step leaves
 *     e' = e * e (a + b) / (a b + e (a + b)) <= (2/3) e
 * (equality for a triple root, a = b = e; much less once e << a, b). From
 * x = 0 (e = l1), 18 steps leave e <= (2/3)^18 l1 = 6.8e-4 l1 whatever the
 * spectrum: the mass is heavier than the exact worst by at most 6.8e-4
 * relative (before the shrink below). 18, not more: each step costs about
 * 18 Cortex-M4 instructions, three points a cycle. */
#define NEWTON_STEPS 18u

/* Extra shrink of the Newton estimate in double (float: the float margins),
 * so that A - x I is positive definite by a margin above rounding. */
#if defined(IG_REAL_DOUBLE)
#define WORST_REL_SHRINK 1.0e-9
#else
#define WORST_REL_SHRINK 0.0f
#endif

ig_real IG_SFX(ig_rbd_worst_reflected_mass)(const rbd_state *s, uint8_t point)
{
    const ig_real cap = (ig_real)IG_RBD_MASS_CAP_KG;
    if (!state_point_ok(s, point)) {
        return cap;
    }
    const ig_real *a = s->lambda_inv[point];
    const ig_real xx = a[0];
    const ig_real yy = a[1];
    const ig_real zz = a[2];
    const ig_real xy = a[3];
    const ig_real xz = a[4];
    const ig_real yz = a[5];
    /* p(x) = x^3 - t x^2 + c x - d */
    const ig_real t = xx + yy + zz;
    const ig_real c = ((xx * yy) - (xy * xy)) + ((xx * zz) - (xz * xz)) + ((yy * zz) - (yz * yz));
    const ig_real d = (xx * ((yy * zz) - (yz * yz))) - (xy * ((xy * zz) - (yz * xz))) + (xz * ((xy * yz) - (yy * xz)));
    ig_real x = ZERO;
    for (uint32_t k = 0u; k < NEWTON_STEPS; k++) {
        const ig_real p = ((((x - t) * x) + c) * x) - d;
        const ig_real dp = (((IG_R(3.0) * x) - (IG_R(2.0) * t)) * x) + c;
        if (dp > ZERO) {
            x -= p / dp;
        }
    }
    /* The Newton argument holds in exact arithmetic only: with rounding, c
     * and d of a (nearly) rank-deficient matrix are noise and x can land
     * anywhere. So x is accepted only if A - x_safe I is positive definite
     * by more than the rounding noise (LDL^T pivots > 8 eps t); otherwise
     * no lower bound is known and the cap (heaviest) is returned. */
    ig_real xs = shrink_quadratic(x * (ONE - (ig_real)WORST_REL_SHRINK));
    const ig_real floor_q = ONE / cap;
    if (!(xs > floor_q)) {
        return cap;
    }
    const ig_real tol = IG_R(8.0) * IG_REAL_EPS * t;
    const ig_real p1 = xx - xs;
    bool ok = (p1 > tol);
    if (ok) {
        const ig_real l21 = xy / p1;
        const ig_real l31 = xz / p1;
        const ig_real p2 = (yy - xs) - (l21 * xy);
        ok = (p2 > tol);
        if (ok) {
            const ig_real l32 = (yz - (l31 * xy)) / p2;
            const ig_real p3 = ((zz - xs) - (l31 * xz)) - (l32 * l32 * p2);
            ok = (p3 > tol);
        }
    }
    return ok ? (ONE / xs) : cap;
}
