/* The 6-DOF robot-human collision model (contract in ig_collision.h;
 * equations and assumptions in docs/model.md).
 *
 * Generalised coordinates q (paper Fig. 3(b), eq. 6):
 *   q0 x_r   robot sphere front along +x (the human faces -x); -0.30 m at first touch
 *   q1 th1   torso angle from +x about the H-point (90 deg upright)
 *   q2 th2   neck angle relative to the torso, about C7 (> 0: flexion, forward)
 *   q3 th3   head angle relative to the neck, about the O.C. (> 0: flexion)
 *   q4 x4    sternum compression relative to the torso (along the torso normal)
 *   q5 x5    Maxwell-node compression relative to the torso
 * The robot is decoupled in the mass matrix (eq. 6). The human's equations
 * (Lagrange, eq. 6) are written in closed form in the absolute link angles
 * phi1 = th1, phi2 = th1 + th2, phi3 = phi2 + th3, where the mass matrix of
 * the chain is the textbook one (M_ij = const * cos(phi_i - phi_j)), and
 * the joint torques of the relative joints enter as action/reaction pairs;
 * the state stays in the relative angles (th = T^-1 phi). The sternum and
 * node couple to the torso angle only through a constant term (-m l_cs), so
 * they are eliminated exactly (Schur complement on phi1) and every
 * evaluation is one closed-form 3x3 symmetric solve. */
#include "models/collision/ig_collision.h"

#include "models/collision/ig_injury.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NQ 6
#define NY (2 * NQ)
#define G0 9.80665 /* g for "multiples of g" (the paper's 9.8 rounds this) */
#define X_TOUCH_M (-0.30) /* paper Sec. 4.1 */
#define IG_PI_LOCAL 3.14159265358979323846
#define BRAKE_V_EPS_M_S 1e-3 /* Coulomb brake regularised below 1 mm/s (deterministic, no event logic) */

/* The fixed step of a run (docs/model.md, "Integrator"; ig_collision_step_s):
 * the largest step that divides the 3 ms a3ms window (so every criterion's
 * window is a whole number of samples and halving p->step_s halves it
 * exactly), is no larger than p->step_s, and keeps
 *   h * omega_u <= STEP_OMEGA_H        for the lightly damped oscillations
 *       (contact spring against the robot and the body's effective mass at
 *       the contact; the chain's joint springs),
 *   h * omega_d <= STEP_OMEGA_DAMPED_H for the chest's heavily damped ones
 *       (sternum between contact, k_r and the Maxwell node: damping ratio
 *       about 0.9 from c_b and c_ve, so their errors decay instead of adding up),
 *   h * c / m   <= STEP_RATE_H         for every first-order element
 *       (sternum and node dampers, neck dampers, the brake's regularisation).
 * As fractions of the period 2 pi / omega: h <= T / 79 (light damping) and
 * h <= T / 21 (chest). The omega^2 are upper bounds (Weyl: the largest
 * eigenvalue of a sum of positive semi-definite stiffnesses is at most the
 * sum of theirs): k_c / mu with the body's effective mass 1 / (n' J M^-1 J' n)
 * at the initial posture, plus trace(M^-1 K) of the joint springs (>= their
 * largest eigenvalue), plus the chest springs over the sternum and node
 * masses. The three constants were chosen from the convergence study in
 * docs/model.md (halving the step changes no index by more than 0.15 % in
 * tests/property/test_collision_convergence.c). */
#define STEP_OMEGA_H 0.08
#define STEP_OMEGA_DAMPED_H 0.3
#define STEP_RATE_H 1.0
#define STEP_WINDOW_S 0.003 /* a3ms window: the step divides it */

typedef struct {
    const ig_collision_params *p;
    ig_region site;
    bool clamped;
    bool chest_site;   /* the sternum and node move (chest impacts) */
    bool head_site;    /* frontal bone or nose: the contact point is on the head */
    double m_r;        /* reflected robot mass */
    double inv_m_r;
    double v_cmd;      /* commanded speed */
    double kp, kd;     /* drive gains */
    double x_end;      /* drive target */
    double pe0[2];     /* robot sphere centre at first touch */
    double n0[2];      /* contact normal at first touch (robot -> body) */
    double pi0[2];     /* body contact point at the initial posture */
    double t_stop;     /* clamped: drive off, brake on from here (inf until detected) */
    bool braking;      /* t_stop passed: the integrator splits the step at t_stop */
    double brake_N;    /* m_r * brake deceleration */
    /* the site */
    double k_c, radius_sum, lever;
    /* chain constants (absolute angles): M11 = m11_0 + m4 x4^2 + m5 x5^2
     * (sternum and node eliminated: m11_0 excludes their (m4 + m5) l_cs^2
     * when they move, includes it when they ride rigidly on the torso) */
    double m11_0, mA, mB, mC, m22, m33; /* M12 = mA c21, M13 = mB c31, M23 = mC c32 */
    double g1, g2, g3;                  /* gravity torques: -g_k cos(phi_k) */
    double L1, L2, l3, lcs, la;
    double m3, m4, m5, inv_m4, inv_m5;
    double g;
} sim_ctx;

/* What one evaluation of the dynamics yields besides the derivative. */
typedef struct {
    double force_N;        /* contact force magnitude */
    double delta_m;        /* contact penetration (> 0 in contact) */
    double delta_rate_m_s; /* its rate */
    double head_acc[2];
    double chest_acc[2];
    double neck_axial_N;   /* > 0 compression */
    double neck_shear_N;
    double neck_moment_Nm; /* > 0 flexion */
} observables;

/* max without libm's NaN rules (fmax is a call; inputs here are finite) */
static double max_d(double a, double b)
{
    return (b > a) ? b : a;
}

static double neck_k(const ig_collision_params *p, double ang, double rate)
{
    double s = p->neck_switch_on_velocity ? rate : ang;
    return (s >= 0.0) ? p->neck_k_flexion_Nm_rad : p->neck_k_extension_Nm_rad;
}

static double neck_c(const ig_collision_params *p, double ang, double rate)
{
    double s = p->neck_switch_on_velocity ? rate : ang;
    return (s >= 0.0) ? p->neck_c_flexion_Nms_rad : p->neck_c_extension_Nms_rad;
}

/* Rib-cage spring of eq. 5a, continuous at the knee (bilinear): a force
 * that jumps by 2 kN at 38 mm would be unphysical, and the bilinear reading
 * reproduces Table X's constrained forces (docs/model.md). */
