/* The shipped arms' surfaces (capsules) and drive acceleration limits.
 *
 * Panda [FC]: Franka's coarse capsules of the real robot's links,
 *   frankaemika/franka_ros franka_description robots/common/franka_arm.xacro
 *   and utils.xacro (Apache-2.0): a capsule is a cylinder of `length` (the
 *   distance of the two sphere centres) plus `radius`, centred at `xyz` in
 *   the URDF link frame, along z unless noted; link7's two capsules are in
 *   link7's frame turned by rpy (0, 0, pi/4). Franka uses them for the
 *   robot's own self-collision, not as a certified outer hull, so each
 *   radius here carries a margin of IG_SURF_MARGIN_M = 10 mm [P] (to be
 *   checked against the collision meshes meshes/collision/linkN.stl).
 *   link0 (the fixed base) does not move and carries no impact.
 *   Flange [P]: the Panda's flange (63 mm across) between link7a's end
 *   (z = 0.08 m in link7) and the flange face (0.107 m).
 * Panda hand [H][U]: project estimates of the Franka hand (about 0.2 m
 *   across the fingers' travel, 0.06 m deep, TCP 0.1034 m from the flange):
 *   body across the hand frame's y (the hand frame is the flange turned by
 *   rpy (0, 0, -pi/4)), fingers along the flange z to the TCP. To be
 *   checked against franka_description meshes/collision/hand.stl.
 * Accelerations [FA]: Panda joint acceleration limits 15, 7.5, 10, 12.5,
 *   15, 20, 20 rad/s^2 (Franka "Robot and interface specifications", as
 *   quoted in Drake manipulation/models/franka_description/README.md,
 *   BSD-3).
 * iiwa 14 [SK][U]: the URDF (iiwa_stack) has mesh collision geometry only,
 *   so the default along the skeleton (joint origin to joint origin) is
 *   used, with radii estimated to enclose the housings (KUKA's outline:
 *   about 0.16-0.18 m across at A1-A4, tapering to the 0.1 m media
 *   flange), rounded up. Accelerations: KUKA publishes none; 20 rad/s^2
 *   [U], above the Panda's largest.
 * UR5e [SK][U]: skeleton from UR's DH (ig_robot_ur5e.c), radii estimated
 *   from UR's outline (base and shoulder about 0.15 m across, tubes about
 *   0.09-0.12 m, wrists about 0.09 m), rounded up. Accelerations: none
 *   published for the joints (ur_description has no acceleration limits);
 *   20 rad/s^2 [U], the Panda's largest (as for the iiwa). */
#include "models/rbd/ig_surface.h"

#include "models/rbd/robots/ig_robots_shipped.h"


#define IG_SURF_MARGIN_M 0.01
/* cos(pi/4) = sin(pi/4), for link7's turned frame and the hand frame */
#define C45 0.70710678118654752440

/* Franka's link capsules [FC] with the margin; centre c, half length h, along z. */
#define Z_CAPSULE(nm, lk, cx, cy, cz, h, r) \
    {nm, lk, {cx, cy, (cz) - (h)}, {cx, cy, (cz) + (h)}, (r) + IG_SURF_MARGIN_M}

#define PANDA_ARM_CAPSULES                                                                                   \
    Z_CAPSULE("link1", 0u, 0.0, 0.0, -0.1915, 0.1415, 0.06), Z_CAPSULE("link2", 1u, 0.0, 0.0, 0.0, 0.06, 0.06), \
        Z_CAPSULE("link3", 2u, 0.0, 0.0, -0.145, 0.075, 0.06), Z_CAPSULE("link4", 3u, 0.0, 0.0, 0.0, 0.06, 0.06), \
        Z_CAPSULE("link5a", 4u, 0.0, 0.0, -0.26, 0.05, 0.06),                                                \
        Z_CAPSULE("link5b", 4u, 0.0, 0.08, -0.13, 0.07, 0.025),                                              \
        Z_CAPSULE("link7a", 6u, 0.0, 0.0, 0.01, 0.07, 0.04),                                                 \
        /* link7 (b): centre (0.06, 0, 0.082) along x, length 0.01, in link7 turned by pi/4 about z */       \
        {"link7b", 6u, {0.055 * C45, 0.055 * C45, 0.082}, {0.065 * C45, 0.065 * C45, 0.082}, 0.03 + IG_SURF_MARGIN_M}, \
        Z_CAPSULE("link6", 5u, 0.0, 0.0, -0.03, 0.04, 0.05),                                                 \
        /* [P] flange */                                                                                     \
        {"flange", IG_LINK_FLANGE, {0.0, 0.0, -0.027}, {0.0, 0.0, 0.0}, 0.045}

