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
# libFuzzer targets under fuzz/ (clang only; scripts/fuzz.sh builds them in build-fuzz/).
option(ROTORFTC_FUZZ "Build the libFuzzer targets (clang; every library with ASan and UBSan)" OFF)
if(ROTORFTC_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ROTORFTC_FUZZ needs clang (libFuzzer): configure with "
          "-DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()
# Tests and benchmarks only when rotorftc is the top-level project (not under add_subdirectory).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(rotorftc_top_level ON)
else()
  set(rotorftc_top_level OFF)
endif()
option(ROTORFTC_BUILD_TESTS "Build the unit and integration tests" ${rotorftc_top_level})
option(ROTORFTC_BUILD_BENCH "Build the Google Benchmark suite" ${rotorftc_top_level})
option(ROTORFTC_PIC "Position-independent libraries (needed by the Python module and by a user's shared libraries)" ON)
set(ROTORFTC_EXCLUDE "" CACHE STRING "Modules (and their test folders) to leave out, for development")

include(GNUInstallDirs)
include(cmake/RotorftcOptions.cmake)

# Dependencies: all from Debian packages (see docs/dependencies.md for why each is here).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src)
include(cmake/RotorftcInstall.cmake)

# The Python module (python/, docs/python.md): pybind11 and numpy from Debian, for Debian's
# /usr/bin/python3 (not whichever python3 is first on the PATH). On by default when found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(rotorftc_python_default ON)
else()
  set(rotorftc_python_default OFF)
endif()
option(ROTORFTC_BUILD_PYTHON "Build the Python module (needs pybind11)" ${rotorftc_python_default})
if(ROTORFTC_BUILD_PYTHON)
  if(NOT ROTORFTC_PIC)
    message(FATAL_ERROR "ROTORFTC_BUILD_PYTHON needs ROTORFTC_PIC=ON (the module links the "
            "libraries into a shared object)")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "ROTORFTC_BUILD_PYTHON is ON but pybind11 was not found for "
            "${Python3_EXECUTABLE}: run `bash scripts/setup.sh` (installs python3-pybind11)")
  endif()
  add_subdirectory(python)
endif()

if(ROTORFTC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(ROTORFTC_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

if(ROTORFTC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
