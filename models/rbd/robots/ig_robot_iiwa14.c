/* KUKA LBR iiwa 14 R820.
 *
 * Sources:
 *  [K] kinematics and link inertials: IFL-CAMP/iiwa_stack,
 *      iiwa_description/urdf/iiwa14.xacro (BSD-2-Clause; identical values in
 *      rbd-benchmarks' iiwa.urdf, from rtkg/lbr_iiwa). All axes local z, all
 *      products of inertia 0. [U] The maintainer says the inertias came
 *      from rtkg/lbr_iiwa, untested, and "made some sense" in Gazebo
 *      (iiwa_stack issue #14): estimates, not KUKA data.
 *  [L] position limits: the same URDF (+-170, 120, 170, 120, 170, 120,
 *      175 deg). Speed limits: the KUKA brochure values quoted in Drake's
 *      iiwa README, 85/85/100/75/130/135/135 deg/s (the URDF's velocity=10
 *      is a placeholder).
 *  [R] reflected rotor inertia J_rotor N^2, derived in robots.md from
 *      Drake / RobotLocomotion models README: rotor inertia 1.321e-4 kg m^2
 *      (A1-A5), 4.54e-5 kg m^2 (A6-A7); gear ratio 160 (A5: 100). [U] The
 *      README says these are estimated from the DLR LWR III and "being
 *      validated": estimates. They dominate the link inertias about the
 *      joint axes, so they matter for M (drake PRs #19344, #20420).
 *  [P] monitored points and contact radii: project choices (no source):
 *      flange, wrist at joint 6 (link6 origin), elbow at joint 4 (link4
 *      origin); radii estimated to enclose the housings, rounded up.
 *      [U] To be checked against KUKA's dimension drawings. */
#include "models/rbd/ig_robot.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#define PI 3.14159265358979323846
#define HALF_PI (0.5 * PI)
#define DEG (PI / 180.0)

/* [R] J_rotor * N^2 */
#define ROTOR_A1_A4 (1.321e-4 * 160.0 * 160.0) /* 3.38 kg m^2 */
#define ROTOR_A5 (1.321e-4 * 100.0 * 100.0)    /* 1.32 kg m^2 */
#define ROTOR_A6_A7 (4.54e-5 * 160.0 * 160.0)  /* 1.16 kg m^2 */

/* Columns: joint name, type, origin xyz [K], origin rpy [K], axis [K],
 * pos_min, pos_max [L], vel_max [L], rotor inertia [R],
 * link {mass kg, COM m, Ixx Iyy Izz Ixy Ixz Iyz kg m^2} [K]. */
const ig_robot_desc ig_robot_desc_iiwa14 = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "iiwa14",
    "KUKA LBR iiwa 14 R820: iiwa_stack iiwa14.xacro, KUKA speed limits, rotor inertia estimated (Drake)",
    7u,
    {
        {"iiwa_joint_1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.1575}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -170.0 * DEG, 170.0 * DEG, 85.0 * DEG, ROTOR_A1_A4,
         {4.0, {0.0, -0.03, 0.12}, {0.1, 0.09, 0.02, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_2", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.2025}, {HALF_PI, 0.0, PI}, {0.0, 0.0, 1.0},
         -120.0 * DEG, 120.0 * DEG, 85.0 * DEG, ROTOR_A1_A4,
         {4.0, {0.0003, 0.059, 0.042}, {0.05, 0.018, 0.044, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_3", IG_JOINT_REVOLUTE, {0.0, 0.2045, 0.0}, {HALF_PI, 0.0, PI}, {0.0, 0.0, 1.0},
         -170.0 * DEG, 170.0 * DEG, 100.0 * DEG, ROTOR_A1_A4,
         {3.0, {0.0, 0.03, 0.13}, {0.08, 0.075, 0.01, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_4", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.2155}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -120.0 * DEG, 120.0 * DEG, 75.0 * DEG, ROTOR_A1_A4,
         {2.7, {0.0, 0.067, 0.034}, {0.03, 0.01, 0.029, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_5", IG_JOINT_REVOLUTE, {0.0, 0.1845, 0.0}, {-HALF_PI, PI, 0.0}, {0.0, 0.0, 1.0},
         -170.0 * DEG, 170.0 * DEG, 130.0 * DEG, ROTOR_A5,
         {1.7, {0.0001, 0.021, 0.076}, {0.02, 0.018, 0.005, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_6", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.2155}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -120.0 * DEG, 120.0 * DEG, 135.0 * DEG, ROTOR_A6_A7,
         {1.8, {0.0, 0.0006, 0.0004}, {0.005, 0.0036, 0.0047, 0.0, 0.0, 0.0}}},
        {"iiwa_joint_7", IG_JOINT_REVOLUTE, {0.0, 0.081, 0.0}, {-HALF_PI, PI, 0.0}, {0.0, 0.0, 1.0},
         -175.0 * DEG, 175.0 * DEG, 135.0 * DEG, ROTOR_A6_A7,
         {0.3, {0.0, 0.0, 0.02}, {0.001, 0.001, 0.001, 0.0, 0.0, 0.0}}},
    },
    {0.0, 0.0, 0.045}, /* iiwa_link_ee [K]; its rpy (pi, pi, pi) is the identity rotation */
    {0.0, 0.0, 0.0},
    3u,
    {
        {"flange", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.05}, /* [P] media flange */
        {"wrist", 5u, {0.0, 0.0, 0.0}, 0.08},             /* [P] joint 6 housing */
        {"elbow", 3u, {0.0, 0.0, 0.0}, 0.09},             /* [P] joint 4 housing */
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};
