#!/usr/bin/env bash
# legato-perception survives bad input (issue: a missing or corrupt image file, wrong sizes, an
# empty depth image): each is refused with a message naming the file and the reason, the
# program keeps going, tracks the good frames and exits 0. Bad arguments and a folder that is no
# sequence exit with a reason.
# Usage: test_cli.sh path/to/legato-perception path/to/legato-sim
set -u
PER="$1"
SIM="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 14 s of exp1 at 256 x 256, 5 Hz: 70 frames in legato's layout.
"$SIM" record --scenario exp1 --duration 14 --imu fog --no-lidar --camera-size 256x256 \
  --camera-rate 5 --out "$tmp/seq" > "$tmp/rec.out" 2>&1 || fail "legato-sim record: $(tail -3 "$tmp/rec.out")"
"$PER" --source "$tmp/seq" --out "$tmp/clean.csv" > "$tmp/clean.out" 2>&1 \
  || fail "clean run exited $?: $(tail -5 "$tmp/clean.out")"
clean_windows=$(($(wc -l < "$tmp/clean.csv") - 1))
[ "$clean_windows" -ge 3 ] || fail "clean run: only $clean_windows windows"

cam="$tmp/seq/camera"
rm "$cam/grey/000020.pgm"                                   # missing file
head -c 100 "$cam/grey/000040.pgm" > "$tmp/t" && mv "$tmp/t" "$cam/grey/000040.pgm"  # truncated
printf 'this is not an image\n' > "$cam/depth/000041.pgm"  # corrupt
printf 'P5\n100 80\n255\n' > "$cam/grey/000045.pgm"         # wrong size
head -c 8000 /dev/zero >> "$cam/grey/000045.pgm"
: > "$cam/depth/000050.pgm"                                 # empty depth file
"$PER" --source "$tmp/seq" --out "$tmp/bad.csv" --log "$tmp/frames.csv" > "$tmp/bad.out" \
  2> "$tmp/bad.err"
rc=$?
[ $rc -eq 0 ] || fail "bad-input run exited $rc: $(tail -5 "$tmp/bad.err")"
grep -q "000020.pgm: no such file" "$tmp/bad.err" || fail "missing file not reported: $(cat "$tmp/bad.err")"
grep -q "000040.pgm: not a readable image" "$tmp/bad.err" || fail "truncated file not reported"
grep -q "depth/000041.pgm: expected a 16-bit depth PGM" "$tmp/bad.err" || fail "corrupt depth not reported"
grep -q "000045.pgm refused: grey image of 100x80, the camera is 256x256" "$tmp/bad.err" \
  || fail "wrong size not reported: $(grep 000045 "$tmp/bad.err")"
grep -q "depth/000050.pgm: expected a 16-bit depth PGM" "$tmp/bad.err" || fail "empty depth not reported"
grep -q "frames read 66, skipped 4 (unreadable), refused 1 (bad input)" "$tmp/bad.out" \
  || fail "summary: $(grep frames "$tmp/bad.out")"
bad_windows=$(($(wc -l < "$tmp/bad.csv") - 1))
[ "$bad_windows" -ge $((clean_windows - 1)) ] || fail "bad input cost windows: $bad_windows of $clean_windows"
tracked=$(grep -c ",tracked," "$tmp/frames.csv")
[ "$tracked" -ge 60 ] || fail "only $tracked frames tracked"

# An all-zero depth image (the stereo found nothing) is a VO failure, reported, not a crash.
{ printf 'P5\n256 256\n65535\n'; head -c $((256 * 256 * 2)) /dev/zero; } > "$cam/depth/000055.pgm"
"$PER" --source "$tmp/seq" > /dev/null 2> "$tmp/nodepth.err" || fail "exit $?"
grep -q "000055.pgm: VO failed (no_depth: mean grey [0-9]*, depth on 0 % of the image" \
  "$tmp/nodepth.err" || fail "no-depth frame not reported: $(grep 000055 "$tmp/nodepth.err")"

# Usage and source errors.
"$PER" > /dev/null 2>&1; [ $? -eq 1 ] || fail "no arguments: not exit 1"
"$PER" --source "$tmp/seq" --pace slow > /dev/null 2>&1; [ $? -eq 1 ] || fail "bad --pace: not exit 1"
mkdir "$tmp/empty"
"$PER" --source "$tmp/empty" > /dev/null 2> "$tmp/e.err"; [ $? -eq 2 ] || fail "not a sequence: not exit 2"
grep -q "no image sequence recognised" "$tmp/e.err" || fail "no reason: $(cat "$tmp/e.err")"
echo "PASS: clean $clean_windows windows; with bad input $bad_windows windows, $tracked frames tracked"
