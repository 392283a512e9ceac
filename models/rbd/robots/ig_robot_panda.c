/* Franka Emika Panda (FER), without and with the Franka hand.
 *
 * Sources:
 *  [K] kinematics: frankaemika/franka_ros, franka_description
 *      robots/common/franka_arm.xacro (Apache-2.0): joint origins (xyz, rpy),
 *      all axes local z, flange (panda_link8) 0.107 m along link7's z.
 *  [D] dynamics: franka_description robots/common/inertial.yaml, whose
 *      header says the values are not official but the identification
 *      results of Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic
 *      identification of the Franka Emika Panda robot with retrieval of
 *      feasible parameters using penalty-based optimization", IEEE RA-L
 *      4(4), 2019. Mass, COM and inertia about the COM in the link frame.
 *      [U] Franka calls these values "not official"; the moving-link masses
 *      sum to 16.06 kg while the product manual gives about 17.8 kg for the
 *      whole arm (franka_description issue #23, base link included there).
 *      Link1's large Ixx/Iyy are unidentifiable (only Izz + m(x^2+y^2)
 *      enters M) and are kept as published.
 *  [L] limits: Franka "Robot and interface specifications" (frankaemika
 *      .github.io/docs/control_parameters.html, limits for Panda), the same
 *      values as the <limit> elements of franka_description's URDF and as
 *      MoveIt's panda_moveit_config joint_limits.yaml. Not in the project's
 *      reference file robots.md.
 *  [H] hand: the inertial in robots.md's table (0.73 kg, COM (-0.01, 0,
 *      0.03) m, I = diag(0.001, 0.0025, 0.0017) kg m^2) is given in the
 *      panda_hand frame, which franka_description attaches to panda_link8
 *      (the flange) with rpy (0, 0, -pi/4); the TCP is 0.1034 m along the
 *      flange z (robots.md check values). The fingers (a few grams each) are
 *      not included.
 *  [R] rotor inertia: not published for the Panda; set to 0. [U] This is not
 *      conservative in itself: drive-side inertia would add to diag(M). The
 *      identification [D] fitted measured joint torques, so part of it is
 *      absorbed in the identified link inertias about the joint axes.
 *  [P] monitored points and contact radii: project choices (no source):
 *      flange or TCP, the wrist at joint 6 (link6 origin) and the elbow at
 *      joint 4 (link4 origin); radii are spheres estimated to enclose the
 *      housing there, rounded up. [U] To be checked against Franka's CAD. */
#include "models/rbd/ig_robot.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#define PI 3.14159265358979323846
#define HALF_PI (0.5 * PI)
/* cos(-pi/4) and sin(-pi/4) for the hand frame [H] */
#define C45 0.70710678118654752440

