/* ig_urdf_collision: the capsule that contains a URDF <collision> shape
 * (host, double). `ig-sim urdf2c` turns every <cylinder>, <sphere> and <box>
 * of a link into one capsule (models/rbd/ig_surface.h: a segment [a, b]
 * plus a radius, every point within the radius of the segment) that
 * contains the shape, so the monitor never bounds less of the arm than the
 * URDF's collision outline.
 *
 * Frames: the shape sits in its collision frame (URDF: a cylinder's axis is
 * that frame's z, centred at its origin; a box is centred there, sides along
 * x y z); rot (row-major 3x3) and p place that frame in the link frame the
 * capsule is written in. a and b come out in the link frame.
 *
 * Guarantees (needs: finite sizes >= 0, rot a rotation, p finite): every
 * point of the shape lies within *radius of [a, b]. Radii are rounded up:
 * the exact containing radius plus IG_URDF_CAPSULE_MARGIN_M, then one ulp
 * up, which covers the rounding of a and b (a few ulp of coordinates of
 * metres, about 1e-15 m) and of the square root - the larger side. */
#ifndef IG_URDF_COLLISION_H
#define IG_URDF_COLLISION_H

/* (m) A project choice: 1 nm, far above the double rounding of the end
 * points of a capsule of an arm (coordinates below 100 m: < 1e-13 m). */
#define IG_URDF_CAPSULE_MARGIN_M 1.0e-9
/* (m) The largest capsule radius the monitor accepts (ig_rbd_surface_init,
 * models/rbd/ig_rbd_reflect_tmpl.h): a shape needing more is refused at
 * import, not at the monitor's start. */
#define IG_URDF_CAPSULE_RADIUS_MAX_M 1.0

/* A cylinder of the given radius and length (along z): the segment joining
 * its end-cap centres, the cylinder's radius. */
void ig_urdf_capsule_of_cylinder(double radius, double length, const double rot[9], const double p[3], double a[3],
                                 double b[3], double *radius_out);

/* A sphere: a zero-length capsule at its centre, its radius. */
void ig_urdf_capsule_of_sphere(double radius, const double rot[9], const double p[3], double a[3], double b[3],
                               double *radius_out);

/* A box of sides size[0..2] along x y z: the segment through the centre
 * along the longest side, as long as that side; radius half the diagonal
 * of the other two sides (the proof is beside the code). */
void ig_urdf_capsule_of_box(const double size[3], const double rot[9], const double p[3], double a[3], double b[3],
                            double *radius_out);

#endif
