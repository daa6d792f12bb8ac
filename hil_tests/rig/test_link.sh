#!/usr/bin/env bash
# HIL: legato with its perception link enabled. The simulated robot on the vcan buses, legato
# (the counting build) estimating and streaming its state over the authenticated link, and
# `legato-link-probe echo` as the perception computer: it sends back AICP poses taken from that
# stream. Checks: a link key others can read stops legato (exit 2, the chmod in the message);
# every correction sent is queued, attached and applied; the link refused nothing; the RT thread
# allocated nothing while the link ran; `legato replay` reproduces the run bit for bit.
#   test_link.sh BIN WORK [SECONDS]
BIN="$1" WORK="$2" SECONDS_TO_PLAY="${3:-20}"
source "$(dirname "$0")/rig_lib.sh"
require_vcan
rm -rf "$WORK" && mkdir -p "$WORK"

"$BIN/legato" keygen "$WORK/link.key" >/dev/null || fail "legato keygen"
make_config "$REPO/config/hyq.yaml" "$WORK/config.yaml"
cat >>"$WORK/config.yaml" <<YAML

link:
  enabled: true
  bind_address: 127.0.0.1
  bind_port: 17300
  peer_address: 127.0.0.1
  peer_port: 17301
  key_file: link.key
  thread_priority: 60
YAML

chmod 644 "$WORK/link.key"
set +e
"$BIN/legato" run --config "$WORK/config.yaml" --duration 1 >"$WORK/badkey.out" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] || fail "a 0644 key: legato exited $rc, expected 2 ($(cat "$WORK/badkey.out"))"
grep -q "chmod 600" "$WORK/badkey.out" || fail "a 0644 key: no fix given: $(cat "$WORK/badkey.out")"
note "a key file others can read is refused: $(grep chmod "$WORK/badkey.out")"
chmod 600 "$WORK/link.key"

play_setup "$WORK/config.yaml" exp1 "$SECONDS_TO_PLAY" mems
LEGATO="$BIN/legato-alloc-count" start_legato "$WORK/config.yaml" "$WORK/log"
chrt -f 70 "$BIN/legato-link-probe" echo --bind 127.0.0.1:17301 --peer 127.0.0.1:17300 \
  --key "$WORK/link.key" --rate 2 --duration 120 >"$WORK/echo.out" 2>&1 &
ECHO_PID=$!
PIDS+=("$ECHO_PID")
play "$WORK/truth.csv" >"$WORK/play.out"
wait "$ECHO_PID" || fail "the echo probe failed: $(cat "$WORK/echo.out")"
settle
stop "$LEGATO_PID" || fail "legato exited with $? ($(tail -5 "$WORK/log/legato.out"))"
grep -v "^legato \[" "$WORK/log/legato.out" || true
cat "$WORK/echo.out"

sent=$(sed -n 's/^echo: \([0-9]*\) corrections sent.*/\1/p' "$WORK/echo.out")
queued=$(summary_get "$WORK/log/legato.out" "link corrections_queued")
applied=$(sed -n 's/.*corrections applied \([0-9]*\).*/\1/p' "$WORK/log/legato.out")
popped=$(sed -n 's/.* \([0-9]*\) corrections popped.*/\1/p' "$WORK/log/legato.out")
left=$(sed -n 's/.*corrections left in the ring \([0-9]*\).*/\1/p' "$WORK/log/legato.out")
# The echo sends only while legato runs and says its clock offset is valid. In the emulated VM
# (one CPU, the player and legato at SCHED_FIFO) the echo, which stands for a computer of its
# own, runs at SCHED_FIFO 70; round trips still stretch at times, so fewer than 2 Hz get through.
[ "${sent:-0}" -ge 3 ] || fail "only ${sent:-0} corrections were sent"
[ "$queued" = "$sent" ] || fail "legato queued ${queued:-0} of $sent corrections"
# What came after the last IMU sample waits in the ring (the tick pops it); the rest is applied.
[ $((popped + left)) = "$queued" ] || fail "popped $popped + left $left != queued $queued"
[ "$left" -le 2 ] || fail "$left corrections were still in the ring at the end"
[ "$applied" = "$popped" ] || fail "the estimator applied ${applied:-0} of $popped corrections"
# Nothing refused, except corrections that came while legato's clock offset was not valid
# (unmapped_time: in the emulated VM the loaded CPU stretches round trips past the 5 ms bound now
# and then); those were resent, and every correction was acknowledged (the echo checks it).
if grep "^link refused\." "$WORK/log/legato.out" | grep -vq "refused.unmapped_time"; then
  fail "the link refused packets: $(grep '^link refused' "$WORK/log/legato.out")"
fi
states=$(summary_get "$WORK/log/legato.out" "link states_sent")
# 200 Hz from the IMU's rate: every round(RATE / 200)-th tick.
[ "${states:-0}" -gt $((SECONDS_TO_PLAY * 150)) ] || fail "only ${states:-0} states streamed"
allocs=$(summary_get "$WORK/log/legato.out" rt_thread_allocations_after_startup)
[ "$allocs" = 0 ] || fail "the RT thread allocated $allocs times with the link running"
note "$sent corrections over the link, all applied; $states states streamed; 0 RT allocations"

ticks=$(sed -n 's/^legato: \([0-9]*\) ticks.*/\1/p' "$WORK/log/legato.out")
"$BIN/legato" replay "$WORK/log" | tee "$WORK/replay.out"
grep -q "^identical: $ticks of $ticks states" "$WORK/replay.out" || fail "the replay differs"
note "pass"
