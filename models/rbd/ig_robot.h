/* ig_robot: const descriptions of serial robot arms (freestanding).
 *
 * A description is plain data, kept simple enough that a generator (the
 * URDF importer, `ig-sim urdf2c`) can write it out as a C initializer.
 * Every number in a shipped description carries its source next to it
 * (models/rbd/robots/ig_robot_*.c). Values are in SI units, in double precision;
 * models/rbd/ig_rbd.h turns a description into a model of either precision.
 *
 * Frames follow the URDF convention:
 *   - the base frame is the frame of the fixed base link (link 0), z up for
 *     the shipped arms;
 *   - joint i's frame = parent link frame * Trans(origin_xyz_m) *
 *     Rot(origin_rpy_rad), with Rot(r, p, y) = Rz(y) * Ry(p) * Rx(r);
 *   - the child link frame = joint frame * Rot(axis, q) (revolute) or
 *     joint frame * Trans(axis * q) (prismatic);
 *   - the parent of joint 0 is the base; the parent of joint i > 0 is the
 *     child link of joint i - 1 (a serial chain, no branches);
 *   - the flange frame = last link frame * Trans(flange_xyz_m) *
 *     Rot(flange_rpy_rad).
 * The fixed base link's own inertia never enters the mass matrix, so it is
 * not described. */
#ifndef IG_ROBOT_H
#define IG_ROBOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define IG_MAX_JOINTS 7
#define IG_MAX_POINTS 4
/* ig_point_desc.link value: the point is given in the flange frame (and
 * moves with the last link; the fixed tool and the payload live there). */
#define IG_LINK_FLANGE 0xFF

typedef enum {
    IG_JOINT_REVOLUTE = 0,
    IG_JOINT_PRISMATIC = 1
} ig_joint_type;

/* Rigid-body inertial parameters. */
typedef struct {
    double mass_kg;         /* >= 0 */
    double com_m[3];        /* centre of mass in the link (or flange) frame */
    double inertia_kgm2[6]; /* Ixx Iyy Izz Ixy Ixz Iyz about the COM, axes of the link frame
                               (URDF <inertia> convention: Ixy is the tensor entry, i.e.
                               -sum(m x y)); must be a physical tensor (see ig_rbd_model_init) */
} ig_inertial;

typedef struct {
    const char *name;
    ig_joint_type type;
    double origin_xyz_m[3];   /* parent link frame -> joint frame, translation */
    double origin_rpy_rad[3]; /* parent link frame -> joint frame, URDF roll-pitch-yaw */
    double axis[3];           /* joint axis in the joint frame; unit length (+-1e-3, renormalised) */
    double pos_min;           /* position limits, rad or m, pos_min < pos_max */
    double pos_max;
    double vel_max;           /* speed limit, rad/s or m/s, > 0 */
    double rotor_inertia_kgm2; /* J_rotor * N^2 (kg m^2, or kg for a prismatic joint), >= 0:
                                  added to M's diagonal */
    ig_inertial link;         /* the child link, in the child link frame */
} ig_joint_desc;

/* A monitored point: a place of the arm that may touch a person. */
typedef struct {
    const char *name;   /* "tcp", "flange", "wrist", "elbow", ... (unique within a robot) */
    uint8_t link;       /* index of the joint whose child link carries the point, or IG_LINK_FLANGE */
    double offset_m[3]; /* position in that link's frame (or the flange frame) */
    double radius_m;    /* contact radius: the sphere about the point that encloses the
                           housing there (> 0; larger is the conservative choice) */
} ig_point_desc;

typedef struct {
    const char *name;   /* registry name, e.g. "panda" */
    const char *source; /* one line: where the numbers come from */
    uint8_t n_joints;   /* 1..IG_MAX_JOINTS */
    ig_joint_desc joints[IG_MAX_JOINTS];
    double flange_xyz_m[3];   /* last link frame -> flange frame */
    double flange_rpy_rad[3];
    uint8_t n_points;   /* 1..IG_MAX_POINTS */
    ig_point_desc points[IG_MAX_POINTS];
    bool has_tool;      /* a fixed tool (e.g. the Franka hand) is mounted */
    ig_inertial tool;   /* the fixed tool, in the flange frame (ignored unless has_tool) */
} ig_robot_desc;

/* The shipped descriptions: "panda", "panda_hand", "iiwa14", "ur5e",
 * "test_1link", "test_2link", "test_kr6". Returns NULL for NULL or an
 * unknown name (exact, case-sensitive match). */
const ig_robot_desc *ig_robot_find(const char *name);
/* Number of shipped descriptions. */
size_t ig_robot_count(void);
/* The i-th shipped description (registry order), NULL if i >= ig_robot_count(). */
const ig_robot_desc *ig_robot_at(size_t i);

#endif
