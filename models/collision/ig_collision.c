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
 * The robot is decoupled in the mass matrix (eq. 6); the human's 5x5 mass
 * matrix comes from the kinetic energy of the bodies (Lagrange, eq. 6):
 *   M = I_H e1 e1' + sum_points m J'J + sum_bodies I w'w,
 * and the velocity-product terms from the point accelerations' J-dot*q-dot. */
#include "models/collision/ig_collision.h"

#include "models/collision/ig_injury.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NQ 6
#define NH 5
#define G0 9.80665 /* g for "multiples of g" (the paper's 9.8 rounds this) */
#define SAMPLE_DT_S 1e-4 /* the injury criteria run on 10 kHz samples (SAE J211 class rates) */
#define X_TOUCH_M (-0.30) /* paper Sec. 4.1 */
#define IG_PI_LOCAL 3.14159265358979323846
#define BRAKE_V_EPS_M_S 1e-3 /* Coulomb brake regularised below 1 mm/s (deterministic, no event logic) */

typedef struct {
    const ig_collision_params *p;
    ig_region site;
    bool clamped;
    double m_r;         /* reflected robot mass */
    double v_cmd;       /* commanded speed */
    double kp, kd;      /* drive gains */
    double pe0[2];      /* robot sphere centre at first touch */
    double n0[2];       /* contact normal at first touch (robot -> body) */
    double pi0[2];      /* body contact point at the initial posture */
    double t_stop;      /* clamped: drive off, brake on from here (inf until detected) */
} sim_ctx;

/* What one evaluation of the dynamics yields besides the derivative. */
typedef struct {
    double force_N;        /* contact force magnitude */
    double head_acc[2];
    double chest_acc[2];
    double neck_axial_N;   /* > 0 compression */
    double neck_shear_N;
    double neck_moment_Nm; /* > 0 flexion */
    double drive_N;
} observables;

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

static void rot90(const double v[2], double out[2])
{
    out[0] = -v[1];
    out[1] = v[0];
}

/* Adds m J'J (J: 2 x NH) into M and m J'(f/m - b) into Q. */
static void add_point(double M[NH][NH], double Q[NH], double m, double J[2][NH], const double b[2],
                      const double f[2])
{
    for (int i = 0; i < NH; i++) {
        double ji0 = J[0][i];
        double ji1 = J[1][i];
        if ((ji0 == 0.0) && (ji1 == 0.0)) {
            continue;
        }
        Q[i] += ji0 * (f[0] - m * b[0]) + ji1 * (f[1] - m * b[1]);
        for (int j = 0; j < NH; j++) {
            M[i][j] += m * (ji0 * J[0][j] + ji1 * J[1][j]);
        }
    }
}

/* Solves M x = Q in place (Q -> x) for the unlocked DOFs by Cholesky;
 * locked DOFs get 0. M is symmetric positive definite for valid params. */
static void solve_spd(double M[NH][NH], double Q[NH], const bool lock[NH])
{
    int idx[NH];
    int n = 0;
    for (int i = 0; i < NH; i++) {
        if (!lock[i]) {
            idx[n++] = i;
        }
    }
    double L[NH][NH];
    for (int a = 0; a < n; a++) {
        for (int b = 0; b <= a; b++) {
            double s = M[idx[a]][idx[b]];
            for (int k = 0; k < b; k++) {
                s -= L[a][k] * L[b][k];
            }
            if (a == b) {
                L[a][a] = sqrt(fmax(s, 1e-300));
            } else {
                L[a][b] = s / L[b][b];
            }
        }
    }
    double y[NH];
    for (int a = 0; a < n; a++) {
        double s = Q[idx[a]];
        for (int k = 0; k < a; k++) {
            s -= L[a][k] * y[k];
        }
        y[a] = s / L[a][a];
    }
    for (int a = n - 1; a >= 0; a--) {
        double s = y[a];
        for (int k = a + 1; k < n; k++) {
            s -= L[k][a] * y[k];
        }
        y[a] = s / L[a][a];
    }
    for (int i = 0; i < NH; i++) {
        Q[i] = 0.0;
    }
    for (int a = 0; a < n; a++) {
        Q[idx[a]] = y[a];
    }
}

