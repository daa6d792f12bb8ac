#!/usr/bin/env bash
# Shared by the HIL rig tests (label hil; they run inside the VM of hil_tests/vm, where
# vcan0..vcan4 exist). Sourced, not run. Expects BIN (the build's bin/ directory) and WORK (a
# scratch directory for this test) to be set.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
PIDS=()
# The sample rate of the rig. The VM emulates its CPU (TCG), about 30 times slower than the host:
# at 1 kHz the frames of five buses (16-29 per cycle) saturate it, so the rig plays the robot at
# 500 Hz there. With KVM or on real hardware: HIL_RATE=1000.
RATE="${HIL_RATE:-500}"
DT=$(awk -v r="$RATE" 'BEGIN { printf "%.6g", 1 / r }')

fail() { echo "FAIL: $*" >&2; exit 1; }
note() { echo "rig: $*"; }

cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

require_vcan() {
  ip link show vcan0 >/dev/null 2>&1 \
    || fail "vcan0 missing: this test runs inside the HIL VM (make test-hil; hil_tests/vm/README.md)"
  # A vcan frame goes through the CPU's input backlog (netif_rx, 1000 packets by default) before
  # the sockets see it; the player's bursts must not overflow it while softirqs wait for the CPU.
  sysctl -q -w net.core.netdev_max_backlog=100000
  # Softirqs deliver the frames: above the player (85) and legato (80), as the CAN IRQ threads of
  # docs/rt_setup.md.
  for p in $(pgrep ksoftirqd); do chrt -f -p 90 "$p" >/dev/null; done
}

# make_config SRC DST [sed expressions...]: a copy of SRC on the vcan interfaces (can<N> ->
# vcan<N>), its state in a shared-memory block of its own, with further edits.
make_config() {
  local src="$1" dst="$2"
  shift 2
  sed -e 's/interface: can\([0-9]\)/interface: vcan\1/' \
      -e "s|shm_name: /legato_state|shm_name: /legato_rig_$$|" \
      -e "s/rate_hz: 1000 /rate_hz: $RATE /" -e "s/nominal_dt_s: 0.001 /nominal_dt_s: $DT /" \
      "$@" "$src" >"$dst"
  grep -q 'interface: vcan' "$dst" || fail "make_config: no CAN interface in $src"
  if ! grep -q '^ *shm_name:' "$dst"; then
    printf '\nruntime:\n  shm_name: /legato_rig_%s\n' "$$" >>"$dst"
  fi
  if ! grep -q '^estimator:' "$dst"; then
    printf '\nestimator:\n  nominal_dt_s: %s\n' "$DT" >>"$dst"
  fi
  grep -q "rate_hz: $RATE " "$dst" && grep -q "nominal_dt_s: $DT" "$dst" \
    || fail "make_config: could not set the rate $RATE Hz in $dst"
}

# The estimator's IMU noise set to the FOG profile of the simulator (hyq.yaml has the MEMS one).
FOG_NOISE=(-e 's/gyro_noise_density: 8.7e-5/gyro_noise_density: 3.5e-6/'
           -e 's/accel_noise_density: 9.8e-4/accel_noise_density: 1.2e-3/')
XSENS_IMU=(-e 's/protocol: legato_fd          #/protocol: xsens_mti          #/')

shm_of() { sed -n 's|^ *shm_name: \(/[^ ]*\).*|\1|p' "$1"; }

