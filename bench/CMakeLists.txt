# Google Benchmark suite (docs/performance.md): every *_bench.cpp here goes into rotorftc_bench.
file(GLOB bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_sources)
  add_executable(rotorftc_bench ${bench_sources})
  target_link_libraries(rotorftc_bench PRIVATE rotorftc_campaign rotorftc_scenario rotorftc_io rotorftc_options
    benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(rotorftc_bench PRIVATE ROTORFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