static double chest_kr_force(const ig_collision_params *p, double x)
{
    double knee = p->chest_kr_knee_m;
    if (x < knee) {
        return p->chest_kr_low_N_m * x;
    }
    return p->chest_kr_low_N_m * knee + p->chest_kr_high_N_m * (x - knee);
}

/* Drive (PD on the reference toward the target, eq. 10) until the stop,
 * then the category-0 brake (Coulomb, regularised below 1 mm/s). */
static double robot_force(const sim_ctx *c, double t, double x, double v)
{
    const ig_collision_params *p = c->p;
    if (!c->braking) {
        double x_ref = X_TOUCH_M + c->v_cmd * t;
        double v_ref = c->v_cmd;
        if (x_ref >= c->x_end) {
            x_ref = c->x_end;
            v_ref = 0.0;
        }
        double f_drive = c->kp * (x_ref - x) + c->kd * (v_ref - v);
        if (p->drive_force_max_N > 0.0) {
            f_drive = fmax(-p->drive_force_max_N, fmin(p->drive_force_max_N, f_drive));
        }
        return f_drive;
    }
    double sat = v / BRAKE_V_EPS_M_S;
    sat = (sat > 1.0) ? 1.0 : ((sat < -1.0) ? -1.0 : sat);
    return -c->brake_N * sat;
}

/* Contact (eq. 7-8) between the robot sphere (centre pe) and the body
 * sphere (centre = contact point pi), with their velocities; returns the
 * force vector on the body and fills the observables' contact part. */
static void contact_force(const sim_ctx *c, const double pi_[2], const double vi[2], double x_r, double v_r,
                          double f[2], observables *obs)
{
    double dx = pi_[0] - (c->pe0[0] + (x_r - X_TOUCH_M));
    double dy = pi_[1] - c->pe0[1];
    double dist = sqrt(dx * dx + dy * dy);
    double delta = c->radius_sum - dist;
    double nx = c->n0[0], ny = c->n0[1];
    if (dist > 0.0) {
        double inv_dist = 1.0 / dist;
        nx = dx * inv_dist;
        ny = dy * inv_dist;
    }
    if (c->clamped && ((dx * c->n0[0] + dy * c->n0[1]) < 0.0)) {
        /* Body fixed and the robot sphere's centre past the body sphere's
         * (penetration beyond R_e + R_i, only at extreme inputs): keep eq. 7
         * monotone (delta grows on, force along the initial normal), never
         * let the force fall because the spheres overlap "through" each
         * other. (A free body can legitimately slide away under the robot.) */
        delta = c->radius_sum + dist;
        nx = c->n0[0];
        ny = c->n0[1];
    }
    /* d delta / dt = -n . (v_i - v_e) */
    double delta_rate = -(nx * (vi[0] - v_r) + ny * vi[1]);
    double fc = (delta > 0.0) ? c->k_c * delta : 0.0;
    if ((fc > 0.0) && (c->p->contact_hc_damping_s_m > 0.0)) {
        /* Hunt-Crossley-like dissipation k delta (1 + lambda delta'), never
         * pulling (a hypothesis of docs/model.md; the paper's eq. 7 is
         * Hooke's law, lambda = 0 by default) */
        fc = fmax(0.0, fc * (1.0 + c->p->contact_hc_damping_s_m * delta_rate));
    }
    f[0] = fc * nx;
    f[1] = fc * ny;
    if (obs != NULL) {
        obs->force_N = fc;
        obs->delta_m = delta;
        obs->delta_rate_m_s = delta_rate;
    }
}

/* Constrained human (Sec. 4.1: theta_h1 = 90 deg, theta_h2 = theta_h3 = 0):
 * only the robot, the sternum and the Maxwell node move, along x. */
static void dynamics_clamped(const sim_ctx *c, double t, const double y[NY], double dy[NY], observables *obs)
{
    const ig_collision_params *p = c->p;
    const double *q = y;
    const double *v = y + NQ;
    double pi_[2] = {c->pi0[0], c->pi0[1]};
    double vi[2] = {0.0, 0.0};
    if (c->chest_site) {
        pi_[0] += q[4]; /* the sternum, -x4 a1 with a1 = (-1, 0) */
        vi[0] = v[4];
    }
    double f[2];
    contact_force(c, pi_, vi, q[0], v[0], f, obs);
    double cb = (v[4] >= 0.0) ? p->chest_cb_compress_Ns_m : p->chest_cb_recover_Ns_m;
    double f_voigt = chest_kr_force(p, q[4]) + cb * v[4];
    double f_damp = p->chest_cve_Ns_m * (v[4] - v[5]);
    double f_st = -f_voigt - f_damp + (c->chest_site ? f[0] : 0.0);
    double f_robot = robot_force(c, t, q[0], v[0]);
    dy[0] = v[0];
    dy[1] = 0.0;
    dy[2] = 0.0;
    dy[3] = 0.0;
    dy[4] = v[4];
    dy[5] = v[5];
    dy[NQ + 0] = (f_robot - f[0]) * c->inv_m_r;
    dy[NQ + 1] = 0.0;
    dy[NQ + 2] = 0.0;
    dy[NQ + 3] = 0.0;
    dy[NQ + 4] = f_st * c->inv_m4;
    dy[NQ + 5] = (f_damp - p->chest_kve_N_m * q[5]) * c->inv_m5;
    if (obs != NULL) {
        obs->head_acc[0] = obs->head_acc[1] = 0.0;
        obs->chest_acc[0] = obs->chest_acc[1] = 0.0;
        obs->neck_axial_N = obs->neck_shear_N = obs->neck_moment_Nm = 0.0;
    }
}

/* sin and cos for |x| <= pi/4 by their Taylor series to x^15 / x^16
 * (truncation < 5e-17, i.e. below double rounding), else libm. The model's
 * angles are small offsets (neck, head) or near 90 deg (torso, passed as
 * the offset from 90 deg), so the polynomial is the path taken; it replaces
 * libm's sincos, a third of a run's time. Pure arithmetic: deterministic. */
static void sincos_small(double x, double *s, double *c)
{
    if (fabs(x) > 0.78539816339744831) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    double x2 = x * x;
    double ps = -1.0 / 1307674368000.0;          /* -1/15! */
    ps = ps * x2 + 1.0 / 6227020800.0;           /* 1/13! */
    ps = ps * x2 - 1.0 / 39916800.0;             /* -1/11! */
    ps = ps * x2 + 1.0 / 362880.0;               /* 1/9! */
    ps = ps * x2 - 1.0 / 5040.0;
    ps = ps * x2 + 1.0 / 120.0;
    ps = ps * x2 - 1.0 / 6.0;
    *s = x + x * x2 * ps;
    double pc = 1.0 / 20922789888000.0;          /* 1/16! */
    pc = pc * x2 - 1.0 / 87178291200.0;          /* -1/14! */
    pc = pc * x2 + 1.0 / 479001600.0;            /* 1/12! */
    pc = pc * x2 - 1.0 / 3628800.0;              /* -1/10! */
    pc = pc * x2 + 1.0 / 40320.0;
    pc = pc * x2 - 1.0 / 720.0;
    pc = pc * x2 + 1.0 / 24.0;
    pc = pc * x2 - 0.5;
    *c = 1.0 + x2 * pc;
}

