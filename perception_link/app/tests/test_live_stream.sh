#!/usr/bin/env bash
# The simulator's live camera stream as legato-perception's source, on a host without CAN:
# `legato-sim play` with the cannelloni example config (the buses as UDP to a gateway nobody
# listens to) and --camera-stream; legato-perception follows the stream as it grows. Checks:
# every published frame is read or counted as dropped; the VO tracks and sends windows; the
# capture times are this computer's CLOCK_MONOTONIC (within the run's wall-clock span, not the
# simulator's); the stream's end row ends legato-perception with exit 0; a stream that stops
# without its end row is waited out and reported, not hung on.
# Usage: test_live_stream.sh path/to/legato-perception path/to/legato-sim REPO
set -u
PER="$1" SIM="$2" REPO="$3"
tmp="$(mktemp -d)"
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
monotonic_ns() { python3 -c 'import time; print(time.monotonic_ns())'; }

start_ns=$(monotonic_ns)
"$SIM" play --scenario exp1 --config "$REPO/config/examples/hyq_cannelloni.yaml" --duration 12 \
  --imu mems --rate 250 --start-delay 0.5 --camera-stream "$tmp/stream" --camera-size 256x256 \
  --camera-rate 5 > "$tmp/play.out" 2>&1 &
play=$!
for _ in $(seq 300); do [ -f "$tmp/stream/dataset.yaml" ] && break; sleep 0.1; done
[ -f "$tmp/stream/dataset.yaml" ] || fail "no stream: $(cat "$tmp/play.out")"
"$PER" --source "$tmp/stream" --out "$tmp/windows.csv" --log "$tmp/frames.csv" > "$tmp/per.out" 2>&1
rc=$?
wait $play || fail "legato-sim play failed: $(cat "$tmp/play.out")"
end_ns=$(monotonic_ns)
cat "$tmp/play.out" "$tmp/per.out"
[ $rc -eq 0 ] || fail "legato-perception exited $rc"
grep -q "live legato stream" "$tmp/per.out" || fail "the stream was not taken as live"
published=$(sed -n 's/.*: \([0-9]*\) frames published.*/\1/p' "$tmp/play.out")
read_n=$(sed -n 's/^frames read \([0-9]*\),.*/\1/p' "$tmp/per.out")
dropped=$(sed -n 's/^frames dropped \([0-9]*\) .*/\1/p' "$tmp/per.out")
[ "$published" = 60 ] || fail "12 s at 5 Hz: $published frames published, expected 60"
[ $((read_n + dropped)) = "$published" ] || fail "read $read_n + dropped $dropped != $published"
windows=$(($(wc -l < "$tmp/windows.csv") - 1))
[ "$windows" -ge 3 ] || fail "only $windows VO windows from 12 s"
# Capture times on this computer's clock: inside the run, not near the simulator's 1 s start.
awk -F, -v a="$start_ns" -v b="$end_ns" 'NR > 1 && ($1 < a - 1e9 || $1 > b + 1e9) { bad++ }
  END { exit bad > 0 }' "$tmp/frames.csv" \
  || fail "capture times outside the run [$start_ns, $end_ns] ns: not CLOCK_MONOTONIC"

# A stream whose writer died: no end row, no new frame. legato-perception reports it and exits.
mkdir -p "$tmp/dead/camera"
cp -r "$tmp/stream/camera/grey" "$tmp/stream/camera/depth" "$tmp/dead/camera/"
cp "$tmp/stream/dataset.yaml" "$tmp/dead/"
grep -v '^end$' "$tmp/stream/camera/frames.csv" | head -4 > "$tmp/dead/camera/frames.csv"
timeout 60 "$PER" --source "$tmp/dead" --stream-timeout 2 > "$tmp/dead.out" 2>&1
rc=$?
cat "$tmp/dead.out"
[ $rc -eq 0 ] || fail "a stopped stream: exit $rc, expected 0 after the wait"
grep -q "the stream stopped without its end row" "$tmp/dead.out" || fail "a stopped stream was not reported"
echo "PASS: $read_n of $published frames read live ($dropped dropped), $windows windows; a stopped stream is reported"
