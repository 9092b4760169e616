#!/usr/bin/env bash
# Configures and builds one configuration: scripts/build.sh [main|release|sanitize] (default
# release). main: the `rotorftc` tool alone (no tests, benchmarks or Python module: what
# scripts/setup.sh main installs is enough); release: the tool, tests, benchmarks and, when
# pybind11 is installed, the Python module; both in build/.
# The sanitizer build leaves out the Python module: an ASan-instrumented extension needs the
# ASan runtime preloaded into the interpreter, and the module's C++ is the release build's.
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
case "$config" in
  main)     cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DROTORFTC_BUILD_TESTS=OFF \
              -DROTORFTC_BUILD_BENCH=OFF -DROTORFTC_BUILD_PYTHON=OFF >/dev/null ;;
  release)  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DROTORFTC_BUILD_TESTS=ON \
              -DROTORFTC_BUILD_BENCH=ON -UROTORFTC_BUILD_PYTHON >/dev/null ;;
  sanitize) cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
              -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DROTORFTC_SANITIZE=ON \
              -DROTORFTC_BUILD_BENCH=OFF -DROTORFTC_BUILD_PYTHON=OFF >/dev/null ;;
  *) echo "usage: scripts/build.sh [main|release|sanitize]" >&2; exit 2 ;;
esac
dir=build; [ "$config" = sanitize ] && dir=build-sanitize
cmake --build "$dir" -j"$(nproc)"
