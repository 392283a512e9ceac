/* ig_urdf: a strict reader of the URDF subset a reflected-mass model needs,
 * turning a URDF file into an ig_robot_desc in memory (host only: libc, the
 * heap for the parse, no state between calls). ig_urdf_write.h writes the
 * result as a C description; `ig-sim urdf2c` is the command line over both.
 *
 * What is read (URDF as specified by ROS, wiki.ros.org/urdf/XML):
 *   <robot name>                 one, the document's root element
 *   <link name>                  <inertial> (at most one) with <origin xyz rpy>,
 *                                <mass value>, <inertia ixx ixy ixz iyy iyz izz>
 *   <joint name type>            type revolute, continuous, prismatic or fixed;
 *                                <parent link>, <child link>, <origin xyz rpy>,
 *                                <axis xyz> (default 1 0 0, as the URDF spec says),
 *                                <limit lower upper velocity effort>
 *   <collision name>             (any number per link) <origin xyz rpy>, <geometry>
 *                                with one of <cylinder radius length>,
 *                                <sphere radius>, <box size>, <mesh filename scale>
 * Ignored, with everything inside them: <visual>, <gazebo>,
 * <transmission>, <material> (top level), <ros2_control>, and in a joint
 * <dynamics>, <calibration>, <safety_controller>. Anything else is refused.
 *
 * Refused, each with the file, the line and the element (see ig_urdf_error):
 * malformed XML (mismatched tags, bad attributes, a DOCTYPE, entities other
 * than the five predefined ones and ASCII character references), xacro
 * (an xmlns:xacro namespace, any xacro:* element or attribute, "${" or "$("
 * in a value), unknown elements or attributes, a missing required element or
 * attribute, malformed or non-finite numbers (only plain decimal notation is
 * accepted: no hex, inf or nan), duplicate link or joint names, a joint that
 * names an unknown link, loops (a link with two parents, a cycle, or no root),
 * several root links, moving joints off the chain from the root to the tip
 * (branches, including a gripper's finger joints beyond the tip: make them
 * fixed in the URDF), a moving joint's child link without <inertial>, unknown
 * joint types (floating and planar too), mimic joints, lower >= upper,
 * velocity <= 0, a zero axis, non-physical inertia tensors (not positive
 * semi-definite, triangle inequality broken) and inertia inconsistent with
 * the mass (mass 0 with any non-zero entry, a radius of gyration beyond
 * IG_URDF_GYRATION_MAX_M), more than
 * IG_MAX_JOINTS moving joints on the chain, names longer than
 * IG_URDF_NAME_CAP - 1 characters, and a result that ig_rbd_model_init_d
 * refuses or whose mass matrix is not positive definite at the middle of the
 * joint ranges.
 *
 * How the chain becomes a description:
 *   - the root is the one link that is no joint's child; the tip is the
 *     --tip link, or by default: descend from the root, at each link into
 *     the one child joint whose subtree holds a moving joint; where no child
 *     subtree moves, keep descending while the link has exactly one child
 *     joint; the tip is the link where this stops. Two moving subtrees at
 *     one link are a branch and are refused (name a --tip);
 *   - each moving joint on the path becomes one ig_joint_desc; fixed joints
 *     on the path are composed into the next moving joint's origin (before
 *     the first: into joint 0's), and after the last moving joint into the
 *     flange transform (flange frame = tip link frame);
 *   - every link rigidly attached to a moving link (by fixed joints, on the
 *     path or in side branches, including everything beyond the tip) is
 *     merged into that moving link's inertial: rotated into its frame and
 *     combined with the parallel-axis theorem (links without <inertial>
 *     are massless). Links before the first moving joint are the fixed base
 *     and do not enter the mass matrix;
 *   - continuous joints become revolute joints limited to +-IG_URDF_CONTINUOUS_LIMIT_RAD;
 *   - rotor inertia is 0: URDF does not carry it. [U] That is not
 *     conservative for geared arms (see models/rbd/robots/ig_robot_iiwa14.c):
 *     edit the generated file when the drive-side inertia is known;
 *   - monitored points: the --point options if given; else the defaults
 *     (the rule the shipped arms follow): "flange" at the tip frame's origin;
 *     for n >= 3 moving joints "wrist" at the origin of the child link of
 *     moving joint n-2 (0-based; joint 6 of a 7-axis arm, wrist 2 of a
 *     6-axis arm); for n >= 4 "elbow" at the origin of the child link of
 *     moving joint (n-1)/2 (joint 4 of a 7-axis arm, the UR elbow), each
 *     with radius IG_URDF_DEFAULT_RADIUS_M;
 *   - the surface (models/rbd/ig_surface.h), per moving link in joint order,
 *     from the <collision> elements of the link and of every link merged
 *     into it (in document order; ig_urdf_collision.h): a cylinder -> the
 *     capsule on its axis between its end-cap centres with its radius; a
 *     sphere -> a zero-length capsule; a box -> the capsule along its
 *     longest side with half the diagonal of the other two as radius; each
 *     radius rounded up, so every capsule contains its shape. A <mesh> has
 *     no geometry in the URDF (its bounding capsule would need the mesh
 *     file): its moving link gets the skeleton default capsule, and the
 *     link is listed in mesh_links (urdf2c prints a note). A moving link
 *     with no <collision> at all gets the skeleton default: the segment
 *     from its joint origin to the next joint origin (the last link: to the
 *     flange), radius IG_SURFACE_DEFAULT_RADIUS_M. Capsule names: "LINK:K"
 *     (K-th shape of URDF link LINK), a default one the joint's name.
 *     Refused: more than IG_MAX_CAPSULES capsules (IG_E_RANGE, naming the
 *     link and its <collision>), a capsule radius beyond
 *     IG_URDF_CAPSULE_RADIUS_MAX_M (IG_E_RANGE: the monitor's limit),
 *     negative sizes (IG_E_FORMAT, the element's line), a <geometry>
 *     without exactly one shape, duplicate names; the surface passes
 *     ig_rbd_surface_init as the monitor will apply it.
 * The result is validated with ig_rbd_model_init_d before it is returned.
 *
 * Bounds (any input, including hostile ones, is parsed in bounded time and
 * memory): IG_URDF_MAX_BYTES of text, IG_URDF_MAX_ELEMENTS elements,
 * IG_URDF_MAX_DEPTH nesting, IG_URDF_MAX_ATTRS attributes per element. */
