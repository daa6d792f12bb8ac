#!/usr/bin/env bash
# legato-perception's AICP on a recorded dataset (`legato-sim record`, 20 s of exp1), its lines
# placed with a pose file instead of legato's state stream (--no-link --poses):
#  - with the ground truth, every sweep after the first (the reference) is aligned, within 5 mm;
#  - with a pose file that drifts 2 cm/s along x (as leg odometry drifts), the aligned poses are
#    the truth plus the reference's drift: AICP removes the drift since the reference, within 2 cm;
#  - bad input: a pose file that stops (lines dropped and reported, the poses' return reported),
#    a line with a wrong beam count (refused, the sweep goes on), a ranges file cut inside a line
#    (the reading ends with the reason), a stream that stops without its end row (waited out),
#    a dataset without LIDAR and --lidar without poses (exit with the reason). Nothing crashes.
# Usage: test_aicp_cli.sh path/to/legato-perception path/to/legato-sim
set -u
PER="$1" SIM="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
count() { grep -c ",$1," "$2"; }

"$SIM" record --scenario exp1 --duration 20 --imu fog --no-camera --out "$tmp/rec" \
  > "$tmp/rec.out" 2>&1 || fail "legato-sim record: $(tail -3 "$tmp/rec.out")"
truth="$tmp/rec/ground_truth.csv"

# 1. The truth: 20 s at 10 rpm are 6 half-revolutions, the first the reference.
"$PER" --lidar "$tmp/rec" --poses "$truth" --no-link --aicp-out "$tmp/truth.csv" \
  > "$tmp/truth.out" 2>&1 || fail "exit $?: $(cat "$tmp/truth.out")"
cat "$tmp/truth.out"
[ "$(count aligned "$tmp/truth.csv")" = 5 ] && [ "$(count reference_set "$tmp/truth.csv")" = 1 ] \
  || fail "with the true poses: $(cut -d, -f2 "$tmp/truth.csv" | sort | uniq -c | tr '\n' ' ')"
awk -F, 'NR > 1 && $2 == "aligned" && $12 > 0.005 { bad++ } END { exit bad > 0 }' "$tmp/truth.csv" \
  || fail "a correction of the true poses above 5 mm"

# 2. Drifting poses: x + 0.02 m/s * t.
awk -F, -v OFS=, 'NR == 1 { print; next } { $2 += 0.02 * ($1 - t0) * 1e-9; print }' \
  t0="$(sed -n 2p "$truth" | cut -d, -f1)" "$truth" > "$tmp/drift.csv"
"$PER" --lidar "$tmp/rec" --poses "$tmp/drift.csv" --no-link --aicp-out "$tmp/drift_sweeps.csv" \
  > "$tmp/drift.out" 2>&1 || fail "exit $?: $(cat "$tmp/drift.out")"
cat "$tmp/drift.out"
[ "$(count aligned "$tmp/drift_sweeps.csv")" -ge 4 ] \
  || fail "drifting poses: $(cut -d, -f2 "$tmp/drift_sweeps.csv" | sort | uniq -c | tr '\n' ' ')"
# Each aligned pose against the truth at its time plus the reference sweep's drift.
python3 - "$truth" "$tmp/drift_sweeps.csv" <<'PY' || fail "drifting poses: AICP did not remove the drift"
import csv, sys, bisect
truth = list(csv.DictReader(open(sys.argv[1])))
t = [int(r["time_ns"]) for r in truth]
t0 = t[0]
def x_at(ns):
    return float(truth[bisect.bisect_left(t, ns)]["x"])
rows = list(csv.DictReader(open(sys.argv[2])))
ref = next(r for r in rows if r["outcome"] == "reference_set")
ref_drift = 0.02 * (int(ref["capture_ns"]) - t0) * 1e-9
worst = 0.0
for r in rows:
    if r["outcome"] != "aligned":
        continue
    ns = int(r["capture_ns"])
    err = float(r["x"]) - (x_at(ns) + ref_drift)
    drift = 0.02 * (ns - t0) * 1e-9
    print(f"sweep at {ns * 1e-9:.2f} s: drift {drift:.3f} m, corrected by {float(r['correction_m']):.3f} m, error {err:+.4f} m")
    worst = max(worst, abs(err))
print(f"worst error {worst:.4f} m")
sys.exit(0 if worst < 0.02 else 1)
PY

# 3. A pose file that stops at 9 s and resumes at 12 s.
awk -F, -v a="$(( $(sed -n 2p "$truth" | cut -d, -f1) + 8000000000 ))" \
  -v b="$(( $(sed -n 2p "$truth" | cut -d, -f1) + 11000000000 ))" \
  'NR == 1 || $1 < a || $1 > b' "$truth" > "$tmp/gap.csv"
