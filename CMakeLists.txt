cmake_minimum_required(VERSION 3.20)
project(rotorftc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROTORFTC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTORFTC_BUILD_TESTS "Build the unit and integration tests" ON)
option(ROTORFTC_BUILD_BENCH "Build the Google Benchmark suite" ON)
set(ROTORFTC_EXCLUDE "" CACHE STRING "Modules (and their test folders) to leave out, for development")

include(cmake/RotorftcOptions.cmake)

# Dependencies: all from Debian packages (see docs/dependencies.md for why each is here).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src)

if(ROTORFTC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(ROTORFTC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
