/* The shipped robot descriptions (models/rbd/robots/ig_robot_*.c), for the registry
 * in models/rbd/ig_robot.c. Users find them by name with ig_robot_find(). */
#ifndef IG_ROBOTS_SHIPPED_H
#define IG_ROBOTS_SHIPPED_H

#include "models/rbd/ig_robot.h"
#include "models/rbd/ig_surface.h"

extern const ig_robot_desc ig_robot_desc_panda;
extern const ig_robot_desc ig_robot_desc_panda_hand;
extern const ig_robot_desc ig_robot_desc_iiwa14;
extern const ig_robot_desc ig_robot_desc_ur5e;
extern const ig_robot_desc ig_robot_desc_test_1link;
extern const ig_robot_desc ig_robot_desc_test_2link;
extern const ig_robot_desc ig_robot_desc_test_kr6;

/* their surfaces (models/rbd/robots/ig_surface_shipped.c), found by
 * ig_surface_find() (models/rbd/ig_surface.c) */
extern const ig_surface_desc ig_surface_desc_panda;
extern const ig_surface_desc ig_surface_desc_panda_hand;
extern const ig_surface_desc ig_surface_desc_iiwa14;
extern const ig_surface_desc ig_surface_desc_ur5e;

#endif