/* Unconstrained human. Absolute angles phi_k, unit vectors u_k along the
 * links, a_k = u_k rotated by +90 deg. With relative joints the chain's
 * point accelerations are sum_k (d p / d phi_k) phi_k'' - sum_k l_k w_k^2
 * u_k, which gives the closed forms below (A = (m2 l2 + m3 L2) L1,
 * B = m3 l3 L1, C = m3 L2 l3; s_ij = sin(phi_i - phi_j)). */
static void dynamics(const sim_ctx *c, double t, const double y[NY], double dy[NY], observables *obs)
{
    if (c->clamped) {
        dynamics_clamped(c, t, y, dy, obs);
        return;
    }
    const ig_collision_params *p = c->p;
    const double *q = y;
    const double *v = y + NQ;

    double s1, c1, st2, ct2, st3, ct3, d1s, d1c;
    sincos_small(q[1] - 0.5 * IG_PI_LOCAL, &d1s, &d1c); /* th1 = 90 deg + d */
    s1 = d1c;
    c1 = -d1s;
    sincos_small(q[2], &st2, &ct2);
    sincos_small(q[3], &st3, &ct3);
    /* phi2 = phi1 + th2, phi3 = phi2 + th3 */
    double c2 = c1 * ct2 - s1 * st2, s2 = s1 * ct2 + c1 * st2;
    double c3 = c2 * ct3 - s2 * st3, s3 = s2 * ct3 + c2 * st3;
    double c31 = ct2 * ct3 - st2 * st3, s31 = st2 * ct3 + ct2 * st3; /* cos/sin(phi3 - phi1) */
    double w1 = v[1], w2 = v[1] + v[2], w3 = w2 + v[3];
    double w1s = w1 * w1, w2s = w2 * w2, w3s = w3 * w3;
    double x4 = q[4], x5 = q[5];

    /* generalised forces in phi (velocity products, gravity) */
    double Q1 = c->mA * w2s * st2 + c->mB * w3s * s31 - c->g1 * c1;
    double Q2 = -c->mA * w1s * st2 + c->mC * w3s * st3 - c->g2 * c2;
    double Q3 = -c->mB * w1s * s31 - c->mC * w2s * st3 - c->g3 * c3;

    /* contact (eq. 7-8) at p_i on the site's link, generalised forces
     * J_i' F (eq. 9b, 11, 12) */
    double L1 = c->L1, L2 = c->L2, lv = c->lever;
    double f[2], pi_[2], vi[2];
    double a1[2] = {-s1, c1}, a2[2] = {-s2, c2}, a3[2] = {-s3, c3};
    if (c->head_site) {
        pi_[0] = L1 * c1 + L2 * c2 + lv * c3;
        pi_[1] = L1 * s1 + L2 * s2 + lv * s3;
        vi[0] = L1 * w1 * a1[0] + L2 * w2 * a2[0] + lv * w3 * a3[0];
        vi[1] = L1 * w1 * a1[1] + L2 * w2 * a2[1] + lv * w3 * a3[1];
        contact_force(c, pi_, vi, q[0], v[0], f, obs);
        Q1 += L1 * (a1[0] * f[0] + a1[1] * f[1]);
        Q2 += L2 * (a2[0] * f[0] + a2[1] * f[1]);
        Q3 += lv * (a3[0] * f[0] + a3[1] * f[1]);
    } else if (!c->chest_site) { /* larynx, eq. 11 */
        pi_[0] = L1 * c1 + lv * c2;
        pi_[1] = L1 * s1 + lv * s2;
        vi[0] = L1 * w1 * a1[0] + lv * w2 * a2[0];
        vi[1] = L1 * w1 * a1[1] + lv * w2 * a2[1];
        contact_force(c, pi_, vi, q[0], v[0], f, obs);
        Q1 += L1 * (a1[0] * f[0] + a1[1] * f[1]);
        Q2 += lv * (a2[0] * f[0] + a2[1] * f[1]);
    }

    /* joint springs and dampers (eq. 4) and the hip, relative joints:
     * action on the distal link, reaction on the proximal one */
    double m_c7 = neck_k(p, q[2], v[2]) * q[2] + neck_c(p, q[2], v[2]) * v[2];
    double m_oc = neck_k(p, q[3], v[3]) * q[3] + neck_c(p, q[3], v[3]) * v[3];
    double m_hip = p->hip_k_Nm_rad * (q[1] - 0.5 * IG_PI_LOCAL) + p->hip_c_Nms_rad * v[1];
    Q1 += m_c7 - m_hip;
    Q2 += m_oc - m_c7;
    Q3 -= m_oc;

    double M11 = c->m11_0;
    double Q4 = 0.0, Q5 = 0.0;
    if (c->chest_site) {
        /* sternum p4 = l_cs u1 - x4 a1 and node p5 (eq. 12): their phi1
         * rows; the contact acts on the sternum. Chest (eq. 5): Voigt
         * (k_r, c_b) sternum-torso; Maxwell: sternum --c_ve-- node --k_ve--
         * torso. */
        double lcs = c->lcs;
        pi_[0] = lcs * c1 - x4 * a1[0];
        pi_[1] = lcs * s1 - x4 * a1[1];
        vi[0] = lcs * w1 * a1[0] - v[4] * a1[0] + x4 * w1 * c1;
        vi[1] = lcs * w1 * a1[1] - v[4] * a1[1] + x4 * w1 * s1;
        contact_force(c, pi_, vi, q[0], v[0], f, obs);
        double fa = a1[0] * f[0] + a1[1] * f[1];
        double fu = c1 * f[0] + s1 * f[1];
        M11 += c->m4 * x4 * x4 + c->m5 * x5 * x5;
        Q1 += -c->g * (c->m4 * x4 + c->m5 * x5) * s1 - 2.0 * w1 * (c->m4 * x4 * v[4] + c->m5 * x5 * v[5]) +
              lcs * fa + x4 * fu;
        double cb = (v[4] >= 0.0) ? p->chest_cb_compress_Ns_m : p->chest_cb_recover_Ns_m;
        double f_voigt = chest_kr_force(p, x4) + cb * v[4];
        double f_damp = p->chest_cve_Ns_m * (v[4] - v[5]);
        Q4 = c->m4 * (c->g * c1 + x4 * w1s) - fa - f_voigt - f_damp;
        Q5 = c->m5 * (c->g * c1 + x5 * w1s) + f_damp - p->chest_kve_N_m * x5;
        /* eliminate x4'' = Q4/m4 + l_cs phi1'' (and x5''): Schur complement */
        Q1 += lcs * (Q4 + Q5);
    }

    /* M phi'' = Q, M symmetric positive definite: closed-form 3x3 solve */
    double M12 = c->mA * ct2, M13 = c->mB * c31, M23 = c->mC * ct3;
    double M22 = c->m22, M33 = c->m33;
    double A00 = M22 * M33 - M23 * M23;
    double A01 = M13 * M23 - M12 * M33;
    double A02 = M12 * M23 - M13 * M22;
    double A11 = M11 * M33 - M13 * M13;
    double A12 = M12 * M13 - M11 * M23;
    double A22 = M11 * M22 - M12 * M12;
    double inv_det = 1.0 / (M11 * A00 + M12 * A01 + M13 * A02);
    double p1 = (A00 * Q1 + A01 * Q2 + A02 * Q3) * inv_det;
    double p2 = (A01 * Q1 + A11 * Q2 + A12 * Q3) * inv_det;
    double p3 = (A02 * Q1 + A12 * Q2 + A22 * Q3) * inv_det;

    double f_robot = robot_force(c, t, q[0], v[0]);
    dy[0] = v[0];
    dy[1] = v[1];
    dy[2] = v[2];
    dy[3] = v[3];
    dy[NQ + 0] = (f_robot - f[0]) * c->inv_m_r; /* eq. 9a: f_r,ex = -F_c along x */
    dy[NQ + 1] = p1;
    dy[NQ + 2] = p2 - p1;
    dy[NQ + 3] = p3 - p2;
    if (c->chest_site) {
        dy[4] = v[4];
        dy[5] = v[5];
        dy[NQ + 4] = Q4 * c->inv_m4 + c->lcs * p1;
        dy[NQ + 5] = Q5 * c->inv_m5 + c->lcs * p1;
    } else {
        /* Head and neck impacts do not load the chest: its two DOFs are
         * held at rest (their masses still ride on the torso); the coupling
         * through the torso's rotation is second order. */
        dy[4] = dy[5] = dy[NQ + 4] = dy[NQ + 5] = 0.0;
    }

    if (obs != NULL) {
        /* head COM acceleration: sum_k (d p3 / d phi_k) phi_k'' - sum_k l_k w_k^2 u_k */
        double l3 = c->l3;
        double ah[2];
        ah[0] = L1 * (p1 * a1[0] - w1s * c1) + L2 * (p2 * a2[0] - w2s * c2) + l3 * (p3 * a3[0] - w3s * c3);
        ah[1] = L1 * (p1 * a1[1] - w1s * s1) + L2 * (p2 * a2[1] - w2s * s2) + l3 * (p3 * a3[1] - w3s * s3);
        obs->head_acc[0] = ah[0];
        obs->head_acc[1] = ah[1];
        obs->chest_acc[0] = c->la * (p1 * a1[0] - w1s * c1);
        obs->chest_acc[1] = c->la * (p1 * a1[1] - w1s * s1);
        /* upper-neck load: force of the neck on the head at the O.C.
         * (Newton for the head: m a = F_oc + m g + F_contact) */
        double foc[2] = {c->m3 * ah[0], c->m3 * ah[1] + c->m3 * c->g};
        if (c->head_site) {
            foc[0] -= f[0];
            foc[1] -= f[1];
        }
        obs->neck_axial_N = foc[0] * c3 + foc[1] * s3;
        obs->neck_shear_N = foc[0] * a3[0] + foc[1] * a3[1];
        obs->neck_moment_Nm = m_oc;
    }
}

