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
 * tests/target/module.mk) so GCC does not turn these loops back into calls to
 * themselves. It is not part of libig (the host has its own libc); it is in
 * MCU_GATE_SRCS, so `make check` runs cppcheck MISRA and clang-tidy over it,
 * and the firmware checks (scripts in hal/stm32g4/) inspect the linked image.
 * The names and signatures are the C standard's (C99 7.21), hence no ig_
 * prefix; the MISRA deviations this forces (21.2, 8.14, 11.5) are justified
 * at each line and listed in docs/misra.md. */
#include <stddef.h>
#include <stdint.h>

void *memcpy(void *restrict dst, const void *restrict src, size_t n); // cppcheck-suppress [misra-c2012-8.14, misra-c2012-21.2] ; the C standard's memcpy, which GCC requires of a freestanding image, with its standard signature
void *memmove(void *dst, const void *src, size_t n); // cppcheck-suppress misra-c2012-21.2 ; the C standard's memmove, which GCC requires of a freestanding image
void *memset(void *dst, int c, size_t n); // cppcheck-suppress misra-c2012-21.2 ; the C standard's memset, which GCC requires of a freestanding image
int memcmp(const void *a, const void *b, size_t n); // cppcheck-suppress misra-c2012-21.2 ; the C standard's memcmp, which GCC requires of a freestanding image

void *memcpy(void *restrict dst, const void *restrict src, size_t n) // cppcheck-suppress misra-c2012-8.14 ; memcpy's standard signature (see its declaration)
{
    uint8_t *d = (uint8_t *)dst; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the copy is bytewise
    const uint8_t *s = (const uint8_t *)src; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the copy is bytewise
    for (size_t i = 0u; i < n; i++) {
        d[i] = s[i];
    }
    return dst;
}

void *memmove(void *dst, const void *src, size_t n)
{
    uint8_t *d = (uint8_t *)dst; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the copy is bytewise
    const uint8_t *s = (const uint8_t *)src; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the copy is bytewise
    /* the copy direction depends on which buffer lies lower; < on pointers
     * into different objects is undefined (rule 18.3), on their integer
     * values it is not */
    if ((uintptr_t)d < (uintptr_t)s) { // cppcheck-suppress misra-c2012-11.4 ; see the comment above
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
    uint8_t *d = (uint8_t *)dst; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the fill is bytewise
    for (size_t i = 0u; i < n; i++) {
        d[i] = (uint8_t)c;
    }
    return dst;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const uint8_t *x = (const uint8_t *)a; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the comparison is bytewise
    const uint8_t *y = (const uint8_t *)b; // cppcheck-suppress misra-c2012-11.5 ; the standard signature takes void *; the comparison is bytewise
    int r = 0;
    for (size_t i = 0u; (i < n) && (r == 0); i++) {
        r = (int)x[i] - (int)y[i];
    }
    return r;
}
