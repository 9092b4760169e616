#!/usr/bin/env bash
# libFuzzer targets of the input parsers (fuzz/, docs/testing.md "Fuzzing"), built with clang,
# ASan and UBSan in build-fuzz/.
#   scripts/fuzz.sh              build, then every target for the short test budget (ctest -L fuzz)
#   scripts/fuzz.sh long [MIN] [TARGET ...]
#                                build, then each TARGET (default: all six) for MIN minutes
#                                (default 10), one after the other; new inputs go to
#                                build-fuzz/corpus/<target>/, findings to build-fuzz/artifacts/
#   scripts/fuzz.sh build        build only
# Targets: scenario campaign vehicle command_csv runs_csv set px4_params. Exit status non-zero on a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-smoke}"
all=(scenario campaign vehicle command_csv runs_csv set px4_params)
command -v clang++ >/dev/null || {
  echo "fuzz: clang++ is missing: bash scripts/setup.sh installs clang (docs/dependencies.md)" >&2
  exit 2
}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DROTORFTC_FUZZ=ON -DROTORFTC_BUILD_TESTS=OFF \
  -DROTORFTC_BUILD_BENCH=OFF -DROTORFTC_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${all[@]/#/fuzz_}"
case "$mode" in
  build) ;;
  smoke) ctest --test-dir build-fuzz -L fuzz --output-on-failure -j"$(nproc)" ;;
  long)
    minutes="${2:-10}"
    shift $(( $# >= 2 ? 2 : $# ))
    targets=("$@")
    ((${#targets[@]})) || targets=("${all[@]}")
    for t in "${targets[@]}"; do
      mkdir -p "build-fuzz/corpus/$t" build-fuzz/artifacts
      echo "fuzz: $t for $minutes min"
      rc=0
      ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "build-fuzz/fuzz/fuzz_$t" -max_total_time=$((minutes * 60)) -timeout=30 -rss_limit_mb=2048 \
        -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t-" \
        "build-fuzz/corpus/$t" "fuzz/corpus/$t" >"build-fuzz/fuzz_$t.log" 2>&1 || rc=$?
      grep -E "DONE|ERROR|FINDING|stat::number_of_executed_units|stat::peak_rss_mb" \
        "build-fuzz/fuzz_$t.log" || true
      [ "$rc" -eq 0 ] || { echo "fuzz: $t: finding (see build-fuzz/fuzz_$t.log)" >&2; exit 1; }
    done ;;
  *) echo "usage: scripts/fuzz.sh [smoke|build|long [MINUTES] [TARGET ...]]" >&2; exit 2 ;;
esac
