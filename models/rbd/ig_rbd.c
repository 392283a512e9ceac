/* ig_rbd: kinematics, CRBA mass matrix and reflected mass (templated:
 * compiled once as float, once as double; contracts in ig_rbd_tmpl.h).
 *
 * Method, briefly:
 *  - init (double): every link frame is re-oriented so that its joint axis
 *    is local z (A_i with A_i e_z = axis_i); the fixed joint transforms,
 *    centres of mass, inertias and point offsets are re-expressed once, so
 *    a cycle does one 3x3 product and one rotation about z per joint.
 *  - mass matrix: composite rigid body algorithm for a serial chain
 *    (Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 6: CRBA,
 *    M_ij = S_i^T I^c_j S_j for i <= j) written in base-frame vectors. The
 *    composite of links j..n-1 is kept about joint j's origin o_j (mass,
 *    first moment, rotational inertia), so the diagonal entries - the small
 *    wrist inertias - are not differences of large numbers; that keeps the
 *    float version accurate. Reflected rotor inertias J_rotor N^2 are added
 *    to the diagonal (the usual simplified drive model, gyroscopic coupling
 *    of the rotors neglected: Spong 1987, "Modeling and control of elastic
 *    joint robots").
 *  - Lambda_v^-1 = J M^-1 J^T = Y^T Y with Y = L^-1 J^T (M = L L^T), which is
 *    positive semi-definite by construction even after rounding.
 * Every loop runs over the model's joint/point counts (bounded by
 * IG_MAX_JOINTS / IG_MAX_POINTS); nothing depends on the data. */
#include "models/rbd/ig_rbd.h"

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
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        m->link_inertia_kgm2[i][k] = (ig_real)i6[k];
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
    rbd_model tmp;
    double prev_align[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    double aligns[IG_MAX_JOINTS][9];
    uint32_t n = (uint32_t)d->n_joints;
    tmp.desc = d;
    tmp.n_joints = d->n_joints;
    tmp.n_points = d->n_points;
    tmp.has_payload = false;
    for (uint32_t i = 0u; i < (uint32_t)IG_MAX_JOINTS; i++) {
        /* unused joints stay zero: the struct is fully defined */
        tmp.joint_is_prismatic[i] = false;
        tmp.link_mass_kg[i] = ZERO;
        tmp.rotor_inertia_kgm2[i] = ZERO;
        tmp.pos_min[i] = ZERO;
        tmp.pos_max[i] = ZERO;
        for (uint32_t k = 0u; k < 9u; k++) {
            tmp.fixed_rot[i][k] = ZERO;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            tmp.fixed_pos_m[i][k] = ZERO;
            tmp.link_com_m[i][k] = ZERO;
        }
        for (uint32_t k = 0u; k < 6u; k++) {
            tmp.link_inertia_kgm2[i][k] = ZERO;
        }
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
        for (uint32_t k = 0u; k < 9u; k++) {
            tmp.fixed_rot[i][k] = (ig_real)fr[k];
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            tmp.fixed_pos_m[i][k] = (ig_real)fp[k];
        }
        tmp.joint_is_prismatic[i] = (j->type == IG_JOINT_PRISMATIC);
        tmp.rotor_inertia_kgm2[i] = (ig_real)j->rotor_inertia_kgm2;
        tmp.pos_min[i] = (ig_real)j->pos_min;
        tmp.pos_max[i] = (ig_real)j->pos_max;
        body_from_inertial_d(&j->link, &b);
        store_link_d(&tmp, i, aligns[i], &b);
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
        tmp.flange_rot[k] = (ig_real)frl[k];
    }
    for (uint32_t k = 0u; k < 3u; k++) {
        tmp.flange_pos_m[k] = (ig_real)pfl[k];
    }
    for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
        tmp.point_link[p] = 0u;
        for (uint32_t k = 0u; k < 3u; k++) {
            tmp.point_offset_m[p][k] = ZERO;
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
            tmp.point_link[p] = (uint8_t)(n - 1u);
        } else {
            mat3_tvec_d(aligns[pt->link], pt->offset_m, off);
            tmp.point_link[p] = pt->link;
        }
        for (uint32_t k = 0u; k < 3u; k++) {
            tmp.point_offset_m[p][k] = (ig_real)off[k];
        }
    }
    tmp.payload.mass_kg = 0.0;
    for (uint32_t k = 0u; k < 3u; k++) {
        tmp.payload.com_m[k] = 0.0;
    }
    for (uint32_t k = 0u; k < 6u; k++) {
        tmp.payload.inertia_kgm2[k] = 0.0;
    }
    store_last_link_d(&tmp, NULL);
    *m = tmp;
    return IG_OK;
}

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

