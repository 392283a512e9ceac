/* A reference implementation of the rigid-body quantities for the rbd
 * tests, written independently of models/rbd/ig_rbd.c: URDF-style forward
 * kinematics with libm (rpy matrices and Rodrigues' formula about the
 * described axis, no axis alignment), the body Jacobians of every link's
 * centre of mass, and
 *     M = sum_i (m_i J_vi^T J_vi + J_wi^T I_i J_wi) + diag(rotor),
 * the kinetic energy by propagating link velocities from the base, and
 * small dense linear algebra (Gauss-Jordan inverse, cofactor 3x3 inverse,
 * closed-form 3x3 symmetric eigenvalues). Host only (libm). The fixed tool
 * and the payload are separate bodies attached at the flange, so the
 * model's merging of them into the last link is checked as well. */
#ifndef TEST_RBD_REF_H
#define TEST_RBD_REF_H

#include "models/rbd/ig_robot.h"

#include <math.h>
#include <string.h>

#define REF_MAX_BODIES (IG_MAX_JOINTS + 2)

typedef struct {
    double r[9]; /* row-major */
    double p[3];
} ref_frame;

typedef struct {
    int n;                         /* joints */
    int n_bodies;                  /* links + tool + payload */
    ref_frame link[IG_MAX_JOINTS]; /* child link frames (the description's, unaligned) */
    ref_frame flange;
    double axis_w[IG_MAX_JOINTS][3];   /* joint axes in the base frame */
    double origin_w[IG_MAX_JOINTS][3]; /* joint frame origins (on the axis) */
    int body_link[REF_MAX_BODIES];     /* the link index a body moves with */
    double body_m[REF_MAX_BODIES];
    double body_c[REF_MAX_BODIES][3];  /* COM in the base frame */
    double body_i[REF_MAX_BODIES][9];  /* inertia about the COM, base axes */
    double body_rot[REF_MAX_BODIES][9]; /* orientation of the body's frame */
    double point[IG_MAX_POINTS][3];
    int point_link[IG_MAX_POINTS];
} ref_kin;

static inline void ref_mat_mul(const double a[9], const double b[9], double o[9])
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            o[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
        }
    }
}

static inline void ref_mat_vec(const double a[9], const double v[3], double o[3])
{
    for (int r = 0; r < 3; r++) {
        o[r] = a[r * 3] * v[0] + a[r * 3 + 1] * v[1] + a[r * 3 + 2] * v[2];
    }
}

static inline void ref_cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline void ref_rpy(const double rpy[3], double r[9])
{
    double rx[9] = {1, 0, 0, 0, cos(rpy[0]), -sin(rpy[0]), 0, sin(rpy[0]), cos(rpy[0])};
    double ry[9] = {cos(rpy[1]), 0, sin(rpy[1]), 0, 1, 0, -sin(rpy[1]), 0, cos(rpy[1])};
    double rz[9] = {cos(rpy[2]), -sin(rpy[2]), 0, sin(rpy[2]), cos(rpy[2]), 0, 0, 0, 1};
    double t[9];
    ref_mat_mul(rz, ry, t);
    ref_mat_mul(t, rx, r);
}

/* Rodrigues: rotation by angle q about the unit axis k. */
static inline void ref_axis_angle(const double k_in[3], double q, double r[9])
{
    double n = sqrt(k_in[0] * k_in[0] + k_in[1] * k_in[1] + k_in[2] * k_in[2]);
    double k[3] = {k_in[0] / n, k_in[1] / n, k_in[2] / n};
    double c = cos(q), s = sin(q), v = 1.0 - c;
    r[0] = c + k[0] * k[0] * v;
    r[1] = k[0] * k[1] * v - k[2] * s;
    r[2] = k[0] * k[2] * v + k[1] * s;
    r[3] = k[1] * k[0] * v + k[2] * s;
    r[4] = c + k[1] * k[1] * v;
    r[5] = k[1] * k[2] * v - k[0] * s;
    r[6] = k[2] * k[0] * v - k[1] * s;
    r[7] = k[2] * k[1] * v + k[0] * s;
    r[8] = c + k[2] * k[2] * v;
}