# start_legato CONFIG LOGDIR [extra args...]: legato in the background (its stdout/stderr in
# LOGDIR/legato.out); sets LEGATO_PID. Returns once legato says "running" (its buses open, its RT
# thread in the loop), within LEGATO_READY_S (60 s): a player started earlier sends its first
# samples before legato's sockets exist. That happened in CI on the PREEMPT_RT kernel, where the
# player's simulation at SCHED_FIFO starves a legato still starting up: 36 samples lost.
start_legato() {
  local config="$1" logdir="$2" waited=0
  shift 2
  mkdir -p "$logdir"
  "${LEGATO:-$BIN/legato}" run --config "$config" --log-dir "$logdir" "$@" >"$logdir/legato.out" 2>&1 &
  LEGATO_PID=$!
  PIDS+=("$LEGATO_PID")
  until grep -q '^legato: running' "$logdir/legato.out"; do
    kill -0 "$LEGATO_PID" 2>/dev/null \
      || fail "legato exited while starting: $(tail -5 "$logdir/legato.out")"
    [ "$waited" -lt $((${LEGATO_READY_S:-60} * 10)) ] \
      || fail "legato did not say 'running' within ${LEGATO_READY_S:-60} s: $(tail -5 "$logdir/legato.out")"
    sleep 0.1
    waited=$((waited + 1))
  done
}

# start_reader CONFIG CSV: the example controller reading the shared memory at READER_RATE
# (500 Hz by default), under READER_CHRT (e.g. "chrt -f 65"; none by default).
start_reader() {
  ${READER_CHRT:-} "$BIN/legato-state-reader" --shm "$(shm_of "$1")" --rate "${READER_RATE:-500}" \
    --csv "$2" --wait 20 >"$2.out" 2>&1 &
  READER_PID=$!
  PIDS+=("$READER_PID")
}

# stop PID: SIGINT (a clean shutdown) and wait; returns its exit status.
stop() {
  kill -INT "$1" 2>/dev/null || true
  local rc=0
  wait "$1" || rc=$?
  return $rc
}

# json_get FILE KEY: a number from a flat JSON object.
json_get() { sed -n "s/.*\"$2\": *\([-0-9.eE+]*\).*/\1/p" "$1" | head -1; }

# within A B FRACTION: |A - B| <= FRACTION * |B|.
within() { awk -v a="$1" -v b="$2" -v f="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(d <= f * m) }'; }
# less A B: A < B.
less() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }

# summary_get FILE KEY: the number after "KEY " in legato's exit summary.
summary_get() { grep -o "$2 [0-9]*" "$1" | head -1 | awk '{print $NF}'; }

# play_setup CONFIG SCENARIO SECONDS IMU: the player's run for play (below), in PLAY_ARGS, kept
# in RIG_CACHE/play_<test>. It is simulated now, before legato starts: with RIG_PREPARE=1 on the
# host (scripts/test_hil.sh), else here (in the VM it loads what the host made, or simulates it).
# A player that simulated its run after legato started, at SCHED_FIFO, starved legato's start-up
# and then outlasted its 5 s wait for the first IMU sample.
play_setup() {
  PLAY_ARGS=(--scenario "$2" --config "$1" --duration "$3" --imu "$4" --rate "$RATE"
             --prepared "$RIG_CACHE/play_$(basename "$WORK")")
  prepare_now 0 0 "${PLAY_ARGS[@]}"
}

# play TRUTH [extra args]: legato-sim play of play_setup's run above legato's priority (the
# devices do not wait for legato). start_legato has waited for legato's buses; the 1.5 s start
# delay is a margin.
play() {
  local truth="$1"
  shift
  chrt -f 85 "$BIN/legato-sim" play "${PLAY_ARGS[@]}" --truth "$truth" --start-delay 1.5 "$@"
}

# offline CONFIG SECONDS IMU JSON: the same scenario through the estimator offline, same rate;
# IMU-LO (or OFFLINE_CONFIGS, one configuration: its JSON is read with json_get) without the
# camera: rendering one in the emulated VM would take hours. It is pure computation, so it is
# kept in RIG_CACHE under a key of everything it depends on (the config but its per-run shm_name,
# the arguments, the legato-sim binary): scripts/test_hil.sh makes these on the host before the
# VM boots (prepared, below), and a test that finds none computes it here, as before.
RIG_CACHE="${RIG_CACHE:-$(cd "$BIN/.." && pwd)/hil_rig_cache}"

