#!/usr/bin/env bash
# Runs a command inside a qemu VM that has CAN (vcan0..4, CAN FD MTU) and the host's files.
#
#   run_in_vm.sh [--kernel generic|rt] --share <dir> [options] -- <command...>
#
# The guest boots Debian's kernel (generic or PREEMPT_RT, see build_initramfs.sh; built on first
# use and cached in build/vm/), mounts the host's / read-only and <dir> read-write at the same
# paths, and runs <command> chrooted into the host's root, in the caller's working directory.
# The console goes to stdout and to <dir>/hil_vm/console-<kernel>.log. Exits with the command's
# status; 124 if the VM timed out, 125 if the VM failed before reporting a status.
#
# Options:
#   --kernel generic|rt  kernel flavour (default generic)
#   --share DIR          directory shared read-write (e.g. build/release); required
#   --timeout SEC        kill qemu after SEC seconds (default 1800)
#   --run-dir RDIR       where the run's state and log go, inside DIR (default DIR/hil_vm)
#   --log FILE           console log (default RDIR/console-<kernel>.log)
#   --accel auto|kvm|tcg auto: KVM when /dev/kvm is a hardware KVM, else TCG (default; env HIL_VM_ACCEL)
#   --icount SPEC|off    under TCG, qemu's -icount SPEC (default shift=1,sleep=on; env
#                        HIL_VM_ICOUNT): while the guest runs, its time follows the instructions
#                        it executes (2 ns each, a 500 MIPS CPU), so a slow or loaded host never
#                        makes its code late; while it idles, the host's time passes (sleep=on).
#                        sleep=off skips the idle waits instead, but then the guest's clock races
#                        ahead whenever it waits on the host (9p): see hil_tests/vm/README.md.
#                        "off": guest time is the host's, and a loaded host starves the guest's
#                        real-time threads.
#   --mem MB             guest memory (default 512)
#   --ncan N             number of vcan interfaces (default 5)
#   --image vmlinux|bzimage  boot the uncompressed ELF (default, if extracted) or the bzImage
#   --env NAME=VALUE     set a variable for the command (repeatable; the environment is clean)
#   --append ARGS        extra kernel command line
#   --verbose            show the kernel's boot messages
#   --debug              trace the guest's /init
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
CACHE="${HIL_VM_CACHE:-$REPO/build/vm}"

die() { echo "run_in_vm.sh: error: $*" >&2; exit 125; }
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0" >&2; exit 125; }

KERNEL=generic SHARE="" RUNDIR="" TIMEOUT=1800 LOG="" ACCEL="${HIL_VM_ACCEL:-auto}" MEM=512 NCAN=5
IMAGE=vmlinux APPEND="" VERBOSE=0 DEBUG=0 ICOUNT="${HIL_VM_ICOUNT:-shift=1,sleep=on}"
ENVS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --kernel)  KERNEL="${2:?--kernel needs a value}"; shift 2 ;;
    --share)   SHARE="${2:?--share needs a value}"; shift 2 ;;
    --run-dir) RUNDIR="${2:?--run-dir needs a value}"; shift 2 ;;
    --timeout) TIMEOUT="${2:?--timeout needs a value}"; shift 2 ;;
    --log)     LOG="${2:?--log needs a value}"; shift 2 ;;
    --accel)   ACCEL="${2:?--accel needs a value}"; shift 2 ;;
    --mem)     MEM="${2:?--mem needs a value}"; shift 2 ;;
    --icount)  ICOUNT="${2:?--icount needs a value}"; shift 2 ;;
    --ncan)    NCAN="${2:?--ncan needs a value}"; shift 2 ;;
    --image)   IMAGE="${2:?--image needs a value}"; shift 2 ;;
    --env)     ENVS+=("${2:?--env needs NAME=VALUE}"); shift 2 ;;
    --append)  APPEND="${2?--append needs a value}"; shift 2 ;;
    --verbose) VERBOSE=1; shift ;;
    --debug)   DEBUG=1; shift ;;
    -h|--help) usage ;;
    --) shift; break ;;
    *) echo "run_in_vm.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[ $# -gt 0 ] || { echo "run_in_vm.sh: no command given after --" >&2; usage; }