/* Largest value on [0, h] of the cubic Hermite interpolant of a signal
 * with values d0, d1 and rates r0 > 0 >= r1 at the ends (a maximum lies
 * inside): the peak between two samples, to O(h^4), where the samples
 * alone would miss up to O(h^2) of it. Never below max(d0, d1). */
static double hermite_peak(double d0, double r0, double d1, double r1, double h)
{
    /* p(s) = d0 + a s + b s^2 + c s^3 on s in [0, 1] */
    double a = h * r0;
    double b = 3.0 * (d1 - d0) - h * (2.0 * r0 + r1);
    double c = 2.0 * (d0 - d1) + h * (r0 + r1);
    double best = max_d(d0, d1);
    /* p'(s) = a + 2 b s + 3 c s^2 = 0; p'(0) > 0 >= p'(1): a root in (0, 1] */
    double disc = b * b - 3.0 * a * c;
    double sq = sqrt((disc > 0.0) ? disc : 0.0);
    double qq = -(b + ((b >= 0.0) ? sq : -sq));
    double roots[2] = {-1.0, -1.0};
    if (qq != 0.0) {
        roots[0] = a / qq;
        if (c != 0.0) {
            roots[1] = qq / (3.0 * c);
        }
    }
    for (int i = 0; i < 2; i++) {
        double x = roots[i];
        if ((x > 0.0) && (x < 1.0)) {
            best = max_d(best, d0 + x * (a + x * (b + x * c)));
        }
    }
    return best;
}