# Staged (RIG_STAGE, set in the VM by hil_tests/rig/staged.sh): the programs and RIG_CACHE are
# copies on the guest's tmpfs, and WORK lives there too (staged.sh copies it back to the share
# after the tests). In the VM the checkout is a 9p share whose every read and write waits on the
# host, which on a loaded host can take seconds: long enough for a player loading its run over
# 9p to outlast legato's 5 s wait for its first IMU sample (hil_tests/vm/README.md, "Guest
# time"). Not when preparing on the host (RIG_PREPARE), whose files the VM reads afterwards.
if [ -n "${RIG_STAGE:-}" ] && [ "${RIG_PREPARE:-0}" != 1 ]; then
  BIN="$RIG_STAGE/bin"
  RIG_CACHE="$RIG_STAGE/hil_rig_cache"
  WORK="$RIG_STAGE/work/$(basename "$WORK")"
fi
offline() {
  local configs="${OFFLINE_CONFIGS:-imu-lo}" key
  key=$({ grep -v '^ *shm_name:' "$1"; echo "offline $2 $3 $RATE $configs"; cat "$BIN/legato-sim"; } \
    | sha256sum | cut -c1-32)
  if [ -s "$RIG_CACHE/$key.json" ]; then
    cp "$RIG_CACHE/$key.json" "$4"
    note "offline run of $2 s: made before the VM booted ($RIG_CACHE/$key.json)"
    return 0
  fi
  "$BIN/legato-sim" run --scenario exp1 --duration "$2" --imu "$3" --config "$1" --rate "$RATE" \
    --configs "$configs" --json "$4" >/dev/null
  mkdir -p "$RIG_CACHE" && cp "$4" "$RIG_CACHE/$key.tmp" && mv "$RIG_CACHE/$key.tmp" "$RIG_CACHE/$key.json"
}

# perception_netns NS IF PEER_IF NET: the perception computer's network, a namespace NS joined to
# this one by a veth pair: NET.1/30 on IF here, NET.2/30 on PEER_IF in NS (an earlier NS is
# deleted first).
perception_netns() {
  local ns="$1" here="$2" there="$3" net="$4"
  ip netns del "$ns" 2>/dev/null || true
  ip netns add "$ns"
  ip link add "$here" type veth peer name "$there" netns "$ns"
  ip addr add "$net.1/30" dev "$here"
  ip link set "$here" up
  ip -n "$ns" addr add "$net.2/30" dev "$there"
  ip -n "$ns" link set lo up
  ip -n "$ns" link set "$there" up
}

# prepare_now LIDAR CAMERA ARGS...: what `legato-sim play ARGS` simulates before it plays (the
# run, its LIDAR lines when LIDAR is 1, its camera frames when CAMERA is 1) made now into ARGS'
# --prepared folder (`--prepare-only`, the streams into scratch folders of WORK), or loaded from
# there when it is up to date.
prepare_now() {
  local lidar="$1" camera="$2" streams=()
  shift 2
  [ "$lidar" = 1 ] && streams+=(--lidar-stream "$WORK/prepare_lidar")
  [ "$camera" = 1 ] && streams+=(--camera-stream "$WORK/prepare_camera")
  "$BIN/legato-sim" play "$@" "${streams[@]}" --prepare-only >"$WORK/prepare_play.out" 2>&1 \
    || fail "preparing the player's run: $(cat "$WORK/prepare_play.out")"
}

# prepare_play LIDAR CAMERA ARGS...: prepare_now with RIG_PREPARE=1 (on the host); the play in
# the VM then loads it instead of simulating and rendering it there. Without RIG_PREPARE, nothing.
prepare_play() {
  [ "${RIG_PREPARE:-0}" = 1 ] || return 0
  prepare_now "$@"
}

# prepared: with RIG_PREPARE=1 (scripts/test_hil.sh, on the host) the test ends here with what it
# made so far, which needs neither vcan nor the VM (its config, its offline run and, in the VO
# and AICP tests, its player's run); else nothing.
prepared() {
  if [ "${RIG_PREPARE:-0}" = 1 ]; then
    note "prepared on the host"
    exit 0
  fi
}

