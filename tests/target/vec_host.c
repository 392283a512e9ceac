/* The host side of the vectors: the same suites, printed to stdout. */
#include "tests/target/ig_vec.h"

#include <stdio.h>

void ig_vec_write(const char *text)
{
    fputs(text, stdout);
}

int main(void)
{
    ig_vec_run_all();
    puts("vectors done");
    return 0;
}
