# A project of its own that uses an installed rotorftc (docs/install.md):
#   cmake --install build --prefix /opt/rotorftc
#   cmake -S examples/cpp_consumer -B consumer -DCMAKE_PREFIX_PATH=/opt/rotorftc
#   cmake --build consumer && ./consumer/cpp_consumer
cmake_minimum_required(VERSION 3.20)
project(rotorftc_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rotorftc 0.1 CONFIG REQUIRED)

add_executable(cpp_consumer main.cpp)
target_link_libraries(cpp_consumer PRIVATE rotorftc::rotorftc)
# The installed scenarios and vehicles (share/rotorftc), found through the package config.
target_compile_definitions(cpp_consumer PRIVATE ROTORFTC_DATA_DIR="${rotorftc_DATA_DIR}")
