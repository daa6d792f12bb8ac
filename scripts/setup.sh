#!/usr/bin/env bash
# Installs every Debian package legato needs. Idempotent and non-interactive;
# uses sudo when not root. Called by `make demo` and `make test`.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup.sh: not root and no sudo; install the packages listed in $0 by hand" >&2
    exit 1
  fi
fi

# Host build, test and benchmark tools, and the estimator's libraries.
HOST_PKGS=(
  build-essential cmake ninja-build pkg-config
  clang clang-format clang-tidy
  libeigen3-dev libyaml-cpp-dev libfast-float-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libsodium-dev libclang-rt-14-dev libopencv-dev libpcl-dev
  python3 python3-matplotlib python3-numpy
  # Recorded robot logs (offline/importers): ROS 1 bags without a ROS install, and YAML maps.
  python3-yaml python3-rosbag python3-sensor-msgs python3-geometry-msgs python3-nav-msgs
  python3-tf2-msgs
  # Robot descriptions (config/urdf): URDF parsing, and KDL to check our kinematics against.
  liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev
)
# Cross build for the aarch64 preset; its unit tests run under qemu-user. libyaml-cpp-dev cannot
# be installed for two architectures at once, so the cross build takes the arm64 runtime library
# with the host headers (cmake/find_yaml_cpp.cmake).
CROSS_PKGS=(
  crossbuild-essential-arm64 qemu-user
  libyaml-cpp0.7:arm64 libgtest-dev:arm64 libsodium-dev:arm64
)

# Hardware-in-the-loop tests run inside a qemu VM with CAN (hil_tests/vm/run_in_vm.sh): the
# VM's kernels are Debian's, fetched with apt-get download at first use, never installed.
VM_PKGS=(
  qemu-system-x86 busybox-static can-utils rt-tests kmod iproute2 xz-utils
)

missing=()
need() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed" || missing+=("$1"); }

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
fi
export DEBIAN_FRONTEND=noninteractive
updated=0
# Two stages: the arm64 libraries pin the host's libc6 to the same version, which apt resolves
# only once the cross toolchain is in place (one combined call reports "held broken packages").
install_stage() {
  missing=()
  for p in "$@"; do need "$p"; done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ $updated -eq 0 ]; then $SUDO apt-get update -qq; updated=1; fi
  echo "setup.sh: installing ${missing[*]}"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
install_stage "${HOST_PKGS[@]}"
install_stage "${CROSS_PKGS[@]}"
install_stage "${VM_PKGS[@]}"
echo "setup.sh: all packages present"