static void rk4_step(const sim_ctx *c, double t, double h, double y[NY], const double k1[NY])
{
    double k2[NY], k3[NY], k4[NY], tmp[NY];
    double hh = 0.5 * h;
    for (int i = 0; i < NY; i++) {
        tmp[i] = y[i] + hh * k1[i];
    }
    dynamics(c, t + hh, tmp, k2, NULL);
    for (int i = 0; i < NY; i++) {
        tmp[i] = y[i] + hh * k2[i];
    }
    dynamics(c, t + hh, tmp, k3, NULL);
    for (int i = 0; i < NY; i++) {
        tmp[i] = y[i] + h * k3[i];
    }
    dynamics(c, t + h, tmp, k4, NULL);
    double h6 = h / 6.0;
    for (int i = 0; i < NY; i++) {
        y[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

static double norm2(const double v[2])
{
    return sqrt(v[0] * v[0] + v[1] * v[1]);
}

static ig_status check_inputs(const ig_collision_params *p, ig_region site, double mass_kg, double speed_m_s,
                              ig_contact_case contact)
{
    if (((unsigned)site >= (unsigned)IG_REGION_COUNT) || ((unsigned)contact >= (unsigned)IG_CONTACT_COUNT)) {
        return IG_E_ARG;
    }
    if (!isfinite(mass_kg) || !isfinite(speed_m_s)) {
        return IG_E_NONFINITE;
    }
    if ((mass_kg < IG_COLLISION_MASS_MIN_KG) || (mass_kg > IG_COLLISION_MASS_MAX_KG) || (speed_m_s < 0.0) ||
        (speed_m_s > IG_COLLISION_SPEED_MAX_M_S)) {
        return IG_E_RANGE;
    }
    return ig_collision_params_validate(p);
}

/* Everything of a run that does not depend on the speed. */
static void ctx_init(sim_ctx *c, const ig_collision_params *p, ig_region site, double mass_kg, ig_contact_case contact)
{
    memset(c, 0, sizeof *c);
    c->p = p;
    c->site = site;
    c->clamped = (contact == IG_CONTACT_CLAMPED);
    c->chest_site = (site == IG_REGION_CHEST);
    c->head_site = (site == IG_REGION_FRONTAL) || (site == IG_REGION_NASAL);
    c->m_r = mass_kg;
    c->inv_m_r = 1.0 / mass_kg;
    double w = p->drive_bandwidth_rad_s;
    c->kp = mass_kg * w * w;
    c->kd = 2.0 * p->drive_damping_ratio * mass_kg * w;
    c->x_end = X_TOUCH_M + p->approach_distance_m;
    c->t_stop = HUGE_VAL;
    c->brake_N = mass_kg * p->brake_decel_m_s2;
    const ig_collision_site *s = &p->site[site];
    c->k_c = s->stiffness_N_m;
    c->radius_sum = s->radius_sum_m;
    c->lever = s->lever_m;
    c->g = p->gravity_m_s2;
    c->L1 = p->torso_length_m;
    c->L2 = p->neck_length_m;
    c->l3 = p->head_com_m;
    c->lcs = p->site[IG_REGION_CHEST].lever_m;
    c->la = p->chest_accel_lever_m;
    c->m3 = p->head_mass_kg;
    c->m4 = p->sternum_mass_kg;
    c->m5 = p->node_mass_kg;
    c->inv_m4 = 1.0 / c->m4;
    c->inv_m5 = 1.0 / c->m5;
    double m2 = p->neck_mass_kg, m3 = p->head_mass_kg, l2 = p->neck_com_m;
    double L1 = c->L1, L2 = c->L2, l3 = c->l3, lcs = c->lcs;
    /* kinetic energy of torso (rigid about H), neck and head (COM point +
     * rotational inertia), sternum and node (points on the torso normal) */
    c->m11_0 = p->torso_inertia_hip_kgm2 + (m2 + m3) * L1 * L1;
    if (!c->chest_site) {
        c->m11_0 += (c->m4 + c->m5) * lcs * lcs;
    }
    c->mA = (m2 * l2 + m3 * L2) * L1;
    c->mB = m3 * l3 * L1;
    c->mC = m3 * L2 * l3;
    c->m22 = p->neck_inertia_kgm2 + m2 * l2 * l2 + m3 * L2 * L2;
    c->m33 = p->head_inertia_kgm2 + m3 * l3 * l3;
    c->g1 = c->g * (p->torso_mass_kg * p->torso_com_m + (m2 + m3) * L1 + (c->m4 + c->m5) * lcs);
    c->g2 = c->g * (m2 * l2 + m3 * L2);
    c->g3 = c->g * m3 * l3;

    /* contact point at the initial posture (upright, at rest) and the robot
     * sphere centre */
    double pi0[2] = {0.0, 0.0};
    switch (site) {
    case IG_REGION_FRONTAL:
    case IG_REGION_NASAL:
        pi0[1] = L1 + L2 + s->lever_m;
        break;
    case IG_REGION_LARYNX:
        pi0[1] = L1 + s->lever_m;
        break;
    default:
        pi0[1] = s->lever_m;
        break;
    }
    double tilt = s->normal_tilt_deg * IG_PI_LOCAL / 180.0;
    c->pe0[0] = pi0[0] - s->radius_sum_m * cos(tilt);
    c->pe0[1] = pi0[1] + s->radius_sum_m * sin(tilt);
    c->pi0[0] = pi0[0];
    c->pi0[1] = pi0[1];
    c->n0[0] = cos(tilt);
    c->n0[1] = -sin(tilt);
}

/* Inverse of the chain's 3x3 mass matrix at the initial posture (upright:
 * all cos(phi_i - phi_j) = 1, sternum and node at rest). */
static void chain_inverse_mass_upright(const sim_ctx *c, double Mi[3][3])
{
    double M[3][3] = {{c->m11_0, c->mA, c->mB}, {c->mA, c->m22, c->mC}, {c->mB, c->mC, c->m33}};
    double A00 = M[1][1] * M[2][2] - M[1][2] * M[1][2];
    double A01 = M[0][2] * M[1][2] - M[0][1] * M[2][2];
    double A02 = M[0][1] * M[1][2] - M[0][2] * M[1][1];
    double A11 = M[0][0] * M[2][2] - M[0][2] * M[0][2];
    double A12 = M[0][1] * M[0][2] - M[0][0] * M[1][2];
    double A22 = M[0][0] * M[1][1] - M[0][1] * M[0][1];
    double id = 1.0 / (M[0][0] * A00 + M[0][1] * A01 + M[0][2] * A02);
    Mi[0][0] = A00 * id;
    Mi[0][1] = Mi[1][0] = A01 * id;
    Mi[0][2] = Mi[2][0] = A02 * id;
    Mi[1][1] = A11 * id;
    Mi[1][2] = Mi[2][1] = A12 * id;
    Mi[2][2] = A22 * id;
}

/* The run's step (see STEP_OMEGA_H above). */
static double run_step(const sim_ctx *c)
{
    const ig_collision_params *p = c->p;
    double w2_u = 0.0;       /* bound on omega^2 of the lightly damped oscillators */
    double w2_d = 0.0;       /* bound on omega^2 of the chest's heavily damped ones */
    double rate_max = 0.0;   /* largest c / m of a first-order element */
    if (!c->clamped) {
        double Mi[3][3];
        chain_inverse_mass_upright(c, Mi);
        /* joint springs (the stiffer neck value) in phi coordinates:
         * K = T^-T diag(k_hip, k_c7, k_oc) T^-1; trace(M^-1 K) >= max eig */
        double kn = fmax(p->neck_k_flexion_Nm_rad, p->neck_k_extension_Nm_rad);
        double kh = p->hip_k_Nm_rad;
        double K[3][3] = {{kh + kn, -kn, 0.0}, {-kn, 2.0 * kn, -kn}, {0.0, -kn, kn}};
        double cn = fmax(p->neck_c_flexion_Nms_rad, p->neck_c_extension_Nms_rad);
        double ch = p->hip_c_Nms_rad;
        double C[3][3] = {{ch + cn, -cn, 0.0}, {-cn, 2.0 * cn, -cn}, {0.0, -cn, cn}};
        double trk = 0.0, trc = 0.0;
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                trk += Mi[i][j] * K[j][i];
                trc += Mi[i][j] * C[j][i];
            }
        }
        w2_u += trk;
        rate_max = fmax(rate_max, trc);
        if (!c->chest_site) {
            /* contact on the head or neck: the body's inverse effective
             * mass along the normal, n' J M^-1 J' n, with the site Jacobian
             * at the upright posture (d p / d phi_k = l_k a_k, a_k = (-1, 0)) */
            double J[3] = {-c->L1 * c->n0[0], -(c->head_site ? c->L2 : c->lever) * c->n0[0],
                           c->head_site ? -c->lever * c->n0[0] : 0.0};
            double inv_m_body = 0.0;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    inv_m_body += J[i] * Mi[i][j] * J[j];
                }
            }
            w2_u += c->k_c * (c->inv_m_r + inv_m_body);
        }
    } else {
        rate_max = fmax(rate_max, p->brake_decel_m_s2 / BRAKE_V_EPS_M_S);
        if (!c->chest_site) {
            w2_u += c->k_c * c->inv_m_r; /* body fixed */
        }
    }
    if (c->chest_site) {
        /* the sternum (its coupling to the torso only adds inertia) between
         * the contact, k_r and the Maxwell node, all heavily damped by c_b
         * and c_ve (damping ratio > 0.7) */
        w2_d += c->k_c * c->inv_m4 + p->chest_kr_high_N_m * c->inv_m4 + p->chest_kve_N_m * c->inv_m5;
        /* the robot's side of the contact has no damper: a light robot
         * bounces off the sternum as off an undamped spring */
        w2_u += c->k_c * c->inv_m_r;
        rate_max = fmax(rate_max, fmax(p->chest_cb_compress_Ns_m, p->chest_cb_recover_Ns_m) * c->inv_m4);
        rate_max = fmax(rate_max, p->chest_cve_Ns_m * c->inv_m5);
    }
    double h = p->step_s;
    if (w2_u > 0.0) {
        h = fmin(h, STEP_OMEGA_H / sqrt(w2_u));
    }
    if (w2_d > 0.0) {
        h = fmin(h, STEP_OMEGA_DAMPED_H / sqrt(w2_d));
    }
    if (rate_max > 0.0) {
        h = fmin(h, STEP_RATE_H / rate_max);
    }
    double k = ceil(STEP_WINDOW_S / h - 1e-9);
    return STEP_WINDOW_S / fmax(k, 1.0);
}

