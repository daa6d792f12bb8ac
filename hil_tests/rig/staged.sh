#!/usr/bin/env bash
# Runs COMMAND (the HIL tests' ctest; scripts/test_hil.sh) inside the HIL VM with the rig staged on
# the guest's tmpfs, so that no test waits on the 9p share while it runs (why: rig_lib.sh, at
# RIG_STAGE):
# - copies of BUILD/bin's programs and of BUILD/hil_rig_cache (the offline runs and the players'
#   prepared runs, made on the host);
# - the shared libraries of those programs and the tools the rig runs, read once from the host's
#   root (mounted with cache=loose, so later execs find them in the guest's page cache);
# - the tests' work folders (RIG_STAGE/work/<test>), copied back to BUILD/hil_rig afterwards.
# Exits with COMMAND's status.
#   staged.sh BUILD COMMAND...
set -uo pipefail
[ $# -ge 2 ] || { echo "usage: staged.sh BUILD COMMAND..." >&2; exit 2; }
build="$(cd "$1" && pwd)" || exit 2
shift
stage="$(mktemp -d /tmp/legato_stage.XXXXXX)" || exit 2
mkdir -p "$stage/bin" "$stage/work"
programs=()
for b in legato legato-alloc-count legato-sim legato-state-reader legato-perception; do
  if [ -x "$build/bin/$b" ]; then
    cp "$build/bin/$b" "$stage/bin/" || exit 2
    programs+=("$stage/bin/$b")
  fi
done
if [ -d "$build/hil_rig_cache" ]; then cp -r "$build/hil_rig_cache" "$stage/" || exit 2; fi
tools=(awk basename bash candump canplayer cat chrt cp cut dirname findmnt grep head ip kill
       mkdir mktemp od pgrep rm sed seq sha256sum sleep sort sysctl tail tee timeout tr wc)
{
  for p in "${programs[@]}"; do ldd "$p" | awk '$2 == "=>" && $3 ~ /^\// { print $3 }'; done
  for t in "${tools[@]}"; do type -P "$t" || true; done
} | sort -u | xargs -r cat >/dev/null 2>&1
echo "staged.sh: the rig staged in $stage ($(du -sh "$stage" | cut -f1), ${SECONDS} s)"

export RIG_STAGE="$stage"
"$@"
rc=$?

mkdir -p "$build/hil_rig"
for d in "$stage"/work/*/; do
  [ -d "$d" ] || continue
  name="$(basename "$d")"
  rm -rf "${build:?}/hil_rig/$name"
  cp -r "$d" "$build/hil_rig/$name" || echo "staged.sh: could not copy $name back to $build/hil_rig" >&2
done
exit $rc
