#!/bin/bash
# with_vcan.sh CMD ARGS...: run CMD with a working CAN FD capable vcan0.
#
# 1. If vcan0 already exists and is up on this machine, CMD runs directly.
# 2. Else, if this kernel can create a vcan (modprobe vcan; ip link add), it
#    creates vcan0 (mtu 72, CAN FD), runs CMD, and deletes vcan0 afterwards.
# 3. Else, if qemu-system-x86_64 and a Debian kernel (linux-image-amd64) are
#    installed, it boots that kernel under qemu (TCG; no KVM needed) with an
#    initramfs built at run time that mounts the host's / over 9p, chroots
#    into it, brings vcan0 up and runs CMD (tests/hil/vcan_qemu.sh). System
#    calls cost microseconds there, so the real-time pacing can run.
# 4. Else it boots the user-mode Linux kernel (linux.uml) with the host
#    filesystem as root (hostfs), loads can, can-raw, can-dev and vcan from
#    /usr/lib/uml/modules/<version>/, brings vcan0 up, runs CMD there in the
#    same working directory with the same environment, and powers off.
#
# CMD's stdout and stderr are printed (inside UML they go through files: the
# UML console is not the test's stdout) and CMD's exit status is returned.
# The wrapper never skips: if no way to get a vcan0 exists it prints one line
# saying why and returns 125; a boot that does not complete returns 124/125.
#
# Environment:
#   WITH_VCAN_MODE=auto|host|qemu|uml   force a path (default auto)
#   WITH_VCAN_TIMEOUT=SECONDS      limit for the whole run (default 1800)
#   WITH_VCAN_MEM=256M             UML/qemu guest memory (qemu default 512M)
#   WITH_VCAN_SMP=1                qemu guest vCPUs
#   WITH_VCAN_NICE=N               qemu: run the guest at niceness +N relative (root for N < 0)
#   WITH_VCAN_VERBOSE=1            print the UML console log as well
#   WITH_VCAN_STREAM=1             UML: show CMD's stdout while it runs (through
#                                  the UML console, which the host reads at once;
#                                  files on hostfs are written back late)
# Inside CMD, WITH_VCAN_ENV is "host", "qemu" or "uml" (which path was taken).
set -u

me="with_vcan.sh"
if [ $# -lt 1 ]; then
    echo "$me: usage: with_vcan.sh CMD [ARGS...] | with_vcan.sh --which" >&2
    exit 2
fi
mode="${WITH_VCAN_MODE:-auto}"
# the machine's load when the run began (inside qemu/UML /proc is the guest's)
export WITH_VCAN_HOST_LOAD="${WITH_VCAN_HOST_LOAD:-$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)}"
tmo="${WITH_VCAN_TIMEOUT:-1800}"
mem="${WITH_VCAN_MEM:-256M}"
case "$mode" in auto | host | qemu | uml) ;; *)
    echo "$me: WITH_VCAN_MODE must be auto, host, qemu or uml (got '$mode')" >&2
    exit 2
    ;;
esac