ig_status ig_collision_step_s(const ig_collision_params *p_in, ig_region site, double mass_kg,
                              ig_contact_case contact, double *step_s)
{
    ig_collision_params pd;
    const ig_collision_params *p = p_in;
    if (p == NULL) {
        ig_collision_params_default(&pd);
        p = &pd;
    }
    if (step_s == NULL) {
        return IG_E_ARG;
    }
    ig_status st = check_inputs(p, site, mass_kg, 0.0, contact);
    if (st != IG_OK) {
        return st;
    }
    sim_ctx c;
    ctx_init(&c, p, site, mass_kg, contact);
    *step_s = run_step(&c);
    return IG_OK;
}

/* Running maxima of the reported indices over the evaluation window. */
typedef struct {
    double force_N, neck_comp_N, neck_ten_N, shear_N, flexion_Nm, extension_Nm;
    double defl_m, head_g, chest_g, vc_m_s;
} peaks;

#define N_GROWTH 9 /* indices watched for growth (the end of a run) */

static void peaks_as_array(const peaks *pk, double v[N_GROWTH])
{
    v[0] = pk->force_N;
    v[1] = pk->neck_comp_N;
    v[2] = pk->neck_ten_N;
    v[3] = pk->shear_N;
    v[4] = pk->flexion_Nm;
    v[5] = pk->extension_Nm;
    v[6] = pk->defl_m;
    v[7] = pk->head_g;
    v[8] = pk->chest_g;
}

/* Folds one evaluation (state y, its observables) into the maxima. */
static void peaks_add(peaks *pk, bool clamped, const double y[NY], const observables *ob)
{
    pk->force_N = max_d(pk->force_N, ob->force_N);
    if (!clamped) {
        pk->neck_comp_N = max_d(pk->neck_comp_N, ob->neck_axial_N);
        pk->neck_ten_N = max_d(pk->neck_ten_N, -ob->neck_axial_N);
        pk->shear_N = max_d(pk->shear_N, fabs(ob->neck_shear_N));
        pk->flexion_Nm = max_d(pk->flexion_Nm, ob->neck_moment_Nm);
        pk->extension_Nm = max_d(pk->extension_Nm, -ob->neck_moment_Nm);
        pk->head_g = max_d(pk->head_g, norm2(ob->head_acc) / G0);
        pk->chest_g = max_d(pk->chest_g, norm2(ob->chest_acc) / G0);
    }
    double defl = y[4];
    double defl_rate = y[NQ + 4];
    pk->defl_m = max_d(pk->defl_m, defl);
    if ((defl > 0.0) && (defl_rate > 0.0)) {
        pk->vc_m_s = max_d(pk->vc_m_s, IG_VC_SCALE_HYBRID3 * defl_rate * defl / IG_VC_DEPTH_HYBRID3_M);
    }
}

/* Advances y from t0 to t1 (one step or part of one); if the clamped
 * case's stop falls inside, the step is split there: drive up to it, brake
 * from it (the sample grid stays fixed). k1 = dynamics at (t0, y). */
static void advance(sim_ctx *c, double t0, double t1, double y[NY], const double k1[NY])
{
    if (!c->braking && (c->t_stop < t1)) {
        double k1b[NY];
        if (c->t_stop > t0) {
            rk4_step(c, t0, c->t_stop - t0, y, k1);
            c->braking = true;
            dynamics(c, c->t_stop, y, k1b, NULL);
            rk4_step(c, c->t_stop, t1 - c->t_stop, y, k1b);
        } else {
            c->braking = true;
            dynamics(c, t0, y, k1b, NULL);
            rk4_step(c, t0, t1 - t0, y, k1b);
        }
        return;
    }
    rk4_step(c, t0, t1 - t0, y, k1);
}