/* The dynamics: y = (q, qdot) at time t -> dy; obs filled if non-NULL. */
static double robot_force(const sim_ctx *c, double t, const double *q, const double *v, double *f_drive_out);

/* Constrained human (Sec. 4.1: theta_h1 = 90 deg, theta_h2 = theta_h3 = 0):
 * only the robot, the sternum and the Maxwell node move, along x. Same
 * equations as dynamics() with the torso fixed, without the rotating
 * kinematics. */
static void dynamics_clamped(const sim_ctx *c, double t, const double y[2 * NQ], double dy[2 * NQ],
                             observables *obs)
{
    const ig_collision_params *p = c->p;
    const double *q = y;
    const double *v = y + NQ;
    const ig_collision_site *st = &p->site[c->site];
    double pi_[2] = {c->pi0[0], c->pi0[1]};
    if (c->site == IG_REGION_CHEST) {
        pi_[0] += q[4]; /* the sternum, -x4 a1 with a1 = (-1, 0) */
    }
    double pe[2] = {c->pe0[0] + (q[0] - X_TOUCH_M), c->pe0[1]};
    double dvec[2] = {pi_[0] - pe[0], pi_[1] - pe[1]};
    double dist = sqrt(dvec[0] * dvec[0] + dvec[1] * dvec[1]);
    double delta = st->radius_sum_m - dist;
    double nx = (dist > 0.0) ? dvec[0] / dist : c->n0[0];
    double ny = (dist > 0.0) ? dvec[1] / dist : c->n0[1];
    if ((dvec[0] * c->n0[0] + dvec[1] * c->n0[1]) < 0.0) {
        delta = st->radius_sum_m + dist; /* see dynamics(): monotone past the centre */
        nx = c->n0[0];
        ny = c->n0[1];
    }
    double fc = (delta > 0.0) ? st->stiffness_N_m * delta : 0.0;
    double fx = fc * nx;
    double cb = (v[4] >= 0.0) ? p->chest_cb_compress_Ns_m : p->chest_cb_recover_Ns_m;
    double f_voigt = chest_kr_force(p, q[4]) + cb * v[4];
    double f_damp = p->chest_cve_Ns_m * (v[4] - v[5]);
    double f_st = -f_voigt - f_damp + ((c->site == IG_REGION_CHEST) ? fx : 0.0);
    double f_drive = 0.0;
    double f_robot = robot_force(c, t, q, v, &f_drive);
    for (int i = 0; i < NQ; i++) {
        dy[i] = (i >= 1 && i <= 3) ? 0.0 : v[i];
        dy[NQ + i] = 0.0;
    }
    dy[NQ + 0] = (f_robot - fx) / c->m_r;
    dy[NQ + 4] = f_st / p->sternum_mass_kg;
    dy[NQ + 5] = (f_damp - p->chest_kve_N_m * q[5]) / p->node_mass_kg;
    (void)ny;
    if (obs != NULL) {
        memset(obs, 0, sizeof *obs);
        obs->force_N = fc;
        obs->drive_N = f_robot;
        (void)f_drive;
    }
}

/* Drive (PD on the reference toward the target, eq. 10) until the stop,
 * then the category-0 brake (Coulomb, regularised below 1 mm/s). */
