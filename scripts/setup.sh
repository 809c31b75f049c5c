#!/usr/bin/env bash
# Installs what apverify needs from Debian's packages (idempotent) and builds
# it in ./build. Run as root (or with sudo available) on Debian 12.
# Environment: JOBS (parallel compile jobs, default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libsimbody-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libfcl-dev
  libceres-dev libnlopt-cxx-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox fonts-dejavu-core
  chromium  # the report's render test (headless)
  liburdfdom-dev libtinyxml2-dev libassimp-dev  # URDF, SRDF and COLLADA import
  libopenmpi-dev openmpi-bin  # distributed campaigns (mpirun apverify campaign)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