"$PER" --lidar "$tmp/rec" --poses "$tmp/gap.csv" --no-link > "$tmp/gap.out" 2>&1 \
  || fail "a gap in the poses: exit $?"
cat "$tmp/gap.out"
grep -q "(the pose file does not cover this time); lines are dropped" "$tmp/gap.out" \
  || fail "a gap in the poses was not reported"
grep -q "base poses again from LIDAR line" "$tmp/gap.out" || fail "the poses' return was not reported"
grep -q "without a base pose 1[12][0-9] (1 outages)" "$tmp/gap.out" \
  || fail "3 s without poses are ~120 lines: $(grep '^lidar:' "$tmp/gap.out")"

# 4. Broken files: line 100 with 5 beams too few (its ranges shortened to match), then the ranges
# cut inside line 600.
cp -r "$tmp/rec" "$tmp/bad"
python3 - "$tmp/bad/lidar" <<'PY'
import sys
d = sys.argv[1]
rows = open(d + "/scans.csv").read().splitlines()
data = open(d + "/ranges.f32", "rb").read()
beams = 1081
c = rows[101].split(",")
c[5] = str(beams - 5)
rows[101] = ",".join(c)
data = data[: 100 * beams * 4] + data[100 * beams * 4 + 20 :]
open(d + "/scans.csv", "w").write("\n".join(rows) + "\n")
open(d + "/ranges.f32", "wb").write(data[: 600 * beams * 4 - 20 + 1000])
PY
"$PER" --lidar "$tmp/bad" --poses "$truth" --no-link > "$tmp/bad.out" 2>&1 || fail "broken files: exit $?"
cat "$tmp/bad.out"
grep -q "LIDAR line 101 refused (1 so far): line scan with 1076 beams (expected 1081)" "$tmp/bad.out" \
  || fail "the short line was not refused"
grep -q "row 601: ranges.f32 ends inside this line" "$tmp/bad.out" || fail "the cut ranges were not reported"
grep -q "^lidar: lines read 600, refused 1," "$tmp/bad.out" || fail "600 lines before the cut"

# 5. A live stream that stopped without its end row: read to its last line, waited out.
mkdir -p "$tmp/dead/lidar"
cp "$tmp/rec/lidar/"* "$tmp/dead/lidar/"
{ echo "live: true"; sed -n '/^lidar:/,$p' "$tmp/rec/dataset.yaml"; } > "$tmp/dead/dataset.yaml"
timeout 60 "$PER" --lidar "$tmp/dead" --poses "$truth" --no-link --stream-timeout 1 > "$tmp/dead.out" 2>&1
rc=$?
cat "$tmp/dead.out"
[ $rc = 0 ] || fail "a stopped stream: exit $rc"
grep -q "live LIDAR stream" "$tmp/dead.out" || fail "not taken as live"
grep -q "no new line for 1.0 s: the stream stopped without its end row" "$tmp/dead.out" \
  || fail "the stopped stream was not reported"
grep -q "^aicp: sweeps 6, aligned 5," "$tmp/dead.out" || fail "the live stream's lines were not all used"

# 6. Refused at the start, with the reason.
mkdir -p "$tmp/nolidar"
sed '/^lidar:/,$d' "$tmp/rec/dataset.yaml" > "$tmp/nolidar/dataset.yaml"
"$PER" --lidar "$tmp/nolidar" --poses "$truth" --no-link > "$tmp/nl.out" 2>&1
rc=$?
[ $rc = 2 ] && grep -q "has no lidar section" "$tmp/nl.out" || fail "no lidar: exit $rc $(cat "$tmp/nl.out")"
"$PER" --lidar "$tmp/rec" --no-link > "$tmp/np.out" 2>&1
rc=$?
[ $rc = 1 ] && grep -q "needs the base poses" "$tmp/np.out" || fail "no poses: exit $rc $(cat "$tmp/np.out")"
printf 'time_ns,x,y\n1,2,3\n' > "$tmp/short.csv"
"$PER" --lidar "$tmp/rec" --poses "$tmp/short.csv" --no-link > "$tmp/sp.out" 2>&1
rc=$?
[ $rc = 2 ] && grep -q "no column z" "$tmp/sp.out" || fail "a bad pose file: exit $rc $(cat "$tmp/sp.out")"
echo "PASS: AICP on a recording: aligned with true and drifting poses; gaps, broken lines, cut files and a stopped stream reported"