case "$KERNEL" in generic|rt) ;; *) die "--kernel must be generic or rt, not '$KERNEL'" ;; esac
case "$ACCEL" in auto|kvm|tcg) ;; *) die "--accel must be auto, kvm or tcg" ;; esac
case "$IMAGE" in vmlinux|bzimage) ;; *) die "--image must be vmlinux or bzimage" ;; esac
[[ "$TIMEOUT" =~ ^[0-9]+$ ]] && [ "$TIMEOUT" -gt 0 ] || die "--timeout must be a positive number of seconds"
[[ "$MEM" =~ ^[0-9]+$ ]] || die "--mem must be a number of MiB"
[[ "$ICOUNT" =~ ^[a-z0-9=,]+$ ]] || die "--icount must be a qemu -icount spec (e.g. shift=1,sleep=on) or off"
[[ "$NCAN" =~ ^[0-9]+$ ]] || die "--ncan must be a number"
for e in "${ENVS[@]}"; do [[ "$e" =~ ^[A-Za-z_][A-Za-z0-9_]*= ]] || die "--env expects NAME=VALUE, not '$e'"; done

command -v qemu-system-x86_64 >/dev/null 2>&1 \
  || die "qemu-system-x86_64 not found (package qemu-system-x86); run scripts/setup.sh"
command -v timeout >/dev/null 2>&1 || die "timeout (coreutils) not found"
command -v flock >/dev/null 2>&1 || die "flock (util-linux) not found"

