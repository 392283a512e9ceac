/* ig_assert: assertions that end in the safe state, never in abort().
 *
 * IG_ASSERT(cond) records the first failing file and line in a global
 * record when cond is false; the monitor reads ig_assert_failed() every
 * step and, if set, asserts the stop output at once (stop category 0).
 * The check costs one branch; it is never compiled out. Freestanding. */
#ifndef IG_ASSERT_H
#define IG_ASSERT_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    const char *file;  /* first failed assertion: source file (NULL if none) */
    uint32_t line;     /* and line */
    uint32_t count;    /* total failed assertions since reset */
} ig_assert_record;

void ig_assert_fail(const char *file, uint32_t line);
bool ig_assert_failed(void);
const ig_assert_record *ig_assert_get(void);
/* Clears the record; only for tests and for a reset at standstill. */
void ig_assert_reset(void);

#define IG_ASSERT(cond)                                   \
    do {                                                  \
        if (!(cond)) {                                    \
            ig_assert_fail(__FILE__, (uint32_t)__LINE__); \
        }                                                 \
    } while (0)

#endif