static double robot_force(const sim_ctx *c, double t, const double *q, const double *v, double *f_drive_out)
{
    const ig_collision_params *p = c->p;
    double x_end = X_TOUCH_M + p->approach_distance_m;
    double x_ref = X_TOUCH_M + c->v_cmd * t;
    double v_ref = c->v_cmd;
    if (x_ref >= x_end) {
        x_ref = x_end;
        v_ref = 0.0;
    }
    double f_drive = 0.0;
    double f_brake = 0.0;
    if (t < c->t_stop) {
        f_drive = c->kp * (x_ref - q[0]) + c->kd * (v_ref - v[0]);
        if (p->drive_force_max_N > 0.0) {
            f_drive = fmax(-p->drive_force_max_N, fmin(p->drive_force_max_N, f_drive));
        }
    } else {
        double fb = c->m_r * p->brake_decel_m_s2;
        double sat = fmax(-1.0, fmin(1.0, v[0] / BRAKE_V_EPS_M_S));
        f_brake = -fb * sat;
    }
    *f_drive_out = f_drive;
    return f_drive + f_brake;
}

static void dynamics(const sim_ctx *c, double t, const double y[2 * NQ], double dy[2 * NQ], observables *obs)
{
    if (c->clamped) {
        dynamics_clamped(c, t, y, dy, obs);
        return;
    }
    const ig_collision_params *p = c->p;
    const double *q = y;
    const double *v = y + NQ;
    double g = p->gravity_m_s2;

    double s1 = sin(q[1]), c1 = cos(q[1]);
    double ph2 = q[1] + q[2], ph3 = ph2 + q[3];
    double s2 = sin(ph2), c2 = cos(ph2), s3 = sin(ph3), c3 = cos(ph3);
    double w1 = v[1], w2 = v[1] + v[2], w3 = w2 + v[3];
    double u1[2] = {c1, s1}, a1[2] = {-s1, c1};
    double u2[2] = {c2, s2}, a2[2] = {-s2, c2};
    double u3[2] = {c3, s3}, a3[2] = {-s3, c3};

    double L1 = p->torso_length_m, L2 = p->neck_length_m;
    double c7[2] = {L1 * c1, L1 * s1};
    double oc[2] = {c7[0] + L2 * c2, c7[1] + L2 * s2};
    double com2[2] = {c7[0] + p->neck_com_m * c2, c7[1] + p->neck_com_m * s2};
    double com3[2] = {oc[0] + p->head_com_m * c3, oc[1] + p->head_com_m * s3};
    double lcs = p->site[IG_REGION_CHEST].lever_m;
    double p4[2] = {lcs * c1 - q[4] * a1[0], lcs * s1 - q[4] * a1[1]};
    double p5[2] = {lcs * c1 - q[5] * a1[0], lcs * s1 - q[5] * a1[1]};

    double M[NH][NH];
    double Q[NH];
    memset(M, 0, sizeof M);
    memset(Q, 0, sizeof Q);

    /* torso: rigid body about the fixed H-point, gravity at its COM */
    M[0][0] += p->torso_inertia_hip_kgm2;
    Q[0] += -p->torso_mass_kg * g * p->torso_com_m * c1;
    /* rotational inertia of neck and head about their COMs (w = sum of rates) */
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            M[i][j] += p->neck_inertia_kgm2;
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            M[i][j] += p->head_inertia_kgm2;
        }
    }
    /* Jacobians of the point masses (columns th1, th2, th3, x4, x5):
     * d p / d th_j = rot90(p - joint_j) for the joints proximal to p. */
    double J2[2][NH], J3[2][NH], J4[2][NH], J5[2][NH], r[2];
    memset(J2, 0, sizeof J2);
    memset(J3, 0, sizeof J3);
    memset(J4, 0, sizeof J4);
    memset(J5, 0, sizeof J5);
    rot90(com2, r);
    J2[0][0] = r[0];
    J2[1][0] = r[1];
    J2[0][1] = -p->neck_com_m * s2;
    J2[1][1] = p->neck_com_m * c2;
    rot90(com3, r);
    J3[0][0] = r[0];
    J3[1][0] = r[1];
    double d2[2] = {com3[0] - c7[0], com3[1] - c7[1]};
    J3[0][1] = -d2[1];
    J3[1][1] = d2[0];
    J3[0][2] = -p->head_com_m * s3;
    J3[1][2] = p->head_com_m * c3;
    rot90(p4, r);
    J4[0][0] = r[0];
    J4[1][0] = r[1];
    J4[0][3] = -a1[0];
    J4[1][3] = -a1[1];
    rot90(p5, r);
    J5[0][0] = r[0];
    J5[1][0] = r[1];
    J5[0][4] = -a1[0];
    J5[1][4] = -a1[1];
    /* velocity-product accelerations J-dot q-dot */
    double b2[2], b3[2], b4[2], b5[2];
    for (int k = 0; k < 2; k++) {
        b2[k] = -w1 * w1 * L1 * u1[k] - w2 * w2 * p->neck_com_m * u2[k];
        b3[k] = -w1 * w1 * L1 * u1[k] - w2 * w2 * L2 * u2[k] - w3 * w3 * p->head_com_m * u3[k];
        b4[k] = -lcs * w1 * w1 * u1[k] + 2.0 * v[4] * w1 * u1[k] + q[4] * w1 * w1 * a1[k];
        b5[k] = -lcs * w1 * w1 * u1[k] + 2.0 * v[5] * w1 * u1[k] + q[5] * w1 * w1 * a1[k];
    }
    double fg2[2] = {0.0, -p->neck_mass_kg * g};
    double fg3[2] = {0.0, -p->head_mass_kg * g};
    double fg4[2] = {0.0, -p->sternum_mass_kg * g};
    double fg5[2] = {0.0, -p->node_mass_kg * g};

    /* contact (eq. 7-8): spheres at p_i (on the site's link) and p_e */
    const ig_collision_site *st = &p->site[c->site];
    double pi_[2], Ji[2][NH];
    memset(Ji, 0, sizeof Ji);
    switch (c->site) {
    case IG_REGION_FRONTAL:
    case IG_REGION_NASAL:
        pi_[0] = oc[0] + st->lever_m * c3;
        pi_[1] = oc[1] + st->lever_m * s3;
        rot90(pi_, r);
        Ji[0][0] = r[0];
        Ji[1][0] = r[1];
        Ji[0][1] = -(pi_[1] - c7[1]);
        Ji[1][1] = pi_[0] - c7[0];
        Ji[0][2] = -st->lever_m * s3;
        Ji[1][2] = st->lever_m * c3;
        break;
    case IG_REGION_LARYNX: /* eq. 11 */
        pi_[0] = c7[0] + st->lever_m * c2;
        pi_[1] = c7[1] + st->lever_m * s2;
        rot90(pi_, r);
        Ji[0][0] = r[0];
        Ji[1][0] = r[1];
        Ji[0][1] = -st->lever_m * s2;
        Ji[1][1] = st->lever_m * c2;
        break;
    default: /* chest, eq. 12: the sternum itself */
        pi_[0] = p4[0];
        pi_[1] = p4[1];
        memcpy(Ji, J4, sizeof Ji);
        break;
    }
    double pe[2] = {c->pe0[0] + (q[0] - X_TOUCH_M), c->pe0[1]};
    double dvec[2] = {pi_[0] - pe[0], pi_[1] - pe[1]};
    double dist = sqrt(dvec[0] * dvec[0] + dvec[1] * dvec[1]);
    double delta = st->radius_sum_m - dist;
    double nx = (dist > 0.0) ? dvec[0] / dist : c->n0[0];
    double ny = (dist > 0.0) ? dvec[1] / dist : c->n0[1];
    if (c->clamped && ((dvec[0] * c->n0[0] + dvec[1] * c->n0[1]) < 0.0)) {
        /* Body fixed and the robot sphere's centre past the body sphere's
         * (penetration beyond R_e + R_i, only at extreme inputs): keep eq. 7
         * monotone (delta grows on, force along the initial normal), never
         * let the force fall because the spheres overlap "through" each
         * other. (A free body can legitimately slide away under the robot.) */
        delta = st->radius_sum_m + dist;
        nx = c->n0[0];
        ny = c->n0[1];
    }
    double fc = (delta > 0.0) ? st->stiffness_N_m * delta : 0.0;
    double fvec[2] = {fc * nx, fc * ny};
    double fz[2] = {0.0, 0.0};
    if (c->site == IG_REGION_CHEST) {
        double f4[2] = {fg4[0] + fvec[0], fg4[1] + fvec[1]};
        add_point(M, Q, p->sternum_mass_kg, J4, b4, f4);
    } else {
        add_point(M, Q, p->sternum_mass_kg, J4, b4, fg4);
        add_point(M, Q, 0.0, Ji, fz, fvec); /* J_i' F (eq. 9b, 11) */
    }
    add_point(M, Q, p->neck_mass_kg, J2, b2, fg2);
    add_point(M, Q, p->head_mass_kg, J3, b3, fg3);
    add_point(M, Q, p->node_mass_kg, J5, b5, fg5);

    /* joint springs and dampers (eq. 4), hip */
    double m_c7 = neck_k(p, q[2], v[2]) * q[2] + neck_c(p, q[2], v[2]) * v[2];
    double m_oc = neck_k(p, q[3], v[3]) * q[3] + neck_c(p, q[3], v[3]) * v[3];
    Q[1] -= m_c7;
    Q[2] -= m_oc;
    Q[0] -= p->hip_k_Nm_rad * (q[1] - 0.5 * IG_PI_LOCAL) + p->hip_c_Nms_rad * v[1];
    /* chest (eq. 5): Voigt (k_r, c_b) sternum-torso; Maxwell: sternum --c_ve-- node --k_ve-- torso */
    double cb = (v[4] >= 0.0) ? p->chest_cb_compress_Ns_m : p->chest_cb_recover_Ns_m;
    double f_voigt = chest_kr_force(p, q[4]) + cb * v[4];
    double f_damp = p->chest_cve_Ns_m * (v[4] - v[5]);
    Q[3] -= f_voigt + f_damp;
    Q[4] += f_damp - p->chest_kve_N_m * q[5];

    /* Head and neck impacts do not load the chest: its two DOFs are held at
     * rest (their masses still ride on the torso), which saves a third of
     * the solve; the coupling through the torso's rotation is second order. */
    bool chest_site = (c->site == IG_REGION_CHEST);
    bool lock[NH] = {false, false, false, !chest_site, !chest_site};
    solve_spd(M, Q, lock);

    double f_drive = 0.0;
    double f_robot = robot_force(c, t, q, v, &f_drive);
    double acc_r = (f_robot - fvec[0]) / c->m_r; /* eq. 9a: f_r,ex = -F_c along x */

    for (int i = 0; i < NQ; i++) {
        dy[i] = v[i];
    }
    dy[NQ + 0] = acc_r;
    for (int i = 0; i < NH; i++) {
        dy[NQ + 1 + i] = Q[i];
    }
    if (!chest_site) {
        dy[4] = 0.0;
        dy[5] = 0.0;
    }

    if (obs != NULL) {
        const double *qa = Q; /* accelerations of th1..x5 */
        obs->force_N = fc;
        obs->drive_N = f_robot;
        double ah[2] = {b3[0], b3[1]};
        double ac[2];
        for (int j = 0; j < NH; j++) {
            ah[0] += J3[0][j] * qa[j];
            ah[1] += J3[1][j] * qa[j];
        }
        double la = p->chest_accel_lever_m;
        ac[0] = la * (qa[0] * a1[0] - w1 * w1 * u1[0]);
        ac[1] = la * (qa[0] * a1[1] - w1 * w1 * u1[1]);
        memcpy(obs->head_acc, ah, sizeof ah);
        memcpy(obs->chest_acc, ac, sizeof ac);
        /* upper-neck load: force of the neck on the head at the O.C.
         * (Newton for the head: m a = F_oc + m g + F_contact) */
        double foc[2] = {p->head_mass_kg * ah[0] - fg3[0], p->head_mass_kg * ah[1] - fg3[1]};
        if ((c->site == IG_REGION_FRONTAL) || (c->site == IG_REGION_NASAL)) {
            foc[0] -= fvec[0];
            foc[1] -= fvec[1];
        }
        obs->neck_axial_N = foc[0] * u3[0] + foc[1] * u3[1];
        obs->neck_shear_N = foc[0] * a3[0] + foc[1] * a3[1];
        obs->neck_moment_Nm = m_oc;
        (void)a2;
    }
}

