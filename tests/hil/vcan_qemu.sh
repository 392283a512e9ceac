#!/bin/bash
# vcan_qemu.sh CMD ARGS...: run CMD inside Debian's own Linux kernel booted
# under qemu-system-x86_64 (TCG, no KVM needed), with a CAN FD vcan0.
# Called by with_vcan.sh (its "qemu" path); not meant to be run alone.
#
# How: an initramfs is built at run time in a work directory (busybox, its
# shared libraries and the kernel modules below, resolved through the kernel's
# modules.dep so every dependency loads first). Its /init mounts the host's /
# over 9p (virtio), chroots into it and runs $W/inner.sh with bash: that
# brings vcan0 up with the host's iproute2 and runs CMD in the same directory
# with the same environment. CMD's stdout/stderr/exit status come back as
# files in $W (9p writes go straight to the host's file system).
#
# Environment (set by with_vcan.sh): WITH_VCAN_TIMEOUT, WITH_VCAN_MEM,
# WITH_VCAN_VERBOSE, WITH_VCAN_STREAM, WITH_VCAN_SMP (vCPUs, default 1: with one vCPU the guest keeps the TSC clocksource and a bus-synchronous cycle is 3x faster than with two, measured),
# WITH_VCAN_KERNEL (a /boot/vmlinuz-* to use; default the newest with vcan).
# Exit status: CMD's; 124 on timeout; 125 when the guest cannot be set up.
set -u
me="with_vcan.sh(qemu)"
tmo="${WITH_VCAN_TIMEOUT:-1800}"
mem="${WITH_VCAN_MEM:-512M}"
smp="${WITH_VCAN_SMP:-1}"

die() {
    echo "$me: FAIL: $*" >&2
    exit 125
}
qemu="$(command -v qemu-system-x86_64 || true)"
[ -n "$qemu" ] || die "qemu-system-x86_64 is not installed (apt-get install qemu-system-x86)"
bb="$(command -v busybox || true)"
[ -n "$bb" ] || die "busybox is needed for the initramfs (apt-get install busybox)"
command -v cpio >/dev/null || die "cpio is needed to build the initramfs (apt-get install cpio)"

# The kernel: /boot/vmlinuz-VER whose /lib/modules/VER has vcan and 9p.
kernel="${WITH_VCAN_KERNEL:-}"
if [ -z "$kernel" ]; then
    for k in $(ls -1 /boot/vmlinuz-* 2>/dev/null | sort -V); do
        v="${k#/boot/vmlinuz-}"
        if [ -f "/lib/modules/$v/modules.dep" ] && grep -q 'drivers/net/can/vcan\.ko' "/lib/modules/$v/modules.dep"; then
            kernel="$k"
        fi
    done
fi
[ -n "$kernel" ] || die "no /boot/vmlinuz-* with vcan in /lib/modules/<version> (apt-get install linux-image-amd64)"
[ -r "$kernel" ] || die "$kernel is not readable (Debian installs it mode 0600: run as root)"
kver="${kernel#/boot/vmlinuz-}"
mdir="/lib/modules/$kver"

