#!/usr/bin/env bash
# The installed package (cmake --install): a program outside the tree finds it with
# find_package(legato), links legato::estimator and the offline reader, and on a short log gives
# legato-estimate's online estimate byte for byte (the flags that change the ABI travel with the
# targets). The installed headers include nothing of the drivers, the link, the VO or AICP.
set -u
BIN=${LEGATO_BIN:?}
SRC=${LEGATO_SOURCE_DIR:?}
BUILD=${LEGATO_BUILD_DIR:?}
. "$(dirname "$0")/lib.sh"

cmake --install "$BUILD" --prefix "$TMP/prefix" >"$TMP/install.log" 2>&1 ||
  { cat "$TMP/install.log"; echo "FAIL: cmake --install"; exit 1; }
for f in lib/cmake/legato/legatoConfig.cmake lib/cmake/legato/legatoTargets.cmake \
         include/legato/estimator/estimator.hpp include/legato/config/robot_config.hpp \
         include/legato/offline/dataset.hpp bin/legato-estimate bin/legato-import \
         bin/legato-urdf bin/legato-xacro \
         share/legato/plot_run.py; do
  [ -e "$TMP/prefix/$f" ] || fail "not installed: $f"
done
for d in drivers link wire vo aicp runtime; do
  [ ! -e "$TMP/prefix/include/legato/$d" ] || fail "installed include/legato/$d"
done
if grep -rhoE '#include "legato/(drivers|link|wire|vo|aicp|runtime)/' "$TMP/prefix/include"; then
  fail "an installed header includes a driver, link, VO or AICP header"
fi
grep -q -- "-march=x86-64-v3" "$TMP/prefix/lib/cmake/legato/legatoTargets.cmake" ||
  fail "legato::estimator does not carry -march"
grep -q "EIGEN_GEMM_TO_COEFFBASED_THRESHOLD=64" "$TMP/prefix/lib/cmake/legato/legatoTargets.cmake" ||
  fail "legato::estimator does not carry the Eigen setting"

cmake -S "$SRC/offline/examples/consumer" -B "$TMP/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$TMP/prefix" >"$TMP/cfg.log" 2>&1 ||
  { cat "$TMP/cfg.log"; echo "FAIL: configuring the consumer"; exit 1; }
cmake --build "$TMP/consumer" >"$TMP/build.log" 2>&1 ||
  { cat "$TMP/build.log"; echo "FAIL: building the consumer"; exit 1; }

"$BIN/legato-sim" record --scenario exp1 --duration 12 --imu mems --no-camera --no-lidar \
  --out "$TMP/rec" >/dev/null || { echo "FAIL: legato-sim record"; exit 1; }
"$TMP/consumer/my_estimator" "$SRC/config/hyq.yaml" "$TMP/rec" "$TMP/mine.tum" ||
  fail "my_estimator failed"
"$TMP/prefix/bin/legato-estimate" --config "$SRC/config/hyq.yaml" --dataset "$TMP/rec" \
  --out "$TMP/est" --no-truth --quiet >/dev/null || fail "installed legato-estimate failed"
[ "$(grep -vc '^#' "$TMP/mine.tum")" -gt 9000 ] || fail "my_estimator wrote $(wc -l <"$TMP/mine.tum") rows"
cmp "$TMP/mine.tum" "$TMP/est/estimate.tum" || fail "the consumer's estimate differs from legato-estimate's"

finish test_consumer
