/* ig_surface: the surface of a robot arm as capsules, and what its drives
 * can add in a short window (freestanding, plain data, double).
 *
 * A person can touch any part of the arm, not only its named points. The
 * monitor therefore bounds every capsule of the arm's surface
 * (models/rbd/ig_rbd_reflect.h, firmware/monitor): a capsule is a segment
 * [a, b] fixed to one link plus a radius, i.e. every point within radius_m
 * of the segment. A small fixed set of capsules covers each link, the tool
 * and the payload.
 *
 * Frames: a and b are given in the frame of the link that carries the
 * capsule (the URDF link frame of joint `link`'s child, as ig_point_desc
 * offsets), or in the flange frame for IG_LINK_FLANGE (tool, payload).
 *
 * joint_accel_max_rad_s2: the largest joint acceleration the drives reach
 * (rad/s^2, or m/s^2 for a prismatic joint), used to bound the kinetic
 * energy the arm can gain within the monitor's latency window
 * (docs/monitor.md, "What the arm can bring"). Larger is the conservative
 * choice.
 *
 * The shipped surfaces (robots/ig_surface_shipped.c) carry their sources;
 * a robot without one gets the default along its skeleton
 * (ig_rbd_surface_init with NULL): one capsule per link from its joint
 * origin to the next joint origin (the last link: to the flange), radius
 * IG_SURFACE_DEFAULT_RADIUS_M, acceleration IG_SURFACE_DEFAULT_ACCEL_RAD_S2. */
#ifndef IG_SURFACE_H
#define IG_SURFACE_H

#include "models/rbd/ig_robot.h"

#include <stdint.h>

#define IG_MAX_CAPSULES 12
/* Defaults for a robot without a surface description (project choices,
 * see the header comment): radius of a slim cobot link, and an
 * acceleration equal to the largest one published for a shipped arm
 * (the Panda's 20 rad/s^2) [U], as the Cartesian allowance takes the
 * Panda's 13 m/s^2 for every robot until measured. */
#define IG_SURFACE_DEFAULT_RADIUS_M 0.06
#define IG_SURFACE_DEFAULT_ACCEL_RAD_S2 20.0

typedef struct {
    const char *name;   /* "link7a", "hand", ...: unique within a surface */
    uint8_t link;       /* joint index whose child link carries it, or IG_LINK_FLANGE */
    double a_m[3];      /* segment ends in that link's frame (or the flange frame) */
    double b_m[3];
    double radius_m;    /* >= 0 */
} ig_capsule_desc;

typedef struct {
    const char *robot;  /* ig_robot_desc.name this surface belongs to */
    const char *source; /* one line: where the numbers come from */
    uint8_t n_capsules; /* 1..IG_MAX_CAPSULES */
    ig_capsule_desc capsules[IG_MAX_CAPSULES];
    double joint_accel_max_rad_s2[IG_MAX_JOINTS]; /* > 0 for every joint of the robot */
} ig_surface_desc;

/* The shipped surface of robot d (matched by name: "panda", "panda_hand",
 * "iiwa14", "ur5e"), NULL if there is none (then the default along the
 * skeleton applies). */
const ig_surface_desc *ig_surface_find(const ig_robot_desc *d);

#endif