/* The seven arm joints, shared by "panda" and "panda_hand". */
#define PANDA_JOINTS                                                                                        \
    {                                                                                                       \
        {"panda_joint1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.333}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0},             \
         -2.8973, 2.8973, 2.1750, 0.0,                                                                      \
         {4.970684, {0.003875, 0.002081, -0.04762},                                                         \
          {0.70337, 0.70661, 0.009117, -1.39e-4, 0.006772, 0.019169}}},                                     \
        {"panda_joint2", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {-HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},          \
         -1.7628, 1.7628, 2.1750, 0.0,                                                                      \
         {0.646926, {-0.003141, -0.02872, 0.003495},                                                        \
          {0.007962, 0.02811, 0.025995, -0.003925, 0.010254, 7.04e-4}}},                                    \
        {"panda_joint3", IG_JOINT_REVOLUTE, {0.0, -0.316, 0.0}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},        \
         -2.8973, 2.8973, 2.1750, 0.0,                                                                      \
         {3.228604, {0.027518, 0.039252, -0.066502},                                                        \
          {0.037242, 0.036155, 0.01083, -0.004761, -0.011396, -0.012805}}},                                 \
        {"panda_joint4", IG_JOINT_REVOLUTE, {0.0825, 0.0, 0.0}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},        \
         -3.0718, -0.0698, 2.1750, 0.0,                                                                     \
         {3.587895, {-0.05317, 0.104419, 0.027454},                                                         \
          {0.025853, 0.019552, 0.028323, 0.007796, -0.001332, 0.008641}}},                                  \
        {"panda_joint5", IG_JOINT_REVOLUTE, {-0.0825, 0.384, 0.0}, {-HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},    \
         -2.8973, 2.8973, 2.6100, 0.0,                                                                      \
         {1.225946, {-0.011953, 0.041065, -0.038437},                                                       \
          {0.035549, 0.029474, 0.008627, -0.002117, -0.004037, 2.29e-4}}},                                  \
        {"panda_joint6", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},           \
         -0.0175, 3.7525, 2.6100, 0.0,                                                                      \
         {1.666555, {0.060149, -0.014117, -0.010517},                                                       \
          {0.001964, 0.004354, 0.005433, 1.09e-4, -0.001158, 3.41e-4}}},                                    \
        {"panda_joint7", IG_JOINT_REVOLUTE, {0.088, 0.0, 0.0}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},         \
         -2.8973, 2.8973, 2.6100, 0.0,                                                                      \
         {0.735522, {0.010517, -0.004252, 0.061597},                                                        \
          {0.012516, 0.010027, 0.004815, -4.28e-4, -0.001196, -7.41e-4}}},                                  \
    }

/* Columns: joint name, type, origin xyz [K], origin rpy [K], axis [K],
 * pos_min, pos_max (rad) [L], vel_max (rad/s) [L], rotor inertia [R],
 * link {mass kg, COM m, Ixx Iyy Izz Ixy Ixz Iyz kg m^2} [D]. */
const ig_robot_desc ig_robot_desc_panda = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "panda",
    "Franka Emika Panda: franka_description kinematics, Gaz et al. RA-L 2019 dynamics, Franka limits",
    7u,
    PANDA_JOINTS,
    {0.0, 0.0, 0.107}, /* flange (panda_link8) [K] */
    {0.0, 0.0, 0.0},
    3u,
    {
        {"flange", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.05}, /* [P] flange, about 63 mm across, rounded up */
        {"wrist", 5u, {0.0, 0.0, 0.0}, 0.07},             /* [P] joint 6 housing */
        {"elbow", 3u, {0.0, 0.0, 0.0}, 0.08},             /* [P] joint 4 housing */
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};

const ig_robot_desc ig_robot_desc_panda_hand = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "panda_hand",
    "Franka Emika Panda with Franka hand: as panda, hand inertial from franka_description (robots.md)",
    7u,
    PANDA_JOINTS,
    {0.0, 0.0, 0.107}, /* flange (panda_link8) [K] */
    {0.0, 0.0, 0.0},
    3u,
    {
        {"tcp", IG_LINK_FLANGE, {0.0, 0.0, 0.1034}, 0.10}, /* [H] TCP; [P] radius: half the hand's width */
        {"wrist", 5u, {0.0, 0.0, 0.0}, 0.07},             /* [P] joint 6 housing */
        {"elbow", 3u, {0.0, 0.0, 0.0}, 0.08},             /* [P] joint 4 housing */
    },
    true,
    /* [H] the hand inertial re-expressed from the hand frame into the flange
     * frame, R = Rz(-pi/4): COM = R (-0.01, 0, 0.03); I' = R diag(a, b, c) R^T
     * gives I'xx = I'yy = (a + b) / 2, I'xy = cos*sin*(a - b) = -(a - b)/2. */
    {0.73,
     {-0.01 * C45, 0.01 * C45, 0.03},
     {0.5 * (0.001 + 0.0025), 0.5 * (0.001 + 0.0025), 0.0017, -0.5 * (0.001 - 0.0025), 0.0, 0.0}},
};