# --which: print the path a run would take (host, qemu or uml) and exit
if [ "$1" = --which ]; then
    if [ "$mode" != auto ]; then echo "$mode"; exit 0; fi
    if ip -details link show dev vcan0 2>/dev/null | grep -q vcan || { [ -d /sys/module/vcan ] || modprobe -n vcan 2>/dev/null; }; then
        echo host
    elif command -v qemu-system-x86_64 >/dev/null 2>&1 && ls /lib/modules/*/kernel/drivers/net/can/vcan.ko* >/dev/null 2>&1 &&
        ls /boot/vmlinuz-* >/dev/null 2>&1; then
        echo qemu
    else
        echo uml
    fi
    exit 0
fi

# ---- 1/2: the machine's own vcan ------------------------------------------
host_vcan_up() {
    ip link show dev vcan0 2>/dev/null | grep -q 'state \(UP\|UNKNOWN\)' &&
        ip -details link show dev vcan0 2>/dev/null | grep -q vcan
}
try_host() {
    if host_vcan_up; then
        WITH_VCAN_ENV=host exec "$@"
    fi
    command -v modprobe >/dev/null 2>&1 && modprobe vcan 2>/dev/null
    if ip link add dev vcan0 type vcan 2>/dev/null; then
        ip link set dev vcan0 mtu 72 2>/dev/null
        if ip link set dev vcan0 up 2>/dev/null; then
            WITH_VCAN_ENV=host timeout --kill-after=10 "$tmo" "$@"
            rc=$?
            ip link del dev vcan0 2>/dev/null
            exit "$rc"
        fi
        ip link del dev vcan0 2>/dev/null
    fi
    return 1
}
if [ "$mode" = auto ] || [ "$mode" = host ]; then
    try_host "$@"
    if [ "$mode" = host ]; then
        echo "$me: WITH_VCAN_MODE=host but this kernel has no usable vcan (modprobe vcan / ip link add failed)" >&2
        exit 125
    fi
fi

# ---- 3: Debian's kernel under qemu -------------------------------------------
qemu_ready() {
    command -v qemu-system-x86_64 >/dev/null 2>&1 || return 1
    local k
    for k in /boot/vmlinuz-*; do
        [ -r "$k" ] && [ -f "/lib/modules/${k#/boot/vmlinuz-}/modules.dep" ] &&
            grep -q 'drivers/net/can/vcan\.ko' "/lib/modules/${k#/boot/vmlinuz-}/modules.dep" && return 0
    done
    return 1
}
if [ "$mode" = qemu ] || { [ "$mode" = auto ] && qemu_ready; }; then
    [ "$mode" = auto ] || qemu_ready ||
        echo "$me: WITH_VCAN_MODE=qemu: qemu-system-x86_64 or a readable /boot/vmlinuz-* with vcan modules is missing (apt-get install qemu-system-x86 linux-image-amd64)" >&2
    WITH_VCAN_MEM="${WITH_VCAN_MEM:-512M}" exec "$(dirname "$0")/vcan_qemu.sh" "$@"
fi

# ---- 4: user-mode Linux (fallback) ---------------------------------------------------
uml="$(command -v linux.uml || true)"
if [ -z "$uml" ] && [ -x /usr/bin/linux.uml ]; then uml=/usr/bin/linux.uml; fi
if [ -z "$uml" ]; then
    echo "$me: FAIL: this kernel has no vcan and user-mode Linux is not installed (apt-get install user-mode-linux)" >&2
    exit 125
fi
moddir=""
for d in /usr/lib/uml/modules/*/; do
    [ -f "${d}kernel/drivers/net/can/vcan.ko" ] && moddir="${d%/}"
done
if [ -z "$moddir" ]; then
    echo "$me: FAIL: no vcan.ko under /usr/lib/uml/modules/*/kernel/drivers/net/can/" >&2
    exit 125
fi
bb="$(command -v busybox || true)"
if [ -z "$bb" ]; then
    echo "$me: FAIL: busybox is needed inside user-mode Linux (apt-get install busybox)" >&2
    exit 125
fi

