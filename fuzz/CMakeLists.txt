# libFuzzer targets (docs/testing.md, "Fuzzing"): configured with clang and -DROTORFTC_FUZZ=ON,
# which builds every library with -fsanitize=fuzzer-no-link,address,undefined
# (cmake/RotorftcOptions.cmake). `scripts/fuzz.sh` does that in build-fuzz/.
#
# Each target checks one contract: an input parses or throws text::InputError (exit 2); anything
# else (another exception, a crash, a sanitizer report, a round trip that fails) is a finding.
# The seed corpus is fuzz/corpus/<target>/ (read only); what a run discovers goes to
# build-fuzz/corpus/<target>/, crashes to build-fuzz/artifacts/.
set(ROTORFTC_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs as a ctest test (label fuzz)")

set(fuzz_targets scenario campaign vehicle command_csv runs_csv set px4_params)
set(fuzz_deps_scenario rotorftc::scenario)
set(fuzz_deps_set rotorftc::scenario)
set(fuzz_deps_campaign rotorftc::campaign)
set(fuzz_deps_vehicle rotorftc::io)
set(fuzz_deps_command_csv rotorftc::scenario)
set(fuzz_deps_runs_csv rotorftc::campaign)
set(fuzz_deps_px4_params rotorftc::io)

foreach(t ${fuzz_targets})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE ${fuzz_deps_${t}} rotorftc_options)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE ROTORFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/corpus/${t} ${CMAKE_BINARY_DIR}/artifacts)
  # A short fixed budget per target: new inputs into the build's corpus, the repository's seeds
  # read only; a finding fails the test and leaves its input in artifacts/.
  add_test(NAME fuzz_${t}
           COMMAND fuzz_${t} -max_total_time=${ROTORFTC_FUZZ_SECONDS} -seed=1 -timeout=30
                   -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
                   -artifact_prefix=${CMAKE_BINARY_DIR}/artifacts/${t}-
                   ${CMAKE_BINARY_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  math(EXPR fuzz_timeout "${ROTORFTC_FUZZ_SECONDS} * 3 + 60")
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_timeout}
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endforeach()
