/* A canonical text dump of an ig_robot_desc (every number as a C99 hex
 * float, so two dumps are equal exactly when the descriptions are equal bit
 * for bit). Shared by test_urdf_roundtrip.c and the tiny program it
 * compiles around a generated description, so both sides print alike. */
#ifndef TEST_URDF_DUMP_H
#define TEST_URDF_DUMP_H

#include "models/rbd/ig_robot.h"

#include <stdio.h>

static void test_urdf_dump_inertial(FILE *f, const ig_inertial *in)
{
    fprintf(f, " m=%a c=%a,%a,%a I=", in->mass_kg, in->com_m[0], in->com_m[1], in->com_m[2]);
    for (int k = 0; k < 6; k++) {
        fprintf(f, "%a,", in->inertia_kgm2[k]);
    }
    fprintf(f, "\n");
}

static void test_urdf_dump(FILE *f, const ig_robot_desc *d)
{
    fprintf(f, "name=%s\nsource=%s\nn_joints=%u\n", d->name, d->source, (unsigned)d->n_joints);
    for (unsigned j = 0; j < d->n_joints; j++) {
        const ig_joint_desc *jd = &d->joints[j];
        fprintf(f, "joint %u %s type=%d xyz=%a,%a,%a rpy=%a,%a,%a axis=%a,%a,%a lim=%a,%a v=%a rotor=%a\n", j,
                jd->name, (int)jd->type, jd->origin_xyz_m[0], jd->origin_xyz_m[1], jd->origin_xyz_m[2],
                jd->origin_rpy_rad[0], jd->origin_rpy_rad[1], jd->origin_rpy_rad[2], jd->axis[0], jd->axis[1],
                jd->axis[2], jd->pos_min, jd->pos_max, jd->vel_max, jd->rotor_inertia_kgm2);
        test_urdf_dump_inertial(f, &jd->link);
    }
    fprintf(f, "flange xyz=%a,%a,%a rpy=%a,%a,%a\nn_points=%u\n", d->flange_xyz_m[0], d->flange_xyz_m[1],
            d->flange_xyz_m[2], d->flange_rpy_rad[0], d->flange_rpy_rad[1], d->flange_rpy_rad[2],
            (unsigned)d->n_points);
    for (unsigned p = 0; p < d->n_points; p++) {
        const ig_point_desc *pd = &d->points[p];
        fprintf(f, "point %u %s link=%u off=%a,%a,%a r=%a\n", p, pd->name, (unsigned)pd->link, pd->offset_m[0],
                pd->offset_m[1], pd->offset_m[2], pd->radius_m);
    }
    fprintf(f, "has_tool=%d", d->has_tool ? 1 : 0);
    test_urdf_dump_inertial(f, &d->tool);
}

#endif