work="$(mktemp -d "${TMPDIR:-/tmp}/with_vcan.XXXXXX")" || die "mktemp"
qpid=""
cleanup() {
    if [ -n "$qpid" ] && kill -0 "$qpid" 2>/dev/null; then
        kill -TERM "$qpid" 2>/dev/null
        sleep 0.5
        kill -KILL "$qpid" 2>/dev/null
    fi
    rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- initramfs -------------------------------------------------------------
R="$work/initramfs"
mkdir -p "$R/bin" "$R/modules" "$R/proc" "$R/sys" "$R/dev" "$R/host"
cp "$bb" "$R/bin/busybox"
# busybox's shared libraries (Debian's busybox is dynamically linked)
while read -r lib; do
    [ -f "$lib" ] || continue
    mkdir -p "$R$(dirname "$lib")"
    cp -L "$lib" "$R$lib"
done < <(ldd "$bb" 2>/dev/null | grep -oE '/[^ ]+' | sort -u)

# modules in load order: each module's dependencies (modules.dep) first
declare -A seen=()
order=()
add_mod() { # add_mod RELPATH DEPTH
    local rel="$1" depth="$2" d
    [ -n "${seen[$rel]:-}" ] && return 0
    [ "$depth" -gt 16 ] && return 1
    for d in $(grep -E "^${rel//./\\.}:" "$mdir/modules.dep" | cut -d: -f2); do
        add_mod "$d" $((depth + 1)) || return 1
    done
    seen[$rel]=1
    order+=("$rel")
}
for want in virtio_pci 9pnet_virtio 9p can can-raw can-dev vcan; do
    rel="$(grep -oE "^[^:]*/${want}\.ko(\.xz|\.zst|\.gz)?:" "$mdir/modules.dep" | head -n 1)"
    rel="${rel%:}"
    if [ -z "$rel" ]; then
        # built into the kernel: nothing to load
        grep -qE "/${want}\.ko$" "$mdir/modules.builtin" 2>/dev/null && continue
        die "module $want not found in $mdir (neither module nor built in)"
    fi
    add_mod "$rel" 0 || die "module dependencies of $want too deep"
done
: >"$R/modules/order"
for rel in "${order[@]}"; do
    base="$(basename "$rel")"
    case "$base" in
    *.ko.xz) xz -dc "$mdir/$rel" >"$R/modules/${base%.xz}" || die "xz $rel" ; base="${base%.xz}" ;;
    *.ko.zst) zstd -qdc "$mdir/$rel" >"$R/modules/${base%.zst}" || die "zstd $rel" ; base="${base%.zst}" ;;
    *.ko.gz) gzip -dc "$mdir/$rel" >"$R/modules/${base%.gz}" || die "gzip $rel" ; base="${base%.gz}" ;;
    *) cp "$mdir/$rel" "$R/modules/$base" ;;
    esac
    echo "$base" >>"$R/modules/order"
done

cat >"$R/init" <<EOF
#!/bin/busybox sh
# PID 1 of the qemu guest (written by tests/hil/vcan_qemu.sh)
B=/bin/busybox
W=$(printf '%q' "$work")
\$B mount -t proc proc /proc
\$B mount -t sysfs sysfs /sys
\$B mount -t devtmpfs devtmpfs /dev
fail() { echo "init: FAIL: \$*"; \$B poweroff -f; \$B sleep 5; }
for m in \$(\$B cat /modules/order); do
    \$B insmod /modules/\$m || echo "init: insmod \$m failed"
done
\$B mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=mmap host /host || fail "mount 9p host"
\$B mount -t proc proc /host/proc
\$B mount -t sysfs sysfs /host/sys
\$B mount -t devtmpfs devtmpfs /host/dev
\$B mkdir -p /host/dev/pts /host/dev/shm
\$B mount -t devpts devpts /host/dev/pts
\$B mount -t tmpfs tmpfs /host/dev/shm
\$B mount -t tmpfs tmpfs /host/run
\$B mkdir -p /host/run/lock
echo "init: 9p root mounted, modules: \$(\$B cat /modules/order | \$B tr '\n' ' ')" >>"/host\$W/boot.log"
\$B chroot /host /bin/bash "\$W/inner.sh"
\$B sync
\$B poweroff -f
\$B sleep 10
EOF
chmod +x "$R/init"

# ---- what runs in the chroot (the host's own bash, ip, ...) ---------------
{
    printf 'cmd=('
    printf '%q ' "$@"
    printf ')\n'
    printf 'cwd=%q\n' "$PWD"
} >"$work/cmd.sh"
export -p >"$work/env.sh"
cat >"$work/inner.sh" <<EOF
#!/bin/bash
W=$(printf '%q' "$work")
step() { echo "init: \$*" >>"\$W/boot.log"; }
fail() { echo "init: FAIL: \$*" >>"\$W/boot.log"; echo 125 >"\$W/rc.tmp"; mv "\$W/rc.tmp" "\$W/rc"; exit 1; }
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
ip link set lo up 2>>"\$W/boot.log"
ip link add dev vcan0 type vcan 2>>"\$W/boot.log" || fail "ip link add dev vcan0 type vcan"
ip link set dev vcan0 mtu 72 2>>"\$W/boot.log" || fail "ip link set vcan0 mtu 72"
ip link set dev vcan0 txqueuelen 1000 2>>"\$W/boot.log"
ip link set dev vcan0 up 2>>"\$W/boot.log" || fail "ip link set vcan0 up"
step "vcan0 up (kernel \$(uname -r), \$(nproc) vCPU)"
. "\$W/cmd.sh"
set +e
. "\$W/env.sh" 2>/dev/null
export WITH_VCAN_ENV=qemu
cd "\$cwd" || fail "cd \$cwd"
if [ "\${WITH_VCAN_STREAM:-0}" = 1 ]; then
    echo "with_vcan: stream begins" >/dev/console
    set -o pipefail
    "\${cmd[@]}" 2>"\$W/stderr" </dev/null | tee "\$W/stdout" >/dev/console
    echo \$? >"\$W/rc.tmp"
    echo "with_vcan: stream ends" >/dev/console
    touch "\$W/streamed"
