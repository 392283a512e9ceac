/* ig_rt: the minimal freestanding C runtime of the MCU images (firmware and
 * the qemu test images): memcpy, memset, memmove, memcmp.
 *
 * Why: the images link no libc (-nostdlib), but GCC may emit calls to these
 * four for struct copies and initialisers even in freestanding code (GCC
 * manual, "Standards": "GCC requires the freestanding environment provide
 * memcpy, memmove, memset and memcmp"). Byte loops, bounded by n: simple and
 * obviously correct; the monitor copies a few hundred bytes per cycle.
 *
 * This file is compiled with -fno-tree-loop-distribute-patterns (see
 * hal/stm32g4/module.mk) so GCC does not turn these loops back into calls to
 * themselves. It is not part of libig (the host has its own libc), and is not
 * in FS_SRCS, so the gates of scripts/check_gates.sh do not see it; the
 * firmware checks (scripts in hal/stm32g4/) inspect the linked image instead.
 * The names are the C standard's, hence no ig_ prefix. */
#include <stddef.h>
#include <stdint.h>

void *memcpy(void *restrict dst, const void *restrict src, size_t n);
void *memmove(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);
int memcmp(const void *a, const void *b, size_t n);

void *memcpy(void *restrict dst, const void *restrict src, size_t n)
{
    uint8_t *d = (uint8_t *)dst;
    const uint8_t *s = (const uint8_t *)src;
    for (size_t i = 0u; i < n; i++) {
        d[i] = s[i];
    }
    return dst;
}

void *memmove(void *dst, const void *src, size_t n)
{
    uint8_t *d = (uint8_t *)dst;
    const uint8_t *s = (const uint8_t *)src;
    if ((uintptr_t)d < (uintptr_t)s) {
        for (size_t i = 0u; i < n; i++) {
            d[i] = s[i];
        }
    } else {
        for (size_t i = n; i > 0u; i--) {
            d[i - 1u] = s[i - 1u];
        }
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    uint8_t *d = (uint8_t *)dst;
    for (size_t i = 0u; i < n; i++) {
        d[i] = (uint8_t)c;
    }
    return dst;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const uint8_t *x = (const uint8_t *)a;
    const uint8_t *y = (const uint8_t *)b;
    int r = 0;
    for (size_t i = 0u; (i < n) && (r == 0); i++) {
        r = (int)x[i] - (int)y[i];
    }
    return r;
}