/* The state and observables at tau in (t_prev, t_prev + h], integrated
 * from the last sample (state y_prev, braking state braking_prev): where
 * the evaluation window ends between two samples. */
static void evaluate_at(sim_ctx *c, double t_prev, const double y_prev[NY], bool braking_prev, double tau,
                        double y_tau[NY], observables *ob)
{
    bool braking_now = c->braking;
    double k[NY];
    memcpy(y_tau, y_prev, (size_t)NY * sizeof y_tau[0]);
    c->braking = braking_prev;
    dynamics(c, t_prev, y_tau, k, NULL);
    if (tau > t_prev) {
        advance(c, t_prev, tau, y_tau, k);
    }
    dynamics(c, tau, y_tau, k, ob);
    c->braking = braking_now;
}

ig_status ig_collision_simulate(const ig_collision_params *p_in, ig_region site, double mass_kg, double speed_m_s,
                                ig_contact_case contact, ig_injury_indices *out, ig_collision_trace *trace)
{
    ig_collision_params pd;
    const ig_collision_params *p = p_in;
    if (p == NULL) {
        ig_collision_params_default(&pd);
        p = &pd;
    }
    if (out == NULL) {
        return IG_E_ARG;
    }
    ig_status st = check_inputs(p, site, mass_kg, speed_m_s, contact);
    if (st != IG_OK) {
        return st;
    }
    sim_ctx c;
    ctx_init(&c, p, site, mass_kg, contact);
    c.v_cmd = speed_m_s;

    /* Initial state: upright, at rest (static equilibrium: every COM on its
     * vertical axis), robot touching at the commanded speed. The 0.45 m
     * approach from -0.75 m is not integrated: the tracking PD holds the
     * robot exactly on its reference there, so it arrives at -0.30 m with
     * the commanded speed and zero drive force. */
    double y[NY];
    memset(y, 0, sizeof y);
    y[0] = X_TOUCH_M;
    y[1] = 0.5 * IG_PI_LOCAL;
    y[NQ] = speed_m_s;

    double h = run_step(&c);
    size_t n_steps_max = (size_t)ceil(p->max_duration_s / h);
    size_t n_samp_max = n_steps_max + 2u;

    /* the criteria's samples: |a_head|, |a_chest| in g, one per step */
    double *head_a = malloc(2u * n_samp_max * sizeof *head_a);
    if (head_a == NULL) {
        return IG_E_IO;
    }
    double *chest_a = head_a + n_samp_max;
    size_t ns = 0;

    peaks pk;
    memset(&pk, 0, sizeof pk);
    pk.neck_comp_N = -HUGE_VAL;
    double ref_peaks[N_GROWTH] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double t_last_growth = 0.0;
    double contact_duration_s = 0.0;
    double t_window_end = HUGE_VAL; /* separation + 3 settle times */
    bool touching = true, separated = false;
    double t = 0.0, t_prev = 0.0;
    double y_prev[NY];
    bool braking_prev = false;
    double k1[NY];
    observables ob, ob_prev;
    memset(&ob_prev, 0, sizeof ob_prev);
    size_t step = 0;
    if (trace != NULL) {
        trace->count = 0;
        trace->truncated = false;
    }
    unsigned tr_every = (trace != NULL && trace->sample_every > 0u) ? trace->sample_every : 1u;
    for (;;) {
        dynamics(&c, t, y, k1, &ob);
        bool in_contact = ob.force_N > 0.0;
        /* The window ends between the last sample and this one, at the
         * robot's next touch or at t_window_end: the indices get the state
         * there (integrated from the last sample), not this sample's (which
         * belongs to the next impact, or lies past the window). */
        if ((step > 0u) && ((!touching && in_contact) || (t > t_window_end))) {
            double tau = t_window_end;
            if (!touching && in_contact) {
                /* penetration crosses 0: linear interpolation (O(h^2)) */
                double tc = t_prev + h * (-ob_prev.delta_m) / (ob.delta_m - ob_prev.delta_m);
                tau = (tc < tau) ? tc : tau;
            }
            double y_tau[NY];
            observables ob_tau;
            evaluate_at(&c, t_prev, y_prev, braking_prev, tau, y_tau, &ob_tau);
            ob_tau.force_N = 0.0; /* at (or before) the touch */
            peaks_add(&pk, c.clamped, y_tau, &ob_tau);
            break;
        }
        peaks_add(&pk, c.clamped, y, &ob);
        /* a maximum between this sample and the last: its Hermite peak
         * (penetration and sternum deflection are positions: their rates
         * are known at both samples) */
        if ((step > 0u) && (ob_prev.delta_rate_m_s > 0.0) && (ob.delta_rate_m_s <= 0.0)) {
            double d = hermite_peak(ob_prev.delta_m, ob_prev.delta_rate_m_s, ob.delta_m, ob.delta_rate_m_s, h);
            pk.force_N = max_d(pk.force_N, c.k_c * d);
        }
        if ((step > 0u) && (y_prev[NQ + 4] > 0.0) && (y[NQ + 4] <= 0.0)) {
            pk.defl_m = max_d(pk.defl_m, hermite_peak(y_prev[4], y_prev[NQ + 4], y[4], y[NQ + 4], h));
        }
        double ha = c.clamped ? 0.0 : norm2(ob.head_acc) / G0;
        double ca = c.clamped ? 0.0 : norm2(ob.chest_acc) / G0;
        head_a[ns] = ha;
        chest_a[ns] = ca;
        ns++;
        if ((trace != NULL) && ((step % tr_every) == 0u)) {
            if (trace->count < trace->capacity) {
                ig_collision_sample *sm = &trace->samples[trace->count++];
                sm->t_s = t;
                sm->robot_pos_m = y[0];
                sm->robot_vel_m_s = y[NQ];
                sm->force_N = ob.force_N;
                sm->head_acc_g = ha;
                sm->chest_acc_g = ca;
                sm->chest_deflection_mm = y[4] * 1e3;
                sm->neck_axial_N = c.clamped ? 0.0 : ob.neck_axial_N;
                sm->neck_shear_N = c.clamped ? 0.0 : ob.neck_shear_N;
                sm->neck_moment_Nm = c.clamped ? 0.0 : ob.neck_moment_Nm;
            } else {
                trace->truncated = true;
            }
        }
        /* growth of any index by more than 1 % over its value at the last
         * growth (slow drift of a decayed response does not count) */
        double now[N_GROWTH];
        peaks_as_array(&pk, now);
        bool grew = false;
        for (int i = 0; i < N_GROWTH; i++) {
            if (now[i] > ref_peaks[i] + 1e-2 * fabs(ref_peaks[i]) + 1e-9) {
                grew = true;
            }
        }
        if (grew) {
            memcpy(ref_peaks, now, sizeof ref_peaks);
            t_last_growth = t;
        }
        /* contact bookkeeping */
        if (touching && !in_contact && (t > 0.0)) {
            touching = false;
            separated = true;
            /* separation between the samples: linear interpolation */
            double den = ob_prev.delta_m - ob.delta_m;
            contact_duration_s = (den > 0.0) ? (t_prev + h * ob_prev.delta_m / den) : t;
            /* The free response belongs to the primary impact for at most
             * 3 settle times after separation; later growth is the whole
             * body's slow sway on its hip, not the impact. */
            t_window_end = contact_duration_s + 3.0 * p->settle_time_s;
            /* the loads peak where the contact force vanishes (a kink in
             * every signal): the state there, not only the samples around */
            double y_tau[NY];
            observables ob_tau;
            evaluate_at(&c, t_prev, y_prev, braking_prev, contact_duration_s, y_tau, &ob_tau);
            ob_tau.force_N = 0.0;
            peaks_add(&pk, c.clamped, y_tau, &ob_tau);
        }
        if (c.clamped && !isfinite(c.t_stop) && (ob.force_N > p->detect_force_N)) {
            /* the threshold crossing, linearly interpolated between samples
             * (previous force <= threshold < force), plus the delay */
            double t_cross = t;
            if (step > 0u) {
                t_cross = t - h * (ob.force_N - p->detect_force_N) / (ob.force_N - ob_prev.force_N);
            }
            c.t_stop = t_cross + p->detect_delay_s;
        }
        /* End of the run: the contact is over (or, clamped, the robot is
         * held at rest by its brake) and no reported index has grown for
         * settle_time_s: the response has decayed below its peaks. */
        bool at_rest = c.clamped && c.braking && (fabs(y[NQ]) <= BRAKE_V_EPS_M_S);
        if ((separated || at_rest) && ((t - t_last_growth) >= p->settle_time_s)) {
            break;
        }
        if ((step >= n_steps_max) || ((ns + 1u) >= n_samp_max)) {
            break;
        }
        memcpy(y_prev, y, sizeof y);
        ob_prev = ob;
        braking_prev = c.braking;
        t_prev = t;
        double t_next = (double)(step + 1u) * h;
        advance(&c, t, t_next, y, k1);
        step++;
        t = t_next;
    }

    ig_injury_indices r;
    memset(&r, 0, sizeof r);
    r.peak_force_N = pk.force_N;
    r.contact_duration_s = touching ? t : contact_duration_s; /* still touching at the end (clamped: braked) */
    r.neck_compression_N = c.clamped ? 0.0 : max_d(pk.neck_comp_N, 0.0);
    r.neck_tension_N = c.clamped ? 0.0 : pk.neck_ten_N;
    r.neck_shear_N = pk.shear_N;
    r.neck_flexion_Nm = pk.flexion_Nm;
    r.neck_extension_Nm = pk.extension_Nm;
    r.neck_moment_Nm = max_d(pk.flexion_Nm, pk.extension_Nm);
    r.chest_deflection_mm = (site == IG_REGION_CHEST) ? pk.defl_m * 1e3 : 0.0;
    r.vc_m_s = (site == IG_REGION_CHEST) ? pk.vc_m_s : 0.0;
    ig_status s1 = IG_OK, s2 = IG_OK, s3 = IG_OK, s4 = IG_OK;
    if (!c.clamped && (ns > 1u)) {
        s1 = ig_injury_hic(head_a, ns, h, 0.036, &r.hic36, NULL, NULL);
        s2 = ig_injury_a3ms(head_a, ns, h, STEP_WINDOW_S, &r.a3ms_head_g);
        s3 = ig_injury_peak(head_a, ns, &r.a_max_head_g);
        r.a_max_head_g = max_d(r.a_max_head_g, pk.head_g); /* with the window's end point */
        if (site == IG_REGION_CHEST) {
            s4 = ig_injury_a3ms(chest_a, ns, h, STEP_WINDOW_S, &r.a3ms_chest_g);
        }
    }
    free(head_a);
    if ((s1 != IG_OK) || (s2 != IG_OK) || (s3 != IG_OK) || (s4 != IG_OK)) {
        return IG_E_IO;
    }
    *out = r;
    return IG_OK;
}

