/* ig_surface: the registry of shipped surfaces (freestanding); the data
 * are in models/rbd/robots/ig_surface_shipped.c. */
#include "models/rbd/ig_surface.h"

#include "models/rbd/robots/ig_robots_shipped.h"

#include <stddef.h>

/* exact, case-sensitive name match without libc */
static int same_name(const char *a, const char *b)
{
    if ((a == NULL) || (b == NULL)) {
        return 0;
    }
    for (uint32_t i = 0u; i < 64u; i++) {
        if (a[i] != b[i]) {
            return 0;
        }
        if (a[i] == '\0') {
            return 1;
        }
    }
    return 0;
}

const ig_surface_desc *ig_surface_find(const ig_robot_desc *d)
{
    static const ig_surface_desc *const k_surfaces[] = { // cppcheck-suppress misra-c2012-9.3 ; every element is initialised (cppcheck 2.10 false positive on arrays of pointers to const)
        &ig_surface_desc_panda, &ig_surface_desc_panda_hand, &ig_surface_desc_iiwa14, &ig_surface_desc_ur5e};
    const ig_surface_desc *found = NULL;
    if (d != NULL) {
        for (uint32_t i = 0u; i < (uint32_t)(sizeof k_surfaces / sizeof k_surfaces[0]); i++) {
            if ((found == NULL) && (same_name(d->name, k_surfaces[i]->robot) != 0)) {
                found = k_surfaces[i];
            }
        }
    }
    return found;
}