static inline void ref_inertia9(const double i6[6], double i9[9])
{
    i9[0] = i6[0];
    i9[4] = i6[1];
    i9[8] = i6[2];
    i9[1] = i9[3] = i6[3];
    i9[2] = i9[6] = i6[4];
    i9[5] = i9[7] = i6[5];
}

/* R I R^T */
static inline void ref_rotate_inertia(const double r[9], const double i9[9], double o[9])
{
    double t[9], rt[9];
    ref_mat_mul(r, i9, t);
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            rt[a * 3 + b] = r[b * 3 + a];
        }
    }
    ref_mat_mul(t, rt, o);
}

static inline void ref_add_body(ref_kin *k, int link, const ref_frame *f, const ig_inertial *in)
{
    int b = k->n_bodies++;
    double i9[9], c[3];
    k->body_link[b] = link;
    k->body_m[b] = in->mass_kg;
    ref_mat_vec(f->r, in->com_m, c);
    for (int j = 0; j < 3; j++) {
        k->body_c[b][j] = f->p[j] + c[j];
    }
    ref_inertia9(in->inertia_kgm2, i9);
    ref_rotate_inertia(f->r, i9, k->body_i[b]);
    memcpy(k->body_rot[b], f->r, sizeof f->r);
}

/* Forward kinematics of description d at q, with an optional payload. */
static inline void ref_fk(const ig_robot_desc *d, const double *q, const ig_inertial *payload, ref_kin *k)
{
    ref_frame cur = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}};
    memset(k, 0, sizeof *k);
    k->n = d->n_joints;
    for (int i = 0; i < d->n_joints; i++) {
        const ig_joint_desc *j = &d->joints[i];
        double rf[9], rj[9], dp[3];
        ref_rpy(j->origin_rpy_rad, rf);
        ref_mat_vec(cur.r, j->origin_xyz_m, dp);
        ref_frame jf;
        for (int a = 0; a < 3; a++) {
            jf.p[a] = cur.p[a] + dp[a];
        }
        ref_mat_mul(cur.r, rf, jf.r);
        ref_mat_vec(jf.r, j->axis, k->axis_w[i]);
        double an = sqrt(k->axis_w[i][0] * k->axis_w[i][0] + k->axis_w[i][1] * k->axis_w[i][1] +
                         k->axis_w[i][2] * k->axis_w[i][2]);
        for (int a = 0; a < 3; a++) {
            k->axis_w[i][a] /= an;
            k->origin_w[i][a] = jf.p[a];
        }
        if (j->type == IG_JOINT_REVOLUTE) {
            ref_axis_angle(j->axis, q[i], rj);
            ref_mat_mul(jf.r, rj, cur.r);
            memcpy(cur.p, jf.p, sizeof cur.p);
        } else {
            memcpy(cur.r, jf.r, sizeof cur.r);
            for (int a = 0; a < 3; a++) {
                cur.p[a] = jf.p[a] + k->axis_w[i][a] * q[i];
            }
        }
        k->link[i] = cur;
        ref_add_body(k, i, &cur, &j->link);
    }
    {
        double rf[9], dp[3];
        ref_rpy(d->flange_rpy_rad, rf);
        ref_mat_mul(cur.r, rf, k->flange.r);
        ref_mat_vec(cur.r, d->flange_xyz_m, dp);
        for (int a = 0; a < 3; a++) {
            k->flange.p[a] = cur.p[a] + dp[a];
        }
    }
    if (d->has_tool) {
        ref_add_body(k, d->n_joints - 1, &k->flange, &d->tool);
    }
    if (payload != NULL) {
        ref_add_body(k, d->n_joints - 1, &k->flange, payload);
    }
    for (int p = 0; p < d->n_points; p++) {
        const ig_point_desc *pt = &d->points[p];
        const ref_frame *f = (pt->link == IG_LINK_FLANGE) ? &k->flange : &k->link[pt->link];
        double dp[3];
        ref_mat_vec(f->r, pt->offset_m, dp);
        for (int a = 0; a < 3; a++) {
            k->point[p][a] = f->p[a] + dp[a];
        }
        k->point_link[p] = (pt->link == IG_LINK_FLANGE) ? d->n_joints - 1 : pt->link;
    }
}