static void rot_mul(const ig_real a[9], const ig_real b[9], ig_real out[9])
{
    for (uint32_t r = 0u; r < 3u; r++) {
        const ig_real a0 = a[(r * 3u) + 0u];
        const ig_real a1 = a[(r * 3u) + 1u];
        const ig_real a2 = a[(r * 3u) + 2u];
        out[(r * 3u) + 0u] = (a0 * b[0]) + (a1 * b[3]) + (a2 * b[6]);
        out[(r * 3u) + 1u] = (a0 * b[1]) + (a1 * b[4]) + (a2 * b[7]);
        out[(r * 3u) + 2u] = (a0 * b[2]) + (a1 * b[5]) + (a2 * b[8]);
    }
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
        if (!IG_SFX(ig_isfinite)(q[i])) {
            return IG_E_NONFINITE;
        }
        if ((q[i] < m->pos_min[i]) || (q[i] > m->pos_max[i])) {
            return IG_E_RANGE;
        }
    }
    /* All work goes into a local state, copied out once at the end: stores
     * into a local cannot alias the model, so the compiler keeps the model
     * data in registers (about 2x faster than writing through s). */
    rbd_state w = {0}; /* entries beyond the model's counts stay zero: a deterministic state */
    w.n_joints = m->n_joints;
    w.n_points = m->n_points;

    /* forward kinematics of the aligned link frames: R_i = R_{i-1} F_i Rz(q_i) */
    for (uint32_t i = 0u; i < n; i++) {
        const ig_real *f = m->fixed_rot[i];
        const ig_real *fp = m->fixed_pos_m[i];
        ig_real b[9];
        ig_real *r = w.link_rot[i];
        ig_real *p = w.link_pos_m[i];
        if (i == 0u) {
            for (uint32_t k = 0u; k < 9u; k++) {
                b[k] = f[k];
            }
            p[0] = fp[0];
            p[1] = fp[1];
            p[2] = fp[2];
        } else {
            const ig_real *rp = w.link_rot[i - 1u];
            const ig_real *pp = w.link_pos_m[i - 1u];
            rot_mul(rp, f, b);
            p[0] = pp[0] + (rp[0] * fp[0]) + (rp[1] * fp[1]) + (rp[2] * fp[2]);
            p[1] = pp[1] + (rp[3] * fp[0]) + (rp[4] * fp[1]) + (rp[5] * fp[2]);
            p[2] = pp[2] + (rp[6] * fp[0]) + (rp[7] * fp[1]) + (rp[8] * fp[2]);
        }
        if (m->joint_is_prismatic[i]) {
            for (uint32_t k = 0u; k < 9u; k++) {
                r[k] = b[k];
            }
            p[0] += q[i] * b[2];
            p[1] += q[i] * b[5];
            p[2] += q[i] * b[8];
        } else {
            ig_real sn;
            ig_real cs;
            IG_SFX(ig_sincos)(q[i], &sn, &cs);
            /* B Rz(q): columns 0 and 1 turn, column 2 (the axis) stays */
            r[0] = (cs * b[0]) + (sn * b[1]);
            r[1] = (cs * b[1]) - (sn * b[0]);
            r[2] = b[2];
            r[3] = (cs * b[3]) + (sn * b[4]);
            r[4] = (cs * b[4]) - (sn * b[3]);
            r[5] = b[5];
            r[6] = (cs * b[6]) + (sn * b[7]);
            r[7] = (cs * b[7]) - (sn * b[6]);
            r[8] = b[8];
        }
        w.joint_axis[i][0] = r[2];
        w.joint_axis[i][1] = r[5];
        w.joint_axis[i][2] = r[8];
    }
    {
        const ig_real *rl = w.link_rot[n - 1u];
        const ig_real *pl = w.link_pos_m[n - 1u];
        ig_real dp[3];
        rot_vec(rl, m->flange_pos_m, dp);
        w.flange_pos_m[0] = pl[0] + dp[0];
        w.flange_pos_m[1] = pl[1] + dp[1];
        w.flange_pos_m[2] = pl[2] + dp[2];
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
    const ig_real px = w.link_pos_m[n - 1u][0];
    const ig_real py = w.link_pos_m[n - 1u][1];
    const ig_real pz = w.link_pos_m[n - 1u][2];
    for (uint32_t i = 0u; i < n; i++) {
        const ig_real *z = w.joint_axis[i];
        if (m->joint_is_prismatic[i]) {
            sw[i][0] = ZERO;
            sw[i][1] = ZERO;
            sw[i][2] = ZERO;
            sv[i][0] = z[0];
            sv[i][1] = z[1];
            sv[i][2] = z[2];
        } else {
            const ig_real rx = w.link_pos_m[i][0] - px;
            const ig_real ry = w.link_pos_m[i][1] - py;
            const ig_real rz = w.link_pos_m[i][2] - pz;
            sw[i][0] = z[0];
            sw[i][1] = z[1];
            sw[i][2] = z[2];
            sv[i][0] = (ry * z[2]) - (rz * z[1]);
            sv[i][1] = (rz * z[0]) - (rx * z[2]);
            sv[i][2] = (rx * z[1]) - (ry * z[0]);
        }
    }

    /* monitored points and their linear Jacobians (columns j <= link) */
    for (uint32_t pt = 0u; pt < np; pt++) {
        const uint32_t k = (uint32_t)m->point_link[pt];
        ig_real dp[3];
        ig_real x[3];
        rot_vec(w.link_rot[k], m->point_offset_m[pt], dp);
        x[0] = w.link_pos_m[k][0] + dp[0];
        x[1] = w.link_pos_m[k][1] + dp[1];
        x[2] = w.link_pos_m[k][2] + dp[2];
        w.point_pos_m[pt][0] = x[0];
        w.point_pos_m[pt][1] = x[1];
        w.point_pos_m[pt][2] = x[2];
        w.point_link[pt] = (uint8_t)k;
        /* column j: sw_j x (x - P) + sv_j for the joints that move the point */
        const ig_real rx = x[0] - px;
        const ig_real ry = x[1] - py;
        const ig_real rz = x[2] - pz;
        for (uint32_t j = 0u; j <= k; j++) {
            const ig_real *a = sw[j];
            w.point_jv[pt][0][j] = ((a[1] * rz) - (a[2] * ry)) + sv[j][0];
            w.point_jv[pt][1][j] = ((a[2] * rx) - (a[0] * rz)) + sv[j][1];
            w.point_jv[pt][2][j] = ((a[0] * ry) - (a[1] * rx)) + sv[j][2];
        }
        for (uint32_t j = k + 1u; j < n; j++) {
            w.point_jv[pt][0][j] = ZERO;
            w.point_jv[pt][1][j] = ZERO;
            w.point_jv[pt][2][j] = ZERO;
        }
    }

    /* CRBA: composite of links j..n-1 about o_j (mass, first moment
     * h = sum m (x - o_j), rotational inertia ci), built backwards */
    ig_real c_mass = ZERO;
    ig_real hx = ZERO;
    ig_real hy = ZERO;
    ig_real hz = ZERO;
    ig_real ci[6] = {ZERO, ZERO, ZERO, ZERO, ZERO, ZERO};
    for (uint32_t jj = n; jj > 0u; jj--) {
        const uint32_t j = jj - 1u;
        const ig_real *o = w.link_pos_m[j];
        if ((j + 1u) < n) {
            /* shift from A = o_{j+1} to B = o_j, r = B - A:
             * I_B = I_A + (m|r|^2 - 2 h.r) E + h r^T + r h^T - m r r^T, h_B = h_A - m r */
            const ig_real *oa = w.link_pos_m[j + 1u];
            const ig_real rx = o[0] - oa[0];
            const ig_real ry = o[1] - oa[1];
            const ig_real rz = o[2] - oa[2];
            const ig_real mrx = c_mass * rx;
            const ig_real mry = c_mass * ry;
            const ig_real mrz = c_mass * rz;
            const ig_real diag = (mrx * rx) + (mry * ry) + (mrz * rz) - (IG_R(2.0) * ((hx * rx) + (hy * ry) + (hz * rz)));
            ci[S_XX] += diag + (IG_R(2.0) * hx * rx) - (mrx * rx);
            ci[S_YY] += diag + (IG_R(2.0) * hy * ry) - (mry * ry);
            ci[S_ZZ] += diag + (IG_R(2.0) * hz * rz) - (mrz * rz);
            ci[S_XY] += (hx * ry) + (rx * hy) - (mrx * ry);
            ci[S_XZ] += (hx * rz) + (rx * hz) - (mrx * rz);
            ci[S_YZ] += (hy * rz) + (ry * hz) - (mry * rz);
            hx -= mrx;
            hy -= mry;
            hz -= mrz;
        }
        /* add link j itself: rotational inertia about its COM plus m (|d|^2 E - d d^T) */
        {
            const ig_real mj = m->link_mass_kg[j];
            ig_real d[3];
            ig_real iw[6];
            rot_vec(w.link_rot[j], m->link_com_m[j], d); /* COM - o_j */
            world_inertia6(w.link_rot[j], m->link_inertia_kgm2[j], iw);
            const ig_real mdx = mj * d[0];
            const ig_real mdy = mj * d[1];
            const ig_real mdz = mj * d[2];
            const ig_real xx = mdx * d[0];
            const ig_real yy = mdy * d[1];
            const ig_real zz = mdz * d[2];
            ci[S_XX] += iw[S_XX] + yy + zz;
            ci[S_YY] += iw[S_YY] + xx + zz;
            ci[S_ZZ] += iw[S_ZZ] + xx + yy;
            ci[S_XY] += iw[S_XY] - (mdx * d[1]);
            ci[S_XZ] += iw[S_XZ] - (mdx * d[2]);
            ci[S_YZ] += iw[S_YZ] - (mdy * d[2]);
            c_mass += mj;
            hx += mdx;
            hy += mdy;
            hz += mdz;
        }
        /* column j: linear momentum and angular momentum about o_j of the
         * composite for a unit rate of joint j */
        const ig_real zx = w.joint_axis[j][0];
        const ig_real zy = w.joint_axis[j][1];
        const ig_real zz2 = w.joint_axis[j][2];
        ig_real lx;
        ig_real ly;
        ig_real lz;
        ig_real ax;
        ig_real ay;
        ig_real az;
        ig_real mjj;
        if (m->joint_is_prismatic[j]) {
            lx = c_mass * zx;
            ly = c_mass * zy;
            lz = c_mass * zz2;
            ax = (hy * zz2) - (hz * zy);
            ay = (hz * zx) - (hx * zz2);
            az = (hx * zy) - (hy * zx);
            mjj = c_mass;
        } else {
            lx = (zy * hz) - (zz2 * hy);
            ly = (zz2 * hx) - (zx * hz);
            lz = (zx * hy) - (zy * hx);
            ax = (ci[S_XX] * zx) + (ci[S_XY] * zy) + (ci[S_XZ] * zz2);
            ay = (ci[S_XY] * zx) + (ci[S_YY] * zy) + (ci[S_YZ] * zz2);
            az = (ci[S_XZ] * zx) + (ci[S_YZ] * zy) + (ci[S_ZZ] * zz2);
            mjj = (zx * ax) + (zy * ay) + (zz2 * az);
        }
        w.mass_matrix[j][j] = mjj + m->rotor_inertia_kgm2[j];
        /* Off-diagonal entries, i < j: M_ij = S_i . F_j, the motion of
         * joint i against the composite's momentum at P: the angular
         * momentum about P is n = ang + (o_j - P) x lin. */
        const ig_real rjx = o[0] - px;
        const ig_real rjy = o[1] - py;
        const ig_real rjz = o[2] - pz;
        const ig_real nx = ax + ((rjy * lz) - (rjz * ly));
        const ig_real ny = ay + ((rjz * lx) - (rjx * lz));
        const ig_real nz = az + ((rjx * ly) - (rjy * lx));
        for (uint32_t i = 0u; i < j; i++) {
            const ig_real v = (sw[i][0] * nx) + (sw[i][1] * ny) + (sw[i][2] * nz) + (sv[i][0] * lx) +
                              (sv[i][1] * ly) + (sv[i][2] * lz);
            w.mass_matrix[i][j] = v;
            w.mass_matrix[j][i] = v;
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
        ig_real d = w.mass_matrix[j][j];
        for (uint32_t k = j + 1u; k < n; k++) {
            d -= w.chol_u[j][k] * w.chol_u[j][k];
        }
        if (!(d > (PIVOT_REL * w.mass_matrix[j][j])) || !(d > ZERO)) {
            pd = false;
            d = ONE;
        }
        const ig_real l = IG_SFX(ig_sqrt)(d);
        const ig_real inv = ONE / l;
        w.chol_u[j][j] = l;
        inv_diag[j] = inv;
        for (uint32_t i = 0u; i < j; i++) {
            ig_real v = w.mass_matrix[i][j];
            for (uint32_t k = j + 1u; k < n; k++) {
                v -= w.chol_u[i][k] * w.chol_u[j][k];
            }
            w.chol_u[i][j] = v * inv;
            w.chol_u[j][i] = ZERO;
        }
    }

    /* Lambda_v^-1 = Y^T Y, U Y = J^T, rows 0..k (the rest are zero) */
    for (uint32_t pt = 0u; pt < np; pt++) {
        const uint32_t k = (uint32_t)m->point_link[pt];
        ig_real y0[IG_MAX_JOINTS];
        ig_real y1[IG_MAX_JOINTS];
        ig_real y2[IG_MAX_JOINTS];
        ig_real xx = ZERO;
        ig_real yy = ZERO;
        ig_real zz = ZERO;
        ig_real xy = ZERO;
        ig_real xz = ZERO;
        ig_real yz = ZERO;
        for (uint32_t ii = k + 1u; ii > 0u; ii--) {
            const uint32_t i = ii - 1u;
            ig_real v0 = w.point_jv[pt][0][i];
            ig_real v1 = w.point_jv[pt][1][i];
            ig_real v2 = w.point_jv[pt][2][i];
            for (uint32_t l = i + 1u; l <= k; l++) {
                const ig_real u = w.chol_u[i][l];
                v0 -= u * y0[l];
                v1 -= u * y1[l];
                v2 -= u * y2[l];
            }
            v0 *= inv_diag[i];
            v1 *= inv_diag[i];
            v2 *= inv_diag[i];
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
        w.lambda_inv[pt][S_XX] = xx;
        w.lambda_inv[pt][S_YY] = yy;
        w.lambda_inv[pt][S_ZZ] = zz;
        w.lambda_inv[pt][S_XY] = xy;
        w.lambda_inv[pt][S_XZ] = xz;
        w.lambda_inv[pt][S_YZ] = yz;
    }
    w.valid = pd;
    *s = w;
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

/* Newton steps for lambda_min (see the header): 24 steps take even a
 * triple root (linear convergence, ratio 2/3) to within 6e-5 of it. */
#define NEWTON_STEPS 24u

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
