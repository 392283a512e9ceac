/* ig_robot: the registry of shipped descriptions (freestanding). */
#include "models/rbd/ig_robot.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#include <stddef.h>

static const ig_robot_desc *const k_robots[] = { // cppcheck-suppress misra-c2012-9.3 ; every element is initialised (cppcheck 2.10 false positive on arrays of pointers to const)
    &ig_robot_desc_panda,      &ig_robot_desc_panda_hand, &ig_robot_desc_iiwa14,    &ig_robot_desc_ur5e,
    &ig_robot_desc_test_1link, &ig_robot_desc_test_2link, &ig_robot_desc_test_kr6,
};

#define ROBOT_COUNT (sizeof k_robots / sizeof k_robots[0])
/* Names longer than this are not ours (bounds the comparison loop). */
#define NAME_MAX_CHARS 64u

static bool names_equal(const char *a, const char *b)
{
    for (size_t i = 0u; i < (size_t)NAME_MAX_CHARS; i++) {
        if (a[i] != b[i]) {
            return false;
        }
        if (a[i] == '\0') {
            return true;
        }
    }
    return false;
}

const ig_robot_desc *ig_robot_find(const char *name)
{
    if (name == NULL) {
        return NULL;
    }
    for (size_t i = 0u; i < ROBOT_COUNT; i++) {
        if (names_equal(k_robots[i]->name, name)) {
            return k_robots[i];
        }
    }
    return NULL;
}

size_t ig_robot_count(void)
{
    return ROBOT_COUNT;
}

const ig_robot_desc *ig_robot_at(size_t i)
{
    return (i < ROBOT_COUNT) ? k_robots[i] : NULL;
}