#define PANDA_ACCEL {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0} /* [FA] */

const ig_surface_desc ig_surface_desc_panda = { // cppcheck-suppress misra-c2012-9.3 ; capsules[] is sized for the largest surface, trailing entries are zero and never read (n_capsules bounds every access)
    "panda",
    "Franka coarse link capsules (franka_description) + 10 mm; flange [P]; Franka joint acceleration limits",
    10u,
    {PANDA_ARM_CAPSULES},
    PANDA_ACCEL,
};

const ig_surface_desc ig_surface_desc_panda_hand = { // cppcheck-suppress misra-c2012-9.3 ; capsules[] is sized for the largest surface, trailing entries are zero and never read (n_capsules bounds every access)
    "panda_hand",
    "as panda, plus the Franka hand estimated [U] (body and fingers to the TCP)",
    12u,
    {PANDA_ARM_CAPSULES,
     /* [H][U] hand body: across the hand frame's y (flange frame: (sin, cos) of pi/4), 0.04 m above the flange */
     {"hand", IG_LINK_FLANGE, {-0.08 * C45, -0.08 * C45, 0.04}, {0.08 * C45, 0.08 * C45, 0.04}, 0.05},
     /* [H][U] fingers to the TCP */
     {"fingers", IG_LINK_FLANGE, {0.0, 0.0, 0.06}, {0.0, 0.0, 0.1034}, 0.03}},
    PANDA_ACCEL,
};

const ig_surface_desc ig_surface_desc_iiwa14 = { // cppcheck-suppress misra-c2012-9.3 ; capsules[] is sized for the largest surface, trailing entries are zero and never read (n_capsules bounds every access)
    "iiwa14",
    "skeleton of the iiwa_stack URDF, radii estimated from KUKA's outline [U]; accelerations 20 rad/s^2 [U]",
    7u,
    {
        {"link1", 0u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.2025}, 0.09},
        {"link2", 1u, {0.0, 0.0, 0.0}, {0.0, 0.2045, 0.0}, 0.09},
        {"link3", 2u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.2155}, 0.09},
        {"link4", 3u, {0.0, 0.0, 0.0}, {0.0, 0.1845, 0.0}, 0.09},
        {"link5", 4u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.2155}, 0.08},
        {"link6", 5u, {0.0, 0.0, 0.0}, {0.0, 0.081, 0.0}, 0.08},
        {"link7", 6u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.045}, 0.06},
    },
    {20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0},
};

const ig_surface_desc ig_surface_desc_ur5e = { // cppcheck-suppress misra-c2012-9.3 ; capsules[] is sized for the largest surface, trailing entries are zero and never read (n_capsules bounds every access)
    "ur5e",
    "skeleton of UR's DH, radii estimated from UR's outline [U]; accelerations 20 rad/s^2 [U]",
    6u,
    {
        {"shoulder", 0u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.1625}, 0.08},
        {"upper_arm", 1u, {0.0, 0.0, 0.0}, {-0.425, 0.0, 0.0}, 0.07},
        {"forearm", 2u, {0.0, 0.0, 0.0}, {-0.3922, 0.0, 0.0}, 0.06},
        {"wrist1", 3u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.1333}, 0.05},
        {"wrist2", 4u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0997}, 0.05},
        {"wrist3", 5u, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0996}, 0.05},
    },
    {20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 0.0},
};
