/* Test arms with closed-form answers (not real robots; their limits and
 * radii are arbitrary test values). All move in the base x-y plane about
 * the base z axis; the numbers are exact binary fractions so float and
 * double tests compare without representation error.
 *
 *  test_1link: one revolute joint, a point mass m = 2 kg at l = 0.5 m.
 *      M = m l^2; the tip's reflected mass along its tangent is m, along a
 *      direction at angle phi to the tangent m / cos^2(phi), radial: none
 *      (singular, capped).
 *  test_2link: planar 2-link arm of thin uniform rods, l1 = 0.5 m,
 *      m1 = 3 kg, l2 = 0.5 m, m2 = 1.5 kg (I_zz = m l^2 / 12 about each
 *      COM): the textbook mass matrix (e.g. Spong, Hutchinson, Vidyasagar,
 *      "Robot Modeling and Control", 2006, sec. 7.4.2, two-link planar arm).
 *  test_kr6: one revolute joint whose tip (1 m from the axis) has a
 *      reflected mass of exactly 67 kg along its tangent, the value the
 *      paper uses for a KUKA KR6 (Park, Song, Haddadin, sec. 4.3.1: "a robot
 *      arm with a reflected inertia of 67 kg (KR6)"): link 50 kg with COM at
 *      0.5 m and I_zz = 4.5 kg m^2 about it, plus a reflected rotor inertia
 *      of 50 kg m^2: 4.5 + 50 * 0.5^2 + 50 = 67 kg m^2, over (1 m)^2. */
#include "models/rbd/ig_robot.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#define PI 3.14159265358979323846

const ig_robot_desc ig_robot_desc_test_1link = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "test_1link",
    "test arm: 1 revolute joint, 2 kg point mass at 0.5 m (closed form)",
    1u,
    {
        {"joint1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, -PI, PI, 2.0, 0.0,
         {2.0, {0.5, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}}},
    },
    {0.5, 0.0, 0.0},
    {0.0, 0.0, 0.0},
    1u,
    {
        {"tip", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.05},
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};

const ig_robot_desc ig_robot_desc_test_2link = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "test_2link",
    "test arm: planar 2-link, thin rods 0.5 m / 3 kg and 0.5 m / 1.5 kg (closed form)",
    2u,
    {
        {"joint1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, -PI, PI, 2.0, 0.0,
         {3.0, {0.25, 0.0, 0.0}, {0.0, 3.0 * 0.25 / 12.0, 3.0 * 0.25 / 12.0, 0.0, 0.0, 0.0}}},
        {"joint2", IG_JOINT_REVOLUTE, {0.5, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, -PI, PI, 2.0, 0.0,
         {1.5, {0.25, 0.0, 0.0}, {0.0, 1.5 * 0.25 / 12.0, 1.5 * 0.25 / 12.0, 0.0, 0.0, 0.0}}},
    },
    {0.5, 0.0, 0.0},
    {0.0, 0.0, 0.0},
    2u,
    {
        {"tip", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.05},
        {"elbow", 1u, {0.0, 0.0, 0.0}, 0.05},
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};

const ig_robot_desc ig_robot_desc_test_kr6 = { // cppcheck-suppress misra-c2012-9.3 ; joints[]/points[] are sized for the largest arm, trailing entries are zero and never read (n_joints/n_points bound every access)
    "test_kr6",
    "test arm: 1 revolute joint, tip reflected mass 67 kg (the paper's KR6 case)",
    1u,
    {
        {"joint1", IG_JOINT_REVOLUTE, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, -PI, PI, 2.0, 50.0,
         {50.0, {0.5, 0.0, 0.0}, {0.5, 4.5, 4.5, 0.0, 0.0, 0.0}}},
    },
    {1.0, 0.0, 0.0},
    {0.0, 0.0, 0.0},
    1u,
    {
        {"tip", IG_LINK_FLANGE, {0.0, 0.0, 0.0}, 0.05},
    },
    false,
    {0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}},
};
