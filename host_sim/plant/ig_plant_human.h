/* ig_plant_human: a seated human placed in the robot cell (host, double).
 *
 * The human is a set of body-region spheres (frontal bone, nasal bone,
 * larynx, sternum) given in a human frame whose origin is the H-point (hip
 * joint of the seated dummy) with x forward, y to the left, z up, placed in
 * the robot's base frame by the H-point's position and a yaw about base z.
 * A monitored point (a sphere of the robot description's radius) touches a
 * region when the spheres overlap. The geometry decides only *where* and
 * *when* the robot arrives; the contact itself is evaluated by the paper's
 * model at that instant (ig_plant_contact.h).
 *
 * Default human (ig_plant_human_default): a seated Hybrid III 50th-percentile
 * male facing the robot, H-point at (0.75, 0, -0.25) m in the base frame
 * (robot on a table about 0.25 m above the H-point), yaw 180 deg. Region
 * heights above the H-point: chest contact 0.36 m, the distance from the
 * H-point the paper uses (Park, Song, Haddadin, Sec. 4.1); nose, larynx and
 * forehead heights and every forward offset and radius are approximate
 * seated-dummy dimensions chosen for this simulator [unverified; they only
 * place the regions, they do not enter any force]. File format:
 * docs/simulator.md. */
#ifndef IG_PLANT_HUMAN_H
#define IG_PLANT_HUMAN_H

#include <stdbool.h>
#include <stddef.h>

#include "models/core/ig_body.h"
#include "models/core/ig_status.h"

typedef struct {
    bool enabled;
    double center_m[3]; /* human frame */
    double radius_m;    /* > 0 */
} ig_plant_body_region;

typedef struct {
    double h_point_m[3];         /* base frame */
    double yaw_rad;              /* human frame x axis rotated about base z */
    ig_contact_case contact;     /* free (seated, unconstrained) or clamped */
    ig_plant_body_region region[IG_REGION_COUNT];
} ig_plant_human;

void ig_plant_human_default(ig_plant_human *h);

/* Parses a human file (starts from the default; every line overrides one
 * thing). Errors name the file, line and field; *h untouched on error. */
ig_status ig_plant_human_parse(const char *text, size_t len, const char *file_name, ig_plant_human *h, char *err,
                               size_t err_len);
ig_status ig_plant_human_load(const char *path, ig_plant_human *h, char *err, size_t err_len);

/* Centre of region r in the base frame. */
void ig_plant_human_region_base(const ig_plant_human *h, ig_region r, double out_m[3]);

/* Which enabled region a sphere (centre p_m, radius_m, base frame) touches:
 * the one with the deepest overlap, or -1 if none. *gap_m (if not NULL) is
 * the smallest surface distance to any enabled region (< 0 = overlapping). */
int ig_plant_human_touch(const ig_plant_human *h, const double p_m[3], double radius_m, double *gap_m);

const char *ig_plant_region_name(ig_region r);

#endif