# check_corrections_attached LOGDIR SENT WHAT: legato (the counting build) queued all SENT
# corrections the perception side sent (WHAT: "VO windows", "corrections"), popped and attached
# every one, its estimator refused none, the link refused no packet (but for unmapped times
# before the clock offset), and the RT thread allocated nothing.
check_corrections_attached() {
  local out="$1/legato.out" sent="$2" what="$3"
  local queued popped attached refused allocs
  queued=$(summary_get "$out" "link corrections_queued")
  popped=$(sed -n 's/.* \([0-9]*\) corrections popped.*/\1/p' "$out")
  attached=$(sed -n 's/.* attached \([0-9]*\) refused.*/\1/p' "$out")
  refused=$(sed -n 's/.*refused(old\/future\/invalid\/dup\/full) \([0-9/]*\).*/\1/p' "$out")
  [ "$queued" = "$sent" ] || fail "legato queued ${queued:-0} of $sent $what"
  [ "$popped" = "$queued" ] && [ "$attached" = "$popped" ] \
    || fail "legato queued $queued $what, popped $popped, attached $attached"
  [ "$refused" = "0/0/0/0/0" ] || fail "the estimator refused $what (old/future/invalid/dup/full $refused)"
  if grep "^link refused\." "$out" | grep -vq "refused.unmapped_time"; then
    fail "the link refused packets: $(grep '^link refused' "$out")"
  fi
  allocs=$(summary_get "$out" rt_thread_allocations_after_startup)
  [ "$allocs" = 0 ] || fail "the RT thread allocated $allocs times with the $what coming in"
}

# check_replay LOGDIR OUT: `legato replay` of the run reproduces every state bit for bit.
check_replay() {
  local ticks
  ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$1/legato.out")
  "$BIN/legato" replay "$1" | tee "$2"
  grep -q "^identical: $ticks of $ticks states" "$2" || fail "the replay differs"
}

# configurations_report LOGDIR TRUTH OUTDIR CONFIG...: the run's estimate again by `legato
# replay`, leaving out corrections, for each CONFIG (imu-lo, imu-lo-vo, imu-lo-aicp,
# imu-lo-vo-aicp), judged against the ground truth by `legato-sim hil-compare`: the estimator's
# part of each configuration of Table II on this run's own inputs. Writes OUTDIR/CONFIG.csv and
# .json, and prints a markdown table.
configurations_report() {
  local log="$1" truth="$2" out="$3" config without
  shift 3
  echo "| configuration | corrections attached (left out) | DDT XYZ cm/m | DDT Z cm/m | final error m |"
  echo "|---|---:|---:|---:|---:|"
  for config in "$@"; do
    case "$config" in
      imu-lo) without=(--without corrections) ;;
      imu-lo-vo) without=(--without aicp) ;;
      imu-lo-aicp) without=(--without vo) ;;
      imu-lo-vo-aicp) without=() ;;
      *) fail "configurations_report: unknown configuration $config" ;;
    esac
    "$BIN/legato" replay "$log" "${without[@]}" --csv "$out/$config.csv" >"$out/$config.replay"       || fail "legato replay ${without[*]} failed: $(cat "$out/$config.replay")"
    "$BIN/legato-sim" hil-compare --truth "$truth" --estimate "$out/$config.csv"       --json "$out/$config.json" >/dev/null || fail "hil-compare of the $config replay failed"
    local attached left
    attached=$(sed -n 's/^replayed [0-9]* ticks, \([0-9]*\) corrections.*/\1/p' "$out/$config.replay")
    left=$(sed -n 's/.*, \([0-9]*\) left out.*/\1/p' "$out/$config.replay")
    printf '| %s | %s (%s) | %.2f | %.2f | %.3f |\n' "$config" "$attached" "${left:-0}" \
      "$(json_get "$out/$config.json" ddt_xyz)" "$(json_get "$out/$config.json" ddt_z)" \
      "$(json_get "$out/$config.json" final_error_m)"
  done
}

# settle: let legato and the reader work off what is queued (the VM is slow) before stopping.
settle() { sleep "${SETTLE_S:-2}"; }
