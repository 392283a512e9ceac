#!/bin/bash
# Build checks of the STM32G474 image (issue 6), run by `make test`
# (TEST_SCRIPTS) and `make bench` (with --bench, stdout carries only the
# bench lines, diagnostics go to stderr, and a failed build gives no figures):
#  1. `make firmware` builds build/stm32g4/impactguard.{elf,bin,hex};
#  2. no heap or stdio symbol in the image (arm-none-eabi-nm);
#  3. flash <= 128 KiB including the tables, RAM <= 32 KiB (arm-none-eabi-size;
#     the linker script's regions are the budget, so an overflow fails to link)
#     with the margins printed;
#  4. worst-case stack depth (hal/stm32g4/stack_depth.py: -fstack-usage frames
#     over the call graph of the linked image, see its header) within the
#     stack region of the linker script (STACK_SIZE, 8 KiB).
# Checks 2-4 run for both images: build/stm32g4/impactguard.elf (one bus) and
# build/stm32g4/impactguard_gateway.elf (the CiA 402 gateway, two FDCAN
# instances; the same linker script and budget).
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

# checks 2-4 of one image: check_image ELF LABEL BENCH_PREFIX SU_DIR... (sets
# stack; the -fstack-usage files of the image's objects: the gateway's own
# objects are in build/arm-gw, firmware/targets/stm32g4/module.mk)
check_image() {
    local elf="$1" label="$2" pfx="$3"
    shift 3
    local forbidden='^(malloc|free|calloc|realloc|_malloc_r|_free_r|sbrk|_sbrk|_sbrk_r|brk|printf|fprintf|sprintf|snprintf|vprintf|vsnprintf|puts|putchar|fputs|fwrite|fopen|_write|_read|_open|_close|__sinit|_impure_ptr|__errno|abort|exit|_exit|atexit)$'
    local bad
    bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E "$forbidden" | tr '\n' ' ')
    [ $bench -eq 1 ] || { [ -n "$bad" ] && echo "  forbidden symbols: $bad"; }
    [ -z "$bad" ] && ! arm-none-eabi-objdump -h "$elf" | grep -qE '\.heap'
    result "${label}no heap or stdio symbols in the image (arm-none-eabi-nm)" $?

    sz() { arm-none-eabi-size -A "$elf" | awk -v s="$1" '$1==s{print $2}'; }
    local flash ram out rc budget
    flash=$(($(sz .isr_vector) + $(sz .ig_build_info) + $(sz .text) + $(sz .ARM.exidx) + $(sz .data)))
    ram=$(($(sz .data) + $(sz .bss) + $(sz .stack)))
    [ $bench -eq 1 ] || echo "  ${label}flash $flash of 131072 bytes (margin $((131072 - flash))), RAM $ram of 32768 bytes (margin $((32768 - ram)); of which stack $(sz .stack))"
    [ "$flash" -le 131072 ]
    result "${label}flash within 128 KiB (incl. the tables)" $?
    [ "$ram" -le 32768 ]
    result "${label}RAM within 32 KiB" $?

    out=$(python3 hal/stm32g4/stack_depth.py "$elf" "$@")
    rc=$?
    [ $bench -eq 1 ] || echo "$out" | sed 's/^/  /'
    stack=$(echo "$out" | awk '$1=="worst_case_stack_bytes"{print $2}')
    budget=$(sz .stack)
    [ $rc -eq 0 ] && [ -n "$stack" ] && [ "$stack" -le "$budget" ]
    result "${label}worst-case stack ${stack:-?} bytes within the ${budget}-byte stack (static, -fstack-usage over the call graph)" $?
    stack_rc=$rc
    bench_lines+="bench: ${pfx}_flash_bytes $flash bytes"$'\n'"bench: ${pfx}_ram_bytes $ram bytes"$'\n'
    [ -n "$stack" ] && bench_lines+="bench: ${pfx}_stack_bytes $stack bytes"$'\n'
}
bench_lines=""
stack_ok=1
check_image "$elf" "" firmware build/arm
[ -n "$stack" ] || stack_ok=0
rc=$stack_rc
# the CiA 402 gateway image (two FDCAN instances), the same budget and linker script
gw=build/stm32g4/impactguard_gateway.elf
if [ -f "$gw" ]; then
    check_image "$gw" "gateway image: " firmware_gateway build/arm-gw build/arm
    [ -n "$stack" ] || stack_ok=0
else
    result "gateway image: build/stm32g4/impactguard_gateway.elf built" 1
fi

if [ $bench -eq 0 ]; then
    # 5. the image carries its robot, rate and build ID (.ig_build_info, read
    #    from the .elf); another robot/rate gives another image; an unknown
    #    robot is an error naming the known ones (issue 15)
    info() { arm-none-eabi-objcopy -O binary -j .ig_build_info "$1" /dev/stdout 2>/dev/null | tr -d '\0'; }
    i0=$(info "$elf")
    echo "  image: $i0"
    [[ "$i0" =~ ^impactguard\ robot=panda\ rate_hz=1000\ build_id=0x[0-9a-f]{8}$ ]]
    result "the image names its robot, rate and build ID (.ig_build_info: $i0)" $?
    m0=$(md5sum <build/stm32g4/impactguard.bin)
    make -s --no-print-directory firmware FW_ROBOT=iiwa14 FW_RATE_HZ=500 >build/firmware-make-iiwa.log 2>&1
    rc=$?
    i1=$(info "$elf")
    m1=$(md5sum <build/stm32g4/impactguard.bin)
    [ $rc -eq 0 ] && [[ "$i1" =~ ^impactguard\ robot=iiwa14\ rate_hz=500\ build_id=0x[0-9a-f]{8}$ ]] && [ "$m1" != "$m0" ] &&
        [ "${i1##*build_id=}" != "${i0##*build_id=}" ]
    result "make firmware FW_ROBOT=iiwa14 FW_RATE_HZ=500 rebuilds: $i1 (another .bin, another build ID)" $?
    msg=$(make -s --no-print-directory firmware FW_ROBOT=bogus 2>&1)
    rc=$?
    [ $rc -ne 0 ] && echo "$msg" | grep -q 'FW_ROBOT=bogus is not a known robot; known robots: .*panda' &&
        echo "$msg" | grep -q iiwa14
    result "make firmware FW_ROBOT=bogus fails (exit $rc) and lists the known robots" $?
    make -s --no-print-directory firmware >>build/firmware-make.log 2>&1
    rc=$?
    [ $rc -eq 0 ] && [ "$(info "$elf")" = "$i0" ] && [ "$(md5sum <build/stm32g4/impactguard.bin)" = "$m0" ]
    result "back to the default configuration: the same image as before (same build ID and md5)" $?
fi
printf "%s" "$bench_lines"
if [ $bench -eq 1 ]; then
    [ $stack_ok -eq 1 ] && exit 0
    echo "check_firmware.sh: stack_depth.py gave no worst-case stack (exit $rc)" >&2
    exit 1
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