/* Linear (jv) and angular (jw) Jacobian of point x moving with link `link`. */
static inline void ref_jacobian(const ig_robot_desc *d, const ref_kin *k, const double x[3], int link,
                         double jv[3][IG_MAX_JOINTS], double jw[3][IG_MAX_JOINTS])
{
    for (int j = 0; j < k->n; j++) {
        double col[3] = {0, 0, 0}, colw[3] = {0, 0, 0};
        if (j <= link) {
            if (d->joints[j].type == IG_JOINT_REVOLUTE) {
                double rel[3] = {x[0] - k->origin_w[j][0], x[1] - k->origin_w[j][1], x[2] - k->origin_w[j][2]};
                ref_cross(k->axis_w[j], rel, col);
                memcpy(colw, k->axis_w[j], sizeof colw);
            } else {
                memcpy(col, k->axis_w[j], sizeof col);
            }
        }
        for (int a = 0; a < 3; a++) {
            jv[a][j] = col[a];
            jw[a][j] = colw[a];
        }
    }
}

/* M = sum over bodies of m J_v^T J_v + J_w^T I J_w, plus the rotor inertias. */
static inline void ref_mass_matrix(const ig_robot_desc *d, const ref_kin *k, double mm[IG_MAX_JOINTS][IG_MAX_JOINTS])
{
    memset(mm, 0, sizeof(double) * IG_MAX_JOINTS * IG_MAX_JOINTS);
    for (int b = 0; b < k->n_bodies; b++) {
        double jv[3][IG_MAX_JOINTS], jw[3][IG_MAX_JOINTS];
        ref_jacobian(d, k, k->body_c[b], k->body_link[b], jv, jw);
        for (int r = 0; r < k->n; r++) {
            for (int c = 0; c < k->n; c++) {
                double lin = 0.0, ang = 0.0;
                for (int a = 0; a < 3; a++) {
                    lin += jv[a][r] * jv[a][c];
                    for (int e = 0; e < 3; e++) {
                        ang += jw[a][r] * k->body_i[b][a * 3 + e] * jw[e][c];
                    }
                }
                mm[r][c] += k->body_m[b] * lin + ang;
            }
        }
    }
    for (int i = 0; i < k->n; i++) {
        mm[i][i] += d->joints[i].rotor_inertia_kgm2;
    }
}

/* Kinetic energy by propagating velocities outward from the base (no
 * Jacobians): omega_i = omega_{i-1} + z_i dq_i (revolute), the joint
 * origin's velocity from the previous one by rigid-body transport. */
static inline double ref_kinetic_energy(const ig_robot_desc *d, const ref_kin *k, const double *dq)
{
    double w_prev[3] = {0, 0, 0}, v_prev[3] = {0, 0, 0}, o_prev[3] = {0, 0, 0};
    double w[IG_MAX_JOINTS][3], vo[IG_MAX_JOINTS][3];
    for (int i = 0; i < k->n; i++) {
        double rel[3] = {k->origin_w[i][0] - o_prev[0], k->origin_w[i][1] - o_prev[1],
                         k->origin_w[i][2] - o_prev[2]};
        double t[3];
        ref_cross(w_prev, rel, t);
        for (int a = 0; a < 3; a++) {
            vo[i][a] = v_prev[a] + t[a];
            w[i][a] = w_prev[a];
        }
        if (d->joints[i].type == IG_JOINT_REVOLUTE) {
            for (int a = 0; a < 3; a++) {
                w[i][a] += k->axis_w[i][a] * dq[i];
            }
        } else {
            for (int a = 0; a < 3; a++) {
                vo[i][a] += k->axis_w[i][a] * dq[i];
            }
        }
        memcpy(w_prev, w[i], sizeof w_prev);
        memcpy(v_prev, vo[i], sizeof v_prev);
        memcpy(o_prev, k->origin_w[i], sizeof o_prev);
    }
    double e = 0.0;
    for (int b = 0; b < k->n_bodies; b++) {
        int l = k->body_link[b];
        double rel[3] = {k->body_c[b][0] - k->origin_w[l][0], k->body_c[b][1] - k->origin_w[l][1],
                         k->body_c[b][2] - k->origin_w[l][2]};
        double t[3], v[3], iw[3];
        ref_cross(w[l], rel, t);
        for (int a = 0; a < 3; a++) {
            v[a] = vo[l][a] + t[a];
        }
        ref_mat_vec(k->body_i[b], w[l], iw);
        e += 0.5 * k->body_m[b] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
             0.5 * (w[l][0] * iw[0] + w[l][1] * iw[1] + w[l][2] * iw[2]);
    }
    for (int i = 0; i < k->n; i++) {
        e += 0.5 * d->joints[i].rotor_inertia_kgm2 * dq[i] * dq[i];
    }
    return e;
}