#ifndef IG_URDF_H
#define IG_URDF_H

#include "models/core/ig_status.h"
#include "models/rbd/ig_robot.h"
#include "models/rbd/ig_surface.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define IG_URDF_MAX_BYTES (8u * 1024u * 1024u)
#define IG_URDF_MAX_ELEMENTS 20000u
#define IG_URDF_MAX_DEPTH 64u
#define IG_URDF_MAX_ATTRS 32u
/* Capacity of every stored name, including the terminating NUL. */
#define IG_URDF_NAME_CAP 64u
/* Position range given to a continuous joint (rad). [U] A project choice:
 * two full turns either way; a reading beyond it makes ig_rbd_update refuse
 * the configuration, which ends in the monitor's stop (the safe side). */
#define IG_URDF_CONTINUOUS_LIMIT_RAD (4.0 * 3.14159265358979323846)
/* Contact radius of the default monitored points (m). [U] A project choice
 * with no source: the largest radius of the shipped arms' points (the Panda
 * hand, 0.10 m); a larger radius is the conservative side. */
#define IG_URDF_DEFAULT_RADIUS_M 0.10
/* Largest radius of gyration sqrt(I/m) a link's principal moment may need
 * (m): an inertia beyond it is inconsistent with the link's mass (mass 0
 * with any non-zero inertia entry is refused as well). */
#define IG_URDF_GYRATION_MAX_M 10.0
/* Mesh-collision links remembered for the note (the count is exact). */
#define IG_URDF_MAX_MESH_NOTES 16u

/* Why a file was refused: formatted by ig_urdf_error_format as
 * "FILE:LINE: <ELEMENT>: MESSAGE" (line 0 when no line applies, e.g. an
 * unreadable file). */
typedef struct {
    char file[256];
    uint32_t line;
    char element[IG_URDF_NAME_CAP]; /* the element's tag ("joint", "limit", ...), "" if none */
    char message[384];
} ig_urdf_error;

/* One --point option: NAME:LINK:x,y,z:radius (offset in the URDF link's frame). */
typedef struct {
    char name[IG_URDF_NAME_CAP];
    char link[IG_URDF_NAME_CAP];
    double offset_m[3];
    double radius_m;
} ig_urdf_point_option;

