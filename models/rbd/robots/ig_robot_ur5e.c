/* Universal Robots UR5e.
 *
 * Sources:
 *  [DH] standard DH parameters, link masses and COMs (in the DH frame of
 *       each link): universal-robots.com, "DH Parameters for calculations of
 *       kinematics and dynamics" (factual data, (c) UR). theta offsets 0.
 *       a = (0, -0.425, -0.3922, 0, 0, 0) m, d = (0.1625, 0, 0, 0.1333,
 *       0.0997, 0.0996) m, alpha = (pi/2, 0, 0, pi/2, -pi/2, 0).
 *  [T]  inertia tensors: UniversalRobots/Universal_Robots_ROS2_Description,
 *       config/ur5e/physical_parameters.yaml (BSD-3-Clause). The URDF puts
 *       each tensor in an inertial frame rotated from the URDF link frame by
 *       the yaml's roll (shoulder, wrist 1: +pi/2; wrist 2: -pi/2; others 0);
 *       that rotation is exactly the one from the URDF link frame to the DH
 *       frame (the yaml's COM comments, e.g. shoulder y = -model.z,
 *       z = model.y, show the same map), so the tensors are in DH axes.
 *       [U] UR's DH page says the e-Series inertia values are "negligible";
 *       the tensors are the ROS package's.
 *  [L]  limits: Universal_Robots_ROS2_Description config/ur5e/
 *       joint_limits.yaml, citing the UR5e User Manual v5.8: +-360 deg on
 *       every joint except the elbow, +-180 deg (the package limits it to
 *       half its range; the shoulder gets in the way beyond about +-pi
 *       anyway), 180 deg/s on every joint. Not in robots.md.
 *  [R]  rotor inertia: not published by UR; 0. [U] Not conservative in
 *       itself; see docs.
 *  [P]  monitored points and radii: project choices (no source): flange,
 *       wrist (on the wrist 2 axis, at the origin of DH frame 4), elbow (the
 *       elbow joint, origin of DH frame 2); radii estimated to enclose the
 *       housings, rounded up. [U]
 *
 * Frames: this description's link i frame is DH frame i-1 rotated by q_i
 * about its z (the joint's frame, URDF style). Joint i+1's fixed transform
 * is then DH link i's Tz(d_i) Tx(a_i) Rx(alpha_i): xyz (a_i, 0, d_i),
 * rpy (alpha_i, 0, 0), and the flange is link 6's. Link i's COM and tensor
 * are re-expressed from DH frame i into link frame i: c = (a, 0, d) +
 * Rx(alpha) c_DH, I = Rx(alpha) I_DH Rx(alpha)^T. The macros below do that
 * for alpha = 0, +pi/2 (Rx maps (x, y, z) to (x, -z, y)) and -pi/2
 * ((x, z, -y)), so the cited numbers appear unchanged in the table. */
#include "models/rbd/ig_robot.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#define PI 3.14159265358979323846
#define HALF_PI (0.5 * PI)
#define DEG (PI / 180.0)

/* {mass, COM, tensor} of a link from DH-frame data (see above) */
#define UR_LINK_A0(m, a, d, x, y, z, ixx, iyy, izz, ixy, ixz, iyz) \
    {(m), {(a) + (x), (y), (d) + (z)}, {(ixx), (iyy), (izz), (ixy), (ixz), (iyz)}}
#define UR_LINK_AP90(m, a, d, x, y, z, ixx, iyy, izz, ixy, ixz, iyz) \
    {(m), {(a) + (x), -(z), (d) + (y)}, {(ixx), (izz), (iyy), -(ixz), (ixy), -(iyz)}}
#define UR_LINK_AM90(m, a, d, x, y, z, ixx, iyy, izz, ixy, ixz, iyz) \
    {(m), {(a) + (x), (z), (d) - (y)}, {(ixx), (izz), (iyy), (ixz), -(ixy), -(iyz)}}

/* Columns: joint name, type, origin xyz and rpy = previous DH link's
 * (a, 0, d) and (alpha, 0, 0) [DH], axis z, pos_min, pos_max, vel_max [L],
 * rotor [R], link: mass, a_i, d_i, COM in DH frame i [DH], tensor [T]. */
const ig_robot_desc ig_robot_desc_ur5e = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "ur5e",
    "Universal Robots UR5e: UR DH parameters and masses, ur_description tensors and limits",
    6u,
    {
        {"shoulder_pan_joint", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -360.0 * DEG, 360.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_AP90(3.761, 0.0, 0.1625, 0.0, -0.02561, 0.00193,
                      0.0070021, 0.0064809, 0.0065729, 7.3e-7, -1.053e-5, 4.9994e-4)},
        {"shoulder_lift_joint", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.1625}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -360.0 * DEG, 360.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_A0(8.058, -0.425, 0.0, 0.2125, 0.0, 0.11336,
                    0.0150589, 0.3338809, 0.3324721, -5.4e-5, 5.63e-6, -1.81e-6)},
        {"elbow_joint", IG_JOINT_REVOLUTE, {-0.425, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -180.0 * DEG, 180.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_A0(2.846, -0.3922, 0.0, 0.15, 0.0, 0.0265,
                    0.0039963, 0.0787925, 0.0784851, -1.365e-5, 0.0013727, -6.6e-6)},
        {"wrist_1_joint", IG_JOINT_REVOLUTE, {-0.3922, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -360.0 * DEG, 360.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_AP90(1.37, 0.0, 0.1333, 0.0, -0.0018, 0.01634,
                      0.0016549, 0.0013596, 0.0012628, -2.82e-6, -4.38e-6, 1.0157e-4)},
        {"wrist_2_joint", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.1333}, {HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -360.0 * DEG, 360.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_AM90(1.3, 0.0, 0.0997, 0.0, 0.0018, 0.01634,
                      0.0013562, 0.0012783, 0.0009661, -2.74e-6, 4.44e-6, -5.048e-5)},
        {"wrist_3_joint", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0997}, {-HALF_PI, 0.0, 0.0}, {0.0, 0.0, 1.0},
         -360.0 * DEG, 360.0 * DEG, 180.0 * DEG, 0.0,
         UR_LINK_A0(0.365, 0.0, 0.0996, 0.0, 0.0, -0.001159,
                    1.8694e-4, 1.8908e-4, 2.5756e-4, 6e-8, -1.7e-7, -9.2e-7)},
    },
    {0.0, 0.0, 0.0996}, /* flange = DH frame 6: Tz(d6) [DH] */
    {0.0, 0.0, 0.0},
    3u,
    {
        {"flange", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.045}, /* [P] tool flange */
        {"wrist", 4u, {0.0, 0.0, 0.0}, 0.06},              /* [P] wrist 2 housing */
        {"elbow", 2u, {0.0, 0.0, 0.0}, 0.08},              /* [P] elbow housing */
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};