ig_status ig_collision_max_safe_speed(const ig_collision_params *p, ig_region site, ig_contact_case c,
                                      double mass_kg, double force_limit_N, double deflection_limit_mm,
                                      double *v_max_m_s)
{
    if (v_max_m_s == NULL) {
        return IG_E_ARG;
    }
    if (!isfinite(force_limit_N) || !isfinite(deflection_limit_mm)) {
        return IG_E_NONFINITE;
    }
    if ((force_limit_N <= 0.0) && (deflection_limit_mm <= 0.0)) {
        return IG_E_RANGE;
    }
    ig_injury_indices r;
    ig_status st = ig_collision_simulate(p, site, mass_kg, IG_COLLISION_SPEED_MAX_M_S, c, &r, NULL);
    if (st != IG_OK) {
        return st;
    }
    bool use_defl = (deflection_limit_mm > 0.0) && (site == IG_REGION_CHEST);
#define IG_SAFE(res)                                                                 \
    ((((force_limit_N <= 0.0) || ((res).peak_force_N <= force_limit_N))) &&          \
     (!use_defl || ((res).chest_deflection_mm <= deflection_limit_mm)))
    if (IG_SAFE(r)) {
        *v_max_m_s = IG_COLLISION_SPEED_MAX_M_S;
        return IG_OK;
    }
    double lo = 0.0, hi = IG_COLLISION_SPEED_MAX_M_S;
    /* 10 m/s / 2^17 < 1e-4 m/s; the index is monotone in speed */
    for (int it = 0; it < 17; it++) {
        double mid = 0.5 * (lo + hi);
        st = ig_collision_simulate(p, site, mass_kg, mid, c, &r, NULL);
        if (st != IG_OK) {
            return st;
        }
        if (IG_SAFE(r)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
#undef IG_SAFE
    *v_max_m_s = lo;
    return IG_OK;
}
