/* The Cortex-M4F image of the vectors (qemu): prints every vector line, then
 * the instruction counts ("icount NAME VALUE", see tests/target/ig_target.h
 * for the method) and the stack high-water mark. */
#include "models/core/ig_math.h"
#include "tests/target/ig_target.h"
#include "tests/target/ig_vec.h"

#include <stdint.h>

void ig_vec_write(const char *text)
{
    ig_target_puts(text);
}

void ig_vec_count(void); /* vec_count_*.c: the instruction counts */

static volatile float sink_f;
static volatile float arg_f = 0.7f;

static void count_sincos(void *ctx)
{
    float s;
    float c;
    (void)ctx;
    ig_sincos_f(arg_f, &s, &c);
    sink_f = s + c;
}

int main(void)
{
    ig_vec_run_all();
    ig_target_put_kv_u32("icount core_sincos_f", ig_target_count_instr(count_sincos, 0, 400u));
    ig_vec_count();
    ig_target_put_kv_u32("stack_used_bytes", ig_target_stack_used_bytes());
    ig_target_puts("vectors done\n");
    return 0;
}