static void rk4_step(const sim_ctx *c, double t, double h, double y[2 * NQ], const double k1[2 * NQ])
{
    double k2[2 * NQ], k3[2 * NQ], k4[2 * NQ], tmp[2 * NQ];
    for (int i = 0; i < 2 * NQ; i++) {
        tmp[i] = y[i] + 0.5 * h * k1[i];
    }
    dynamics(c, t + 0.5 * h, tmp, k2, NULL);
    for (int i = 0; i < 2 * NQ; i++) {
        tmp[i] = y[i] + 0.5 * h * k2[i];
    }
    dynamics(c, t + 0.5 * h, tmp, k3, NULL);
    for (int i = 0; i < 2 * NQ; i++) {
        tmp[i] = y[i] + h * k3[i];
    }
    dynamics(c, t + h, tmp, k4, NULL);
    for (int i = 0; i < 2 * NQ; i++) {
        y[i] += (h / 6.0) * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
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
    memset(&c, 0, sizeof c);
    c.p = p;
    c.site = site;
    c.clamped = (contact == IG_CONTACT_CLAMPED);
    c.m_r = mass_kg;
    c.v_cmd = speed_m_s;
    double w = p->drive_bandwidth_rad_s;
    c.kp = mass_kg * w * w;
    c.kd = 2.0 * p->drive_damping_ratio * mass_kg * w;
    c.t_stop = INFINITY;

    /* Initial state: upright, at rest (static equilibrium: every COM on its
     * vertical axis), robot touching at the commanded speed. The 0.45 m
     * approach from -0.75 m is not integrated: the tracking PD holds the
     * robot exactly on its reference there, so it arrives at -0.30 m with
     * the commanded speed and zero drive force. */
    double y[2 * NQ];
    memset(y, 0, sizeof y);
    y[0] = X_TOUCH_M;
    y[1] = 0.5 * IG_PI_LOCAL;
    y[NQ] = speed_m_s;
    /* contact point at the initial posture and the robot sphere centre */
    {
        double pi0[2];
        const ig_collision_site *s = &p->site[site];
        double L1 = p->torso_length_m;
        switch (site) {
        case IG_REGION_FRONTAL:
        case IG_REGION_NASAL:
            pi0[0] = 0.0;
            pi0[1] = L1 + p->neck_length_m + s->lever_m;
            break;
        case IG_REGION_LARYNX:
            pi0[0] = 0.0;
            pi0[1] = L1 + s->lever_m;
            break;
        default:
            pi0[0] = 0.0;
            pi0[1] = s->lever_m;
            break;
        }
        double tilt = s->normal_tilt_deg * IG_PI_LOCAL / 180.0;
        c.pe0[0] = pi0[0] - s->radius_sum_m * cos(tilt);
        c.pe0[1] = pi0[1] + s->radius_sum_m * sin(tilt);
        c.pi0[0] = pi0[0];
        c.pi0[1] = pi0[1];
        c.n0[0] = cos(tilt);
        c.n0[1] = -sin(tilt);
    }

    /* Step: the configured step, shortened so that h * omega <= 0.1 for the
     * fastest contact mode (the contact spring against the reduced mass of
     * the robot and the lightest body it can accelerate), and always
     * 1e-4 s / integer so the criteria get exact 10 kHz samples. */
    double k_site = p->site[site].stiffness_N_m;
    double m_body = c.clamped ? 1e30 : 2.0; /* head/neck reduced mass >= 2 kg (docs/model.md) */
    if (site == IG_REGION_CHEST) {
        m_body = p->sternum_mass_kg;
    }
    double omega = sqrt(k_site * (1.0 / mass_kg + 1.0 / m_body));
    double h = fmin(p->step_s, 0.1 / omega);
    h = fmin(h, 0.5 * p->node_mass_kg / p->chest_cve_Ns_m); /* Maxwell node: h * c / m <= 0.5 */
    unsigned dec = (unsigned)ceil(SAMPLE_DT_S / h - 1e-9);
    if (dec < 1u) {
        dec = 1u;
    }
    h = SAMPLE_DT_S / (double)dec;
    size_t n_steps_max = (size_t)ceil(p->max_duration_s / h);
    size_t n_samp_max = n_steps_max / dec + 2u;

    double *head_a = malloc(n_samp_max * sizeof *head_a);
    double *chest_a = malloc(n_samp_max * sizeof *chest_a);
    if ((head_a == NULL) || (chest_a == NULL)) {
        free(head_a);
        free(chest_a);
        return IG_E_IO;
    }
    size_t ns = 0;

    ig_injury_indices r;
    memset(&r, 0, sizeof r);
    double neck_comp = -INFINITY, neck_ten = 0.0;
    double peak_defl = 0.0, peak_head = 0.0, peak_chest = 0.0, vc = 0.0;
    double t_last_growth = 0.0;
    double ref_peaks[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    bool touching = true, separated = false;
    double t = 0.0;
    double k1[2 * NQ];
    observables ob;
    size_t step = 0;
    if (trace != NULL) {
        trace->count = 0;
        trace->truncated = false;
    }
    unsigned tr_every = (trace != NULL && trace->sample_every > 0u) ? trace->sample_every : 1u;
    for (;;) {
        dynamics(&c, t, y, k1, &ob);
        /* record the state at t */
        double defl = y[4];
        double defl_rate = y[NQ + 4];
        double ha = norm2(ob.head_acc) / G0;
        double ca = norm2(ob.chest_acc) / G0;
        bool in_contact = ob.force_N > 0.0;
        r.peak_force_N = fmax(r.peak_force_N, ob.force_N);
        if (!c.clamped) {
            neck_comp = fmax(neck_comp, ob.neck_axial_N);
            neck_ten = fmax(neck_ten, -ob.neck_axial_N);
            r.neck_shear_N = fmax(r.neck_shear_N, fabs(ob.neck_shear_N));
            r.neck_flexion_Nm = fmax(r.neck_flexion_Nm, ob.neck_moment_Nm);
            r.neck_extension_Nm = fmax(r.neck_extension_Nm, -ob.neck_moment_Nm);
            peak_head = fmax(peak_head, ha);
            peak_chest = fmax(peak_chest, ca);
        }
        peak_defl = fmax(peak_defl, defl);
        if ((defl > 0.0) && (defl_rate > 0.0)) {
            vc = fmax(vc, IG_VC_SCALE_HYBRID3 * defl_rate * defl / IG_VC_DEPTH_HYBRID3_M);
        }
        double after[9] = {r.peak_force_N, neck_comp, neck_ten, r.neck_shear_N, r.neck_flexion_Nm,
                           r.neck_extension_Nm, peak_defl, peak_head, peak_chest};
        bool grew = false;
        for (int i = 0; i < 9; i++) {
            /* growth by more than 1 % over the values at the last growth
             * counts (slow drift of a decayed response does not) */
            if (after[i] > ref_peaks[i] + 1e-2 * fabs(ref_peaks[i]) + 1e-9) {
                grew = true;
            }
        }
        if (grew) {
            memcpy(ref_peaks, after, sizeof ref_peaks);
        }
        if ((step % dec) == 0u) {
            head_a[ns] = c.clamped ? 0.0 : ha;
            chest_a[ns] = c.clamped ? 0.0 : ca;
            ns++;
        }
        if ((trace != NULL) && ((step % tr_every) == 0u)) {
            if (trace->count < trace->capacity) {
                ig_collision_sample *sm = &trace->samples[trace->count++];
                sm->t_s = t;
                sm->robot_pos_m = y[0];
                sm->robot_vel_m_s = y[NQ];
                sm->force_N = ob.force_N;
                sm->head_acc_g = c.clamped ? 0.0 : ha;
                sm->chest_acc_g = c.clamped ? 0.0 : ca;
                sm->chest_deflection_mm = defl * 1e3;
                sm->neck_axial_N = c.clamped ? 0.0 : ob.neck_axial_N;
                sm->neck_shear_N = c.clamped ? 0.0 : ob.neck_shear_N;
                sm->neck_moment_Nm = c.clamped ? 0.0 : ob.neck_moment_Nm;
            } else {
                trace->truncated = true;
            }
        }
        /* contact bookkeeping and the end of the run */
        if (touching && !in_contact && (t > 0.0)) {
            touching = false;
            separated = true;
            r.contact_duration_s = t;
        } else if (!touching && in_contact) {
            break; /* the robot touches again: the primary impact is over */
        }
        if (c.clamped && !isfinite(c.t_stop) && (ob.force_N > p->detect_force_N)) {
            c.t_stop = t + p->detect_delay_s;
        }
        /* End of the run: the contact is over (or, clamped, the robot is
         * held at rest by its brake) and no reported index has grown for
         * settle_time_s: the response has decayed below its peaks. */
        if (grew) {
            t_last_growth = t;
        }
        bool at_rest = c.clamped && (t >= c.t_stop) && (fabs(y[NQ]) <= BRAKE_V_EPS_M_S);
        if ((separated || at_rest) && ((t - t_last_growth) >= p->settle_time_s)) {
            break;
        }
        /* The free response belongs to the primary impact for at most
         * 3 settle times after separation; later growth is the whole body's
         * slow sway on its hip, not the impact. */
        if (separated && ((t - r.contact_duration_s) >= 3.0 * p->settle_time_s)) {
            break;
        }
        if ((step >= n_steps_max) || ((ns + 1u) >= n_samp_max)) {
            break;
        }
        rk4_step(&c, t, h, y, k1);
        step++;
        t = (double)step * h;
    }

    if (touching) {
        r.contact_duration_s = t; /* still touching at the end (clamped: held by the brake) */
    }
    r.neck_compression_N = c.clamped ? 0.0 : fmax(neck_comp, 0.0);
    r.neck_tension_N = c.clamped ? 0.0 : neck_ten;
    r.neck_moment_Nm = fmax(r.neck_flexion_Nm, r.neck_extension_Nm);
    r.chest_deflection_mm = (site == IG_REGION_CHEST) ? peak_defl * 1e3 : 0.0;
    r.vc_m_s = (site == IG_REGION_CHEST) ? vc : 0.0;
    ig_status s1 = IG_OK, s2 = IG_OK, s3 = IG_OK, s4 = IG_OK;
    if (!c.clamped && (ns > 1u)) {
        s1 = ig_injury_hic(head_a, ns, SAMPLE_DT_S, 0.036, &r.hic36, NULL, NULL);
        s2 = ig_injury_a3ms(head_a, ns, SAMPLE_DT_S, 0.003, &r.a3ms_head_g);
        s3 = ig_injury_peak(head_a, ns, &r.a_max_head_g);
        if (site == IG_REGION_CHEST) {
            s4 = ig_injury_a3ms(chest_a, ns, SAMPLE_DT_S, 0.003, &r.a3ms_chest_g);
        }
    }
    free(head_a);
    free(chest_a);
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
