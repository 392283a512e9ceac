/* ig_assert: see ig_assert.h. One static record; no I/O. */
#include "models/core/ig_assert.h"

#include <stddef.h>

static ig_assert_record g_record = {NULL, 0u, 0u};

void ig_assert_fail(const char *file, uint32_t line)
{
    if (g_record.count == 0u) {
        g_record.file = file;
        g_record.line = line;
    }
    if (g_record.count < 0xFFFFFFFFu) {
        g_record.count++;
    }
}

bool ig_assert_failed(void)
{
    return g_record.count != 0u;
}

const ig_assert_record *ig_assert_get(void)
{
    return &g_record;
}

void ig_assert_reset(void)
{
    g_record.file = NULL;
    g_record.line = 0u;
    g_record.count = 0u;
}
