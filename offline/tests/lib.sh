# Shared by the offline tests' scripts (sourced): a scratch folder, failures counted, and
# expect CODE PATTERN DESCRIPTION -- COMMAND...: the command's exit code is CODE and its stdout or
# stderr holds PATTERN (grep); its output stays in $TMP/o and $TMP/e for further checks.
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
expect() {
  local code=$1 pattern=$2 what=$3
  shift 4
  "$@" >"$TMP/o" 2>"$TMP/e"
  local rc=$?
  [ "$rc" -eq "$code" ] || { fail "$what: exit $rc, expected $code ($(tail -2 "$TMP/e"))"; return; }
  grep -q -- "$pattern" "$TMP/e" "$TMP/o" || fail "$what: no '$pattern' in: $(tail -3 "$TMP/e")"
}
# finish NAME: the summary line and the exit code.
finish() {
  if [ "$fails" -ne 0 ]; then
    echo "$1: $fails failure(s)"
    exit 1
  fi
  echo "$1: OK"
  exit 0
}
