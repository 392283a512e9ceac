#!/bin/bash
# run_qemu.sh IMAGE [TIMEOUT_S]: runs a Cortex-M4F test image (built by the
# qemu_image macro of tests/target/module.mk) on qemu's ARM MPS2 AN386 board,
# prints what the image writes through semihosting and returns the image's
# exit status (124 when the timeout, default 60 s, expired). Semihosting
# output (qemu writes it to stderr) goes to stdout.
#
# -icount shift=0: the virtual clock advances exactly 1 ns per executed
# instruction, so the board's 25 MHz timers count one tick per 40
# instructions (the instruction counter of tests/target/ig_target.h);
# sleep=off,align=off keep virtual time independent of the host's speed.
set -uo pipefail
if [ $# -lt 1 ] || [ ! -f "$1" ]; then
    echo "usage: $0 IMAGE.elf [TIMEOUT_S]   (image '${1:-}' not found)" >&2
    exit 2
fi
image="$1"
tmo="${2:-${IG_QEMU_TIMEOUT:-60}}"
exec timeout --kill-after=5 "$tmo" qemu-system-arm -M mps2-an386 -cpu cortex-m4 \
    -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native \
    -icount shift=0,align=off,sleep=off \
    -kernel "$image" </dev/null 2>&1