/* Gauss-Jordan inverse with partial pivoting; returns 0 if singular. */
static inline int ref_inverse(int n, double a_in[IG_MAX_JOINTS][IG_MAX_JOINTS], double inv[IG_MAX_JOINTS][IG_MAX_JOINTS])
{
    double a[IG_MAX_JOINTS][2 * IG_MAX_JOINTS];
    for (int r = 0; r < n; r++) {
        for (int c = 0; c < n; c++) {
            a[r][c] = a_in[r][c];
            a[r][n + c] = (r == c) ? 1.0 : 0.0;
        }
    }
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++) {
            if (fabs(a[r][c]) > fabs(a[piv][c])) {
                piv = r;
            }
        }
        if (fabs(a[piv][c]) < 1e-300) {
            return 0;
        }
        for (int e = 0; e < 2 * n; e++) {
            double t = a[c][e];
            a[c][e] = a[piv][e];
            a[piv][e] = t;
        }
        double f = 1.0 / a[c][c];
        for (int e = 0; e < 2 * n; e++) {
            a[c][e] *= f;
        }
        for (int r = 0; r < n; r++) {
            if (r != c) {
                double g = a[r][c];
                for (int e = 0; e < 2 * n; e++) {
                    a[r][e] -= g * a[c][e];
                }
            }
        }
    }
    for (int r = 0; r < n; r++) {
        for (int c = 0; c < n; c++) {
            inv[r][c] = a[r][n + c];
        }
    }
    return 1;
}

/* Lambda_v^-1 = J M^-1 J^T (3x3 row-major) from reference quantities. */
static inline void ref_lambda_inv(int n, double jv[3][IG_MAX_JOINTS], double minv[IG_MAX_JOINTS][IG_MAX_JOINTS],
                           double out[9])
{
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            double s = 0.0;
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    s += jv[a][i] * minv[i][j] * jv[b][j];
                }
            }
            out[a * 3 + b] = s;
        }
    }
}

/* Explicit 3x3 inverse by cofactors; returns the determinant. */
static inline double ref_inverse3(const double m[9], double o[9])
{
    double c00 = m[4] * m[8] - m[5] * m[7];
    double c01 = m[5] * m[6] - m[3] * m[8];
    double c02 = m[3] * m[7] - m[4] * m[6];
    double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
    o[0] = c00 / det;
    o[3] = c01 / det;
    o[6] = c02 / det;
    o[1] = (m[2] * m[7] - m[1] * m[8]) / det;
    o[4] = (m[0] * m[8] - m[2] * m[6]) / det;
    o[7] = (m[1] * m[6] - m[0] * m[7]) / det;
    o[2] = (m[1] * m[5] - m[2] * m[4]) / det;
    o[5] = (m[2] * m[3] - m[0] * m[5]) / det;
    o[8] = (m[0] * m[4] - m[1] * m[3]) / det;
    return det;
}

/* Eigenvalues of a symmetric 3x3 (ascending), closed form (trigonometric
 * solution of the characteristic cubic). */