# The work directory must be visible inside UML: the host filesystem is the
# root there, so any host path is. Keep it off tmpfs mounts inside UML.
work="$(mktemp -d "${TMPDIR:-/tmp}/with_vcan.XXXXXX")" || {
    echo "$me: FAIL: mktemp" >&2
    exit 125
}
uml_pid=""
cleanup() {
    if [ -n "$uml_pid" ] && kill -0 "$uml_pid" 2>/dev/null; then
        kill -TERM -- "-$uml_pid" 2>/dev/null
        sleep 0.5
        kill -KILL -- "-$uml_pid" 2>/dev/null
    fi
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# What CMD needs inside: its argv, the working directory and the environment.
{
    printf 'cmd=('
    printf '%q ' "$@"
    printf ')\n'
    printf 'cwd=%q\n' "$PWD"
} >"$work/cmd.sh"
export -p >"$work/env.sh"

cat >"$work/init.sh" <<EOF
#!/bin/bash
# PID 1 inside user-mode Linux (written by with_vcan.sh).
W=$(printf '%q' "$work")
BB=$(printf '%q' "$bb")
MOD=$(printf '%q' "$moddir")
step() { echo "init: \$*" >>"\$W/boot.log"; }
fail() { echo "init: FAIL: \$*" >>"\$W/boot.log"; echo 125 >"\$W/rc.tmp"; mv "\$W/rc.tmp" "\$W/rc"; "\$BB" sync; "\$BB" poweroff -f; sleep 5; exit 1; }
"\$BB" mount -t proc proc /proc 2>/dev/null
"\$BB" mount -t sysfs sysfs /sys 2>/dev/null
"\$BB" mount -t tmpfs tmpfs /dev/shm 2>/dev/null
"\$BB" mount -t tmpfs tmpfs /run 2>/dev/null
"\$BB" mkdir -p /run/lock
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    [ -f "\$MOD/kernel/\$m" ] || continue
    "\$BB" insmod "\$MOD/kernel/\$m" 2>>"\$W/boot.log" || step "insmod \$m failed"
done
"\$BB" ip link set lo up 2>>"\$W/boot.log"
ip link add dev vcan0 type vcan 2>>"\$W/boot.log" || fail "ip link add dev vcan0 type vcan"
ip link set dev vcan0 mtu 72 2>>"\$W/boot.log" || fail "ip link set vcan0 mtu 72"
ip link set dev vcan0 txqueuelen 1000 2>>"\$W/boot.log"
ip link set dev vcan0 up 2>>"\$W/boot.log" || fail "ip link set vcan0 up"
step "vcan0 up"
. "\$W/cmd.sh"
set +e
. "\$W/env.sh" 2>/dev/null
export WITH_VCAN_ENV=uml
cd "\$cwd" || fail "cd \$cwd"
if [ "\${WITH_VCAN_STREAM:-0}" = 1 ]; then
    echo "with_vcan: stream begins"  >/dev/console
    set -o pipefail
    "\${cmd[@]}" 2>"\$W/stderr" </dev/null | "\$BB" tee "\$W/stdout" >/dev/console
    echo \$? >"\$W/rc.tmp"
    echo "with_vcan: stream ends" >/dev/console
    touch "\$W/streamed"
else
    "\${cmd[@]}" >"\$W/stdout" 2>"\$W/stderr" </dev/null
    echo \$? >"\$W/rc.tmp"
fi
mv "\$W/rc.tmp" "\$W/rc"
"\$BB" sync
"\$BB" poweroff -f
sleep 10
EOF
chmod +x "$work/init.sh"

# setsid: UML's helper processes share one process group we can kill.
setsid timeout --kill-after=10 "$tmo" "$uml" mem="$mem" root=/dev/root rootfstype=hostfs \
    rootflags=/ rw quiet init="$work/init.sh" con=null con0=fd:0,fd:1 \
    </dev/null >"$work/console.log" 2>&1 &
uml_pid=$!
tail_pid=""
if [ "${WITH_VCAN_STREAM:-0}" = 1 ]; then
    tail -n +1 -F --pid="$uml_pid" "$work/console.log" 2>/dev/null |
        tr -d '\r' | sed -u -n '/^with_vcan: stream begins/,/^with_vcan: stream ends/{/^with_vcan: stream/d;p}' &
    tail_pid=$!
fi
wait "$uml_pid"
uml_rc=$?
uml_pid=""
[ -n "$tail_pid" ] && wait "$tail_pid" 2>/dev/null

[ -f "$work/stdout" ] && [ ! -f "$work/streamed" ] && cat "$work/stdout"
[ -f "$work/stderr" ] && cat "$work/stderr" >&2
if [ "${WITH_VCAN_VERBOSE:-0}" = 1 ]; then
    echo "---- $me: UML console ----" >&2
    cat "$work/console.log" >&2
    [ -f "$work/boot.log" ] && cat "$work/boot.log" >&2
fi
if [ ! -f "$work/rc" ]; then
    if [ "$uml_rc" -eq 124 ] || [ "$uml_rc" -eq 137 ]; then
        echo "$me: FAIL: user-mode Linux run exceeded ${tmo}s (WITH_VCAN_TIMEOUT)" >&2
        rc=124
    else
        echo "$me: FAIL: user-mode Linux did not run the command (uml exit $uml_rc); console tail:" >&2
        rc=125
    fi
    tail -n 20 "$work/console.log" >&2
    [ -f "$work/boot.log" ] && cat "$work/boot.log" >&2
    exit "$rc"
fi
rc="$(cat "$work/rc")"
if [ "$rc" = 125 ] && grep -q 'init: FAIL' "$work/boot.log" 2>/dev/null; then
    echo "$me: FAIL: vcan setup inside user-mode Linux:" >&2
    cat "$work/boot.log" >&2
fi
exit "$rc"
