#!/usr/bin/env bash
# Installs every Debian package deepcap needs (idempotent) and builds Release into build/.
# Usage: scripts/setup.sh [--packages | --sanitized]   (as root, or with sudo available)
#   --packages   the packages only, no build
#   --sanitized  also clang-14 and libFuzzer, and configures build-fuzz/ (clang, ASan, UBSan and
#                libFuzzer's coverage instrumentation) without building: the fuzzers
#                (scripts/fuzz.sh) and the sanitized test suite (scripts/test.sh --sanitize) share it
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake
  libceres-dev libeigen3-dev libopencv-dev libsuitesparse-dev libassimp-dev
  libgflags-dev libgoogle-glog-dev libtorch-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libopenblas0-openmp assimp-testmodels python3 mate-backgrounds libgloo-dev
)
[ "${1:-}" = --sanitized ] && packages+=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)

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

[ "${1:-}" = --packages ] && exit 0
if [ "${1:-}" = --sanitized ]; then
  # -O1 and line tables only (ASan's advice; stack traces keep file and line): the sanitized
  # build compiles a third faster, which CI's 40 minutes need.
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DDEEPCAP_FUZZ=ON > build-fuzz.log 2>&1 || { tail -20 build-fuzz.log; exit 1; }
  exit 0
fi

jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
echo "setup: building with $jobs jobs (log: build.log)"
cmake --build build -j"$jobs" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "setup: done, executables in build/bin/"