else
    "\${cmd[@]}" >"\$W/stdout" 2>"\$W/stderr" </dev/null
    echo \$? >"\$W/rc.tmp"
fi
mv "\$W/rc.tmp" "\$W/rc"
sync
EOF
chmod +x "$work/inner.sh"
(cd "$R" && find . | cpio -o -H newc --quiet >"$work/initrd.cpio") || die "cpio"

# ---- boot ------------------------------------------------------------------
# TCG with one host thread per vCPU; no KVM is assumed. The console is the
# first serial port, written to a file (and followed when streaming).
prio=()
if [ -n "${WITH_VCAN_NICE:-}" ]; then
    prio=(nice -n "$WITH_VCAN_NICE")
    echo "$me: guest at niceness $(( $(nice) + WITH_VCAN_NICE )) (WITH_VCAN_NICE=$WITH_VCAN_NICE)" >&2
fi
timeout --kill-after=10 "$tmo" "${prio[@]}" "$qemu" -machine pc -accel tcg,thread=multi -cpu max \
    -smp "$smp" -m "$mem" -nodefaults -no-user-config -display none -no-reboot \
    -kernel "$kernel" -initrd "$work/initrd.cpio" \
    -append "console=ttyS0 quiet loglevel=3 panic=-1 mitigations=off rdinit=/init" \
    -serial "file:$work/console.log" -monitor none \
    -virtfs local,path=/,mount_tag=host,security_model=passthrough,multidevs=remap \
    </dev/null >"$work/qemu.log" 2>&1 &
qpid=$!
tail_pid=""
if [ "${WITH_VCAN_STREAM:-0}" = 1 ]; then
    tail -n +1 -F --pid="$qpid" "$work/console.log" 2>/dev/null |
        tr -d '\r' | sed -u -n '/^with_vcan: stream begins/,/^with_vcan: stream ends/{/^with_vcan: stream/d;p}' &
    tail_pid=$!
fi
wait "$qpid"
q_rc=$?
qpid=""
[ -n "$tail_pid" ] && wait "$tail_pid" 2>/dev/null

[ -f "$work/stdout" ] && [ ! -f "$work/streamed" ] && cat "$work/stdout"
[ -f "$work/stderr" ] && cat "$work/stderr" >&2
if [ "${WITH_VCAN_VERBOSE:-0}" = 1 ]; then
    echo "---- $me: guest console ($kernel) ----" >&2
    cat "$work/console.log" "$work/qemu.log" >&2
    [ -f "$work/boot.log" ] && cat "$work/boot.log" >&2
fi
if [ ! -f "$work/rc" ]; then
    if [ "$q_rc" -eq 124 ] || [ "$q_rc" -eq 137 ]; then
        echo "$me: FAIL: qemu run exceeded ${tmo}s (WITH_VCAN_TIMEOUT)" >&2
        rc=124
    else
        echo "$me: FAIL: the qemu guest did not run the command (qemu exit $q_rc); console tail:" >&2
        rc=125
    fi
    tail -n 20 "$work/console.log" "$work/qemu.log" >&2
    [ -f "$work/boot.log" ] && cat "$work/boot.log" >&2
    exit "$rc"
fi
rc="$(cat "$work/rc")"
if [ "$rc" = 125 ] && grep -q 'init: FAIL' "$work/boot.log" 2>/dev/null; then
    echo "$me: FAIL: vcan setup inside the qemu guest:" >&2
    cat "$work/boot.log" >&2
fi
exit "$rc"
