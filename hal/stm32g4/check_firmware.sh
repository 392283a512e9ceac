#!/bin/bash
# Build checks of the STM32G474 image (issue 6), run by `make test`
# (TEST_SCRIPTS) and `make bench` (with --bench, stdout carries only the
# bench lines, diagnostics go to stderr, and a failed build gives no figures):
#  1. `make firmware` builds build/stm32g4/impactguard.{elf,bin,hex};
#  2. no heap or stdio symbol in the image (arm-none-eabi-nm);
#  3. flash <= 128 KiB including the tables, RAM <= 32 KiB (arm-none-eabi-size;
#     the linker script's regions are the budget, so an overflow fails to link);
#  4. worst-case stack depth (hal/stm32g4/stack_depth.py: -fstack-usage frames
#     over the call graph of the linked image, see its header) within the
#     stack region of the linker script (STACK_SIZE, 8 KiB).
# Ends with "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/../.."
bench=0
[ "${1:-}" = "--bench" ] && bench=1
pass=0
fail=0
result() {
    [ $bench -eq 1 ] && return
    if [ "$2" -eq 0 ]; then echo "ok   $1"; pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi
}
elf=build/stm32g4/impactguard.elf
make -s --no-print-directory firmware >build/firmware-make.log 2>&1
rc=$?
if [ $rc -ne 0 ]; then
    if [ $bench -eq 1 ]; then
        # no figures of a stale image: the build's tail on stderr, exit 1
        tail -n 20 build/firmware-make.log >&2
        echo "check_firmware.sh: make firmware failed (exit $rc): no figures" >&2
        exit 1
    fi
    tail -n 20 build/firmware-make.log
fi
[ -f build/stm32g4/impactguard.bin ] && [ -f build/stm32g4/impactguard.hex ]
result "make firmware: impactguard.elf, .bin, .hex" $((rc | $?))
if [ ! -f "$elf" ]; then
    [ $bench -eq 1 ] && exit 1
    echo "$pass passed, $((fail + 3)) failed"
    exit 1
fi

forbidden='^(malloc|free|calloc|realloc|_malloc_r|_free_r|sbrk|_sbrk|_sbrk_r|brk|printf|fprintf|sprintf|snprintf|vprintf|vsnprintf|puts|putchar|fputs|fwrite|fopen|_write|_read|_open|_close|__sinit|_impure_ptr|__errno|abort|exit|_exit|atexit)$'
bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E "$forbidden" | tr '\n' ' ')
[ $bench -eq 1 ] || { [ -n "$bad" ] && echo "  forbidden symbols: $bad"; }
[ -z "$bad" ] && ! arm-none-eabi-objdump -h "$elf" | grep -qE '\.heap'
result "no heap or stdio symbols in the image (arm-none-eabi-nm)" $?

sz() { arm-none-eabi-size -A "$elf" | awk -v s="$1" '$1==s{print $2}'; }
flash=$(($(sz .isr_vector) + $(sz .text) + $(sz .ARM.exidx) + $(sz .data)))
ram=$(($(sz .data) + $(sz .bss) + $(sz .stack)))
[ $bench -eq 1 ] || echo "  flash $flash of 131072 bytes, RAM $ram of 32768 bytes (of which stack $(sz .stack))"
[ "$flash" -le 131072 ]
result "flash within 128 KiB (incl. the tables)" $?
[ "$ram" -le 32768 ]
result "RAM within 32 KiB" $?

out=$(python3 hal/stm32g4/stack_depth.py "$elf" build/arm)
rc=$?
[ $bench -eq 1 ] || echo "$out" | sed 's/^/  /'
stack=$(echo "$out" | awk '$1=="worst_case_stack_bytes"{print $2}')
budget=$(sz .stack)
[ $rc -eq 0 ] && [ -n "$stack" ] && [ "$stack" -le "$budget" ]
result "worst-case stack ${stack:-?} bytes within the ${budget}-byte stack (static, -fstack-usage over the call graph)" $?

echo "bench: firmware_flash_bytes $flash bytes"
echo "bench: firmware_ram_bytes $ram bytes"
[ -n "$stack" ] && echo "bench: firmware_stack_bytes $stack bytes"
if [ $bench -eq 1 ]; then
    [ -n "$stack" ] && exit 0
    echo "check_firmware.sh: stack_depth.py gave no worst-case stack (exit $rc)" >&2
    exit 1
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
