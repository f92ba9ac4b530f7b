#!/usr/bin/env bash
# Installs what is missing (Debian 12, as root), then configures and builds gaitlab into build/.
# Idempotent: when every package is present it skips apt entirely.
set -euo pipefail
cd "$(dirname "$0")/.."
# clang-14 and libclang-rt-14-dev (libFuzzer, ASan and UBSan runtimes) are for tools/fuzz.sh;
# libjs-three (three.js, inlined into `gaitlab replay` pages) and chromium (its browser test).
# python3-dev, python3-pytest and pybind11-dev for the Python module (python/) and its tests.
# libmujoco-dev: the second physics engine (--engine mujoco; core/physics_mujoco.hpp).
packages=(build-essential cmake pkg-config git clang-format ccache clang-14 libclang-rt-14-dev
  libeigen3-dev libbullet-dev libnlopt-cxx-dev libceres-dev liburdfdom-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-numpy
  libjs-three chromium libopenmpi-dev openmpi-bin python3-dev python3-pytest pybind11-dev
  libmujoco-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
werror=OFF; [ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGAITLAB_WERROR="${GAITLAB_WERROR:-$werror}" \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build build -j"$(nproc)"
