#!/bin/bash
# Suite: the qemu test-image framework itself (tests/target). Builds the
# framework images, runs them under qemu-system-arm -M mps2-an386 and checks
# the output, the exit status, the fault path and the instruction counter
# (image_selftest.c). Ends with "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/../.."
pass=0
fail=0
result() { # NAME OK
    if [ "$2" -eq 0 ]; then echo "ok   $1"; pass=$((pass + 1)); else echo "FAIL $1"; fail=$((fail + 1)); fi
}
imgs="build/target/target_selftest.elf build/target/target_exitcode.elf build/target/target_fault.elf"
make -s --no-print-directory $imgs >build/target-selftest-make.log 2>&1
rc=$?
[ $rc -eq 0 ] || tail -n 20 build/target-selftest-make.log
result "framework images build (arm-none-eabi-gcc, Cortex-M4F hard float)" $rc

out=$(tests/target/run_qemu.sh build/target/target_selftest.elf 30)
rc=$?
echo "$out" | sed 's/^/  | /'
last=$(echo "$out" | tail -n 1)
[ $rc -eq 0 ] && [ "$last" = "6 passed, 0 failed" ]
result "self-test image: output, .data/.bss, FPU, instruction counter, stack mark (exit $rc)" $?

out=$(tests/target/run_qemu.sh build/target/target_exitcode.elf 30)
rc=$?
[ $rc -eq 7 ] && [ "$out" = "returning 7" ]
result "image exit status reaches the shell (expected 7, got $rc)" $?

out=$(tests/target/run_qemu.sh build/target/target_fault.elf 30)
rc=$?
echo "$out" | sed 's/^/  | /'
[ $rc -eq 3 ] && echo "$out" | grep -q '^target: unexpected exception 3$'
result "a fault ends the image with status 3 (HardFault), got $rc" $?

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
