#!/usr/bin/env bash
# Configures and builds one configuration: scripts/build.sh [release|sanitize] (default release).
# The sanitizer build leaves out the Python module: an ASan-instrumented extension needs the
# ASan runtime preloaded into the interpreter, and the module's C++ is the release build's.
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
case "$config" in
  release)  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null ;;
  sanitize) cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
              -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DROTORFTC_SANITIZE=ON \
              -DROTORFTC_BUILD_BENCH=OFF -DROTORFTC_BUILD_PYTHON=OFF >/dev/null ;;
  *) echo "usage: scripts/build.sh [release|sanitize]" >&2; exit 2 ;;
esac
dir=build; [ "$config" = sanitize ] && dir=build-sanitize
cmake --build "$dir" -j"$(nproc)"