[ -n "$SHARE" ] || die "--share <dir> is required (the directory the guest writes to, e.g. build/release)"
[ -d "$SHARE" ] || die "share directory '$SHARE' does not exist"
SHARE="$(realpath "$SHARE")"
case "$SHARE/" in
  /|/proc/*|/sys/*|/dev/*) die "the share must not be / or lie under /proc, /sys or /dev: '$SHARE'" ;;
esac
# The path goes on the kernel command line, which is split at whitespace.
[[ "$SHARE" =~ [[:space:]] ]] && die "the share path must not contain whitespace: '$SHARE'"
WD="$(pwd -P)"

# --- kernel + initramfs (cached) --------------------------------------------------------------
IMGDIR="$CACHE/$KERNEL"
"$HERE/build_initramfs.sh" "$KERNEL" "$IMGDIR" || die "building the $KERNEL kernel/initramfs failed"
KIMG="$IMGDIR/vmlinuz"
[ "$IMAGE" = vmlinux ] && [ -s "$IMGDIR/vmlinux" ] && KIMG="$IMGDIR/vmlinux"

# --- the run directory in the share -----------------------------------------------------------
RUNDIR="${RUNDIR:-$SHARE/hil_vm}"
mkdir -p "$RUNDIR"
RUNDIR="$(realpath "$RUNDIR")"
case "$RUNDIR/" in "$SHARE"/*) ;; *) die "--run-dir $RUNDIR is not inside the share $SHARE" ;; esac
exec 8>"$RUNDIR/.lock"
flock -n 8 || die "another run_in_vm.sh is using $SHARE (lock $RUNDIR/.lock)"
rm -f "$RUNDIR/exit_code" "$RUNDIR/exit_code.tmp"
[ -n "$LOG" ] || LOG="$RUNDIR/console-$KERNEL.log"
mkdir -p "$(dirname "$LOG")"
{
  echo '#!/bin/bash'
  echo '# Written by hil_tests/vm/run_in_vm.sh; run by the guest chrooted into the host root.'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 TERM=dumb'
  printf 'export HIL_VM=1 HIL_VM_KERNEL=%q HIL_VM_SHARE=%q\n' "$KERNEL" "$SHARE"
  for e in "${ENVS[@]}"; do printf 'export %s=%q\n' "${e%%=*}" "${e#*=}"; done
  printf 'cd %q 2>/dev/null || cd %q\n' "$WD" "$SHARE"
  printf 'exec'; printf ' %q' "$@"; printf '\n'
} >"$RUNDIR/cmd.sh"

# --- qemu -------------------------------------------------------------------------------------
# A /dev/kvm backed by kvm-pvm (a paravirtual KVM for nested sandboxes) runs only kernels built
# as PVM guests: Debian's kernels hang or qemu aborts (MSR 0x10a). Auto mode takes KVM only from
# the hardware modules.
kvm_usable() {
  [ -r /dev/kvm ] && [ -w /dev/kvm ] && { [ -d /sys/module/kvm_intel ] || [ -d /sys/module/kvm_amd ]; }
}
case "$ACCEL" in
  auto) if kvm_usable; then ACCEL=kvm; else ACCEL=tcg; fi ;;
  kvm)  [ -r /dev/kvm ] && [ -w /dev/kvm ] || die "--accel kvm: /dev/kvm is missing or not accessible"
        kvm_usable || echo "run_in_vm.sh: warning: /dev/kvm is not kvm_intel/kvm_amd (kvm-pvm?); Debian's kernel may not boot" >&2 ;;
esac
if [ "$ACCEL" = kvm ]; then ACCEL_ARGS=(-accel kvm -cpu host); else ACCEL_ARGS=(-accel tcg -cpu max); fi
# Under TCG the guest's clock is the host's by default: when the host is loaded (a shared CI
# machine), qemu's thread is descheduled for tens of ms and the guest's 1 kHz threads see it as
# their own lateness (CI: the player up to 52 ms late, IMU outages of seconds). With -icount
# the guest's clock is its instruction count while it runs, as on a CPU of fixed speed.
if [ "$ACCEL" = tcg ] && [ "$ICOUNT" != off ]; then ACCEL_ARGS+=(-icount "$ICOUNT"); fi
# passthrough keeps ownership and modes as the guest sets them but needs root; a normal user
# gets "none" (the guest then reads only what that user may read, and files it creates are
# owned by that user).
if [ "$(id -u)" -eq 0 ]; then SECMODEL=passthrough; else SECMODEL=none; fi

KARGS="console=ttyS0 panic=-1 hil_share=$SHARE hil_rundir=$RUNDIR hil_ncan=$NCAN"
[ "$VERBOSE" = 1 ] || KARGS+=" quiet"
[ "$DEBUG" = 1 ] && KARGS+=" hil_debug=1"
[ -n "$APPEND" ] && KARGS+=" $APPEND"

QEMU=(qemu-system-x86_64 "${ACCEL_ARGS[@]}" -M pc -smp 1 -m "$MEM"
  -nographic -nodefaults -serial stdio -no-reboot
  -kernel "$KIMG" -initrd "$IMGDIR/initramfs.cpio" -append "$KARGS"
  -virtfs "local,id=hostroot,path=/,mount_tag=hostroot,security_model=$SECMODEL,readonly=on,multidevs=remap"
  -virtfs "local,id=share,path=$SHARE,mount_tag=share,security_model=$SECMODEL,multidevs=remap"
  -device virtio-rng-pci)

echo "run_in_vm.sh: booting $KERNEL kernel ($(basename "$KIMG"), ${ACCEL_ARGS[*]}), timeout ${TIMEOUT}s, log $LOG" >&2
PIDFILE="$RUNDIR/qemu.pid" STATUSFILE="$RUNDIR/qemu.status"
rm -f "$PIDFILE" "$STATUSFILE"
QEMU+=(-pidfile "$PIDFILE")
# Interrupted (Ctrl-C, or killed by a test driver's own timeout): take the VM down with us.
# The pipeline runs in the background so that `wait` lets these traps run at once.
stop_vm() {
  local pid
  pid="$(cat "$PIDFILE" 2>/dev/null || true)"
  [ -n "$pid" ] && kill "$pid" 2>/dev/null || true
}
trap 'stop_vm; echo "run_in_vm.sh: interrupted; qemu stopped" >&2; exit 130' INT TERM HUP
# As root, qemu runs at nice -10 (env HIL_VM_NICE): beside make test's builds its threads then
# wake on time, which is what the guest's idle waits (sleep=on) and its 9p requests wait for.
NICE=()
if [ "$(id -u)" -eq 0 ]; then NICE=(nice -n "${HIL_VM_NICE:--10}"); fi
t0=$(date +%s.%N)
# Serial output: CRLF to LF, and SeaBIOS's terminal reset/clear sequences dropped (they would
# reset the caller's terminal); the same text goes to stdout and the log.
{ st=0; timeout --kill-after=10 "$TIMEOUT" "${NICE[@]}" "${QEMU[@]}" </dev/null 2>&1 || st=$?; echo "$st" >"$STATUSFILE"; } \
  | sed -u -e 's/\r$//' -e 's/\x1bc//g' -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' | tee "$LOG" &
wait $! || true
trap - INT TERM HUP
wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
st="$(cat "$STATUSFILE" 2>/dev/null || echo 255)"

if [ "$st" -eq 124 ] || [ "$st" -eq 137 ]; then
  echo "run_in_vm.sh: error: the VM did not finish within ${TIMEOUT}s; qemu was killed (log: $LOG)" >&2
  exit 124
fi
if [ ! -s "$RUNDIR/exit_code" ]; then
  echo "run_in_vm.sh: error: qemu exited (status $st) after ${wall}s without the guest reporting the command's exit code (kernel panic or /init failure? see $LOG)" >&2
  exit 125
fi
rc="$(cat "$RUNDIR/exit_code")"
[[ "$rc" =~ ^[0-9]+$ ]] || { echo "run_in_vm.sh: error: malformed exit code '$rc' in $RUNDIR/exit_code" >&2; exit 125; }
echo "run_in_vm.sh: command exited with status $rc ($KERNEL kernel, ${wall}s wall)" >&2
exit "$rc"
