/* Framework check: the image's exit status reaches the shell (main returns
 * 7, run_qemu.sh must return 7). */
#include "tests/target/ig_target.h"

int main(void)
{
    ig_target_puts("returning 7\n");
    return 7;
}
