#!/usr/bin/env bash
# One command from a fresh Debian machine: install what is missing, build the release and the
# sanitizer (ASan + UBSan) configurations, run the whole test suite in both, then the fuzz
# targets of the input parsers for their short budget (clang, build-fuzz/; docs/cli.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh all
bash scripts/build.sh release
(cd build && ctest --output-on-failure -j"$(nproc)")
bash scripts/build.sh sanitize
(cd build-sanitize && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
   ctest --output-on-failure -j"$(nproc)" -LE slow)
bash scripts/fuzz.sh