static inline void ref_eig3(const double a[9], double ev[3])
{
    double p1 = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
    double q = (a[0] + a[4] + a[8]) / 3.0;
    if (p1 < 1e-300) {
        ev[0] = a[0];
        ev[1] = a[4];
        ev[2] = a[8];
    } else {
        double p2 = (a[0] - q) * (a[0] - q) + (a[4] - q) * (a[4] - q) + (a[8] - q) * (a[8] - q) + 2.0 * p1;
        double p = sqrt(p2 / 6.0);
        double b[9];
        for (int i = 0; i < 9; i++) {
            b[i] = (a[i] - ((i % 4 == 0) ? q : 0.0)) / p;
        }
        double detb = b[0] * (b[4] * b[8] - b[5] * b[7]) - b[1] * (b[3] * b[8] - b[5] * b[6]) +
                      b[2] * (b[3] * b[7] - b[4] * b[6]);
        double r = detb / 2.0;
        double phi = (r <= -1.0) ? M_PI / 3.0 : (r >= 1.0) ? 0.0 : acos(r) / 3.0;
        ev[2] = q + 2.0 * p * cos(phi);
        ev[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
        ev[1] = 3.0 * q - ev[0] - ev[2];
    }
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2 - i; j++) {
            if (ev[j] > ev[j + 1]) {
                double t = ev[j];
                ev[j] = ev[j + 1];
                ev[j + 1] = t;
            }
        }
    }
}

/* A configuration uniformly inside the limits (shrunk by a hair so that the
 * float cast of a limit value stays inside). */
static inline void ref_random_q(const ig_robot_desc *d, ig_test_rng *rng, double *q)
{
    for (int i = 0; i < d->n_joints; i++) {
        double lo = d->joints[i].pos_min, hi = d->joints[i].pos_max;
        double span = hi - lo;
        q[i] = ig_test_rng_uniform(rng, lo + 1e-6 * span, hi - 1e-6 * span);
    }
}

/* A made-up arm that exercises what the shipped ones do not: a prismatic
 * joint, axes other than z, rotated joint frames, a tool with an offset
 * frame, points on every kind of link. */
static inline ig_robot_desc ref_mixed_robot(void)
{
    ig_robot_desc d;
    memset(&d, 0, sizeof d);
    d.name = "mixed";
    d.source = "test";
    d.n_joints = 4;
    d.joints[0] = (ig_joint_desc){"j1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.3}, {0.1, 0.2, 0.3}, {0.0, 0.6, 0.8},
                                  -2.5, 2.5, 2.0, 0.4, {2.0, {0.05, 0.02, 0.1}, {0.02, 0.03, 0.025, 0.001, -0.002, 0.003}}};
    d.joints[1] = (ig_joint_desc){"j2", IG_JOINT_PRISMATIC, {0.1, 0.0, 0.2}, {0.0, -0.5, 0.0}, {0.0, 1.0, 0.0},
                                  -0.3, 0.4, 0.5, 1.5, {1.5, {0.0, 0.1, 0.0}, {0.01, 0.012, 0.015, 0.0, 0.001, 0.0}}};
    d.joints[2] = (ig_joint_desc){"j3", IG_JOINT_REVOLUTE, {0.0, 0.3, 0.0}, {1.5707963267948966, 0.0, 0.2},
                                  {1.0, 0.0, 0.0}, -3.0, 3.0, 2.0, 0.1,
                                  {1.0, {0.1, 0.0, 0.05}, {0.005, 0.006, 0.007, 0.0005, 0.0, -0.0004}}};
    d.joints[3] = (ig_joint_desc){"j4", IG_JOINT_REVOLUTE, {0.2, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, -1.0},
                                  -3.0, 3.0, 2.0, 0.0, {0.5, {0.0, 0.0, 0.05}, {0.002, 0.002, 0.001, 0.0, 0.0, 0.0}}};
    d.flange_xyz_m[2] = 0.1;
    d.flange_rpy_rad[0] = 0.4;
    d.flange_rpy_rad[2] = -0.7;
    d.n_points = 4;
    d.points[0] = (ig_point_desc){"tip", IG_LINK_FLANGE, {0.01, 0.02, 0.05}, 0.05};
    d.points[1] = (ig_point_desc){"l3", 2, {0.1, -0.05, 0.0}, 0.05};
    d.points[2] = (ig_point_desc){"slider", 1, {0.0, 0.0, 0.1}, 0.05};
    d.points[3] = (ig_point_desc){"l1", 0, {0.0, 0.2, 0.0}, 0.05};
    d.has_tool = true;
    d.tool = (ig_inertial){0.6, {0.0, 0.01, 0.04}, {0.001, 0.0012, 0.0008, 0.0001, 0.0, 0.0}};
    return d;
}

#endif
