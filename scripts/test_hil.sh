#!/usr/bin/env bash
# Hardware-in-the-loop: the tests labelled hil (CAN) and net (the perception link over netem)
# inside a qemu VM that boots Debian's kernel with vcan (this host's kernel has no CAN), once with
# the generic and once with the PREEMPT_RT kernel (HIL_KERNELS). Expects build/release built.
#
# The whole checkout is shared (not only the build): the guest mounts tmpfs on /tmp and /root,
# which would hide the test scripts of a checkout that lives there.
# The PREEMPT_RT run leaves out the two protocol tests whose outcome the kernel cannot change
# (CANopen decoding, can-utils interop) and the VO and AICP ones (legato-perception over the
# link: their outcome rests on the estimator and the link, tested on both kernels by
# hil_rig_estimate and the net tests); they run on the generic kernel. For CI's time budget.
set -euo pipefail
cd "$(dirname "$0")/.."
kernels="${HIL_KERNELS:-generic rt}"
rt_exclude="${HIL_RT_EXCLUDE:-hil_rig_canopen|hil_rig_can_utils|hil_rig_vo|hil_rig_aicp}"
# What the rig tests need but not the VM, made here on the host's cores before it boots: each
# test run with RIG_PREPARE=1 writes its config and its offline run (rig_lib.sh's offline(), kept
# in build/release/hil_rig_cache under a key of its inputs), its player's run (play_setup; the VO
# and AICP tests' with their camera frames and LIDAR lines, prepare_play), and stops. In the
# emulated VM the offline runs took 7-17 s each, the players' runs 47 s (VO, 150 frames) and 12 s
# (AICP).
bin="$PWD/build/release/bin"
for t in estimate canopen faults can_utils vo aicp; do
  case "$t" in vo | aicp) [ -x "$bin/legato-perception" ] || continue ;; esac
  RIG_PREPARE=1 bash "hil_tests/rig/test_$t.sh" "$bin" "$PWD/build/release/hil_rig/$t" >/dev/null &
done
prep_failed=0
for job in $(jobs -p); do wait "$job" || prep_failed=1; done
[ $prep_failed = 0 ] || { echo "test_hil.sh: preparing the rig tests on the host failed" >&2; exit 1; }
# In the VM, hil_tests/rig/staged.sh copies the rig's programs and hil_rig_cache onto the guest's
# tmpfs and the rig tests work there, off the 9p share (hil_tests/vm/README.md, "Guest time").
echo "test_hil.sh: rig prepared on the host: ${SECONDS} s wall"
for k in $kernels; do
  if [ "$k" = rt ]; then ex="$rt_exclude"; else ex='^$'; fi
  t0=$SECONDS
  hil_tests/vm/run_in_vm.sh --kernel "$k" --share "$PWD" --mem 1024 \
    --run-dir "$PWD/build/release/hil_vm" --timeout 2400 -- \
    bash hil_tests/rig/staged.sh build/release \
    ctest --test-dir build/release -L 'hil|net' -E "$ex" --output-on-failure --no-tests=error
  echo "test_hil.sh: $k kernel: $((SECONDS - t0)) s wall (boot, staging and tests)"
done
