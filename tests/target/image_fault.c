/* Framework check: a fault (a load from an address with nothing mapped, a
 * BusFault escalated to HardFault) ends the image with status 3 through the
 * fault handler of ig_target.c, instead of hanging until the timeout. */
#include "tests/target/ig_target.h"

#include <stdint.h>

int main(void)
{
    /* 0xF0000000: unmapped on the AN386 (ARM AN386 memory map) */
    volatile uint32_t *nowhere = (volatile uint32_t *)0xF0000000u;
    ig_target_puts("reading unmapped memory\n");
    return (int)*nowhere;
}