typedef struct {
    const char *name;     /* registry name of the description: a C identifier [a-z_][a-z0-9_]*,
                             at most IG_URDF_NAME_CAP - 1 characters */
    const char *tip_link; /* NULL: the default rule above */
    uint8_t n_points;     /* 0: the default points; else 1..IG_MAX_POINTS */
    ig_urdf_point_option points[IG_MAX_POINTS];
} ig_urdf_options;

/* A description built from a URDF, with the storage its strings point into.
 * desc's pointers point into this struct: do not copy it by value (use it
 * where it was loaded), and keep it alive as long as a model made from it. */
typedef struct {
    ig_robot_desc desc;
    char name[IG_URDF_NAME_CAP];
    char source[512];
    char joint_names[IG_MAX_JOINTS][IG_URDF_NAME_CAP];
    char point_names[IG_MAX_POINTS][IG_URDF_NAME_CAP];
    /* provenance, for the generated file's comments */
    char file[256];                                   /* the URDF file as named by the caller */
    char robot_name[IG_URDF_NAME_CAP];                /* <robot name> */
    char root_link[IG_URDF_NAME_CAP];
    char tip_link[IG_URDF_NAME_CAP];
    char child_links[IG_MAX_JOINTS][IG_URDF_NAME_CAP]; /* URDF child link of each moving joint */
    uint32_t joint_lines[IG_MAX_JOINTS];              /* line of each moving joint's element */
    char point_links[IG_MAX_POINTS][IG_URDF_NAME_CAP]; /* URDF link each point was given on */
    bool default_points;
    uint32_t n_merged_links;    /* links merged into a moving link (fixed joints) */
    uint32_t n_fixed_on_path;   /* fixed joints composed into origins or the flange */
    uint32_t n_continuous;      /* continuous joints given IG_URDF_CONTINUOUS_LIMIT_RAD */
    /* the surface (rules above); capsules[k].name points into capsule_names */
    uint8_t n_capsules;                                   /* 1..IG_MAX_CAPSULES */
    ig_capsule_desc capsules[IG_MAX_CAPSULES];
    char capsule_names[IG_MAX_CAPSULES][IG_URDF_NAME_CAP];
    char capsule_links[IG_MAX_CAPSULES][IG_URDF_NAME_CAP]; /* URDF link of the shape (default: the moving link) */
    const char *capsule_shapes[IG_MAX_CAPSULES];           /* "cylinder", "sphere", "box" or "skeleton default" */
    uint32_t capsule_lines[IG_MAX_CAPSULES];              /* line of the <collision>; 0 for a default */
    uint32_t n_mesh_links;                                /* <mesh> collisions (each noted) */
    char mesh_links[IG_URDF_MAX_MESH_NOTES][IG_URDF_NAME_CAP]; /* the first IG_URDF_MAX_MESH_NOTES of them */
    uint32_t mesh_lines[IG_URDF_MAX_MESH_NOTES];
} ig_urdf_robot;

/* Parses NAME:LINK:x,y,z:radius (LINK may itself contain ':'; the offset
 * and radius are the last two fields; radius > 0 and finite, offsets
 * finite, |offset| <= 10 m). Returns IG_OK or IG_E_FORMAT / IG_E_RANGE
 * (*out written only on IG_OK). */
ig_status ig_urdf_parse_point_option(const char *text, ig_urdf_point_option *out);

/* Builds a description from URDF text[0..len-1] (need not be NUL-terminated).
 * file_label names the input in error messages and in desc.source.
 * Returns IG_OK with *out filled; or, with *err filled (out untouched):
 * IG_E_ARG (a NULL argument, a bad options->name), IG_E_FORMAT (malformed
 * XML or URDF, xacro, unknown elements), IG_E_UNSUPPORTED (valid URDF we do
 * not handle: branches, mimic, floating/planar, too many joints),
 * IG_E_CONFIG (a description ig_rbd refuses), IG_E_RANGE (too large). */
ig_status ig_urdf_parse_mem(const char *text, size_t len, const char *file_label, const ig_urdf_options *opt,
                            ig_urdf_robot *out, ig_urdf_error *err);

/* The same for a file (read whole, at most IG_URDF_MAX_BYTES); IG_E_IO
 * when it cannot be read. */
ig_status ig_urdf_load_file(const char *path, const ig_urdf_options *opt, ig_urdf_robot *out,
                            ig_urdf_error *err);

/* "FILE:LINE: <ELEMENT>: MESSAGE" (one line, no newline) into buf; truncated
 * to cap - 1 characters. */
void ig_urdf_error_format(const ig_urdf_error *e, char *buf, size_t cap);

#endif
