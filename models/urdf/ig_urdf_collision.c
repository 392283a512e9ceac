/* ig_urdf_collision: containing capsules of URDF shapes (see the header). */
#include "models/urdf/ig_urdf_collision.h"

#include <math.h>
#include <stddef.h>

/* The containing radius r, rounded to the larger side (header). */
static double radius_up(double r)
{
    return nextafter(r + IG_URDF_CAPSULE_MARGIN_M, (double)INFINITY);
}

/* The segment from -half*e_k to +half*e_k of the collision frame, placed
 * in the link frame by (rot, p). */
static void axis_segment(size_t k, double half, const double rot[9], const double p[3], double a[3], double b[3])
{
    for (size_t i = 0u; i < 3u; i++) {
        const double col = rot[(i * 3u) + k]; /* rot * e_k */
        a[i] = p[i] - (half * col);
        b[i] = p[i] + (half * col);
    }
}

void ig_urdf_capsule_of_cylinder(double radius, double length, const double rot[9], const double p[3], double a[3],
                                 double b[3], double *radius_out)
{
    /* A point (x, y, z) of the cylinder has |z| <= length/2, so its nearest
     * point on the axis segment is (0, 0, z), at sqrt(x^2 + y^2) <= radius. */
    axis_segment(2u, 0.5 * length, rot, p, a, b);
    *radius_out = radius_up(radius);
}

void ig_urdf_capsule_of_sphere(double radius, const double rot[9], const double p[3], double a[3], double b[3],
                               double *radius_out)
{
    axis_segment(2u, 0.0, rot, p, a, b);
    *radius_out = radius_up(radius);
}

void ig_urdf_capsule_of_box(const double size[3], const double rot[9], const double p[3], double a[3], double b[3],
                            double *radius_out)
{
    size_t k = 0u;
    for (size_t i = 1u; i < 3u; i++) {
        if (size[i] > size[k]) {
            k = i;
        }
    }
    const size_t i1 = (k + 1u) % 3u;
    const size_t i2 = (k + 2u) % 3u;
    /* Containment: a point q of the box has |q_k| <= size[k]/2, so the point
     * q_k * e_k lies on the segment and is at distance
     * sqrt(q_i1^2 + q_i2^2) <= sqrt((size[i1]/2)^2 + (size[i2]/2)^2) from q:
     * the half diagonal of the cross-section bounds every point's distance.
     * (The longest side as the axis makes that cross-section the smallest.) */
    axis_segment(k, 0.5 * size[k], rot, p, a, b);
    *radius_out = radius_up(0.5 * sqrt((size[i1] * size[i1]) + (size[i2] * size[i2])));
}
