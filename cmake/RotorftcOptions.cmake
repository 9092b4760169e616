# Warnings as errors for every rotorftc target, and the optional sanitizer configuration.
add_library(rotorftc_options INTERFACE)
# Exported because the static libraries carry it as a link-only dependency; installed, it keeps
# only its link options (the sanitizer's), never the warning flags.
install(TARGETS rotorftc_options EXPORT rotorftcTargets)
target_compile_options(rotorftc_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Werror)
if(ROTORFTC_SANITIZE)
  target_compile_options(rotorftc_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(rotorftc_options INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(rotorftc_options INTERFACE ROTORFTC_SANITIZE=1)
endif()

if(ROTORFTC_FUZZ)
  # Coverage instrumentation for libFuzzer in every library, and the sanitizers the fuzz targets
  # report through (fuzz/CMakeLists.txt links -fsanitize=fuzzer into each target). Warnings
  # stay on but are not errors here: -Werror is the g++ builds' job, clang warns differently.
  target_compile_options(rotorftc_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    -Wno-error)
  target_link_options(rotorftc_options INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(rotorftc_options INTERFACE ROTORFTC_SANITIZE=1)
endif()

# rotorftc_module(NAME <name> [SOURCES ...] [DEPS ...])
# One library target per folder under src/rotorftc, headers included as "rotorftc/<name>/x.hpp".
function(rotorftc_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  set(target rotorftc_${M_NAME})
  if(M_SOURCES)
    add_library(${target} STATIC ${M_SOURCES})
    # Position-independent, so the static libraries also link into the Python module (python/)
    # and into a user's shared libraries. The sanitizer build has no Python module and keeps
    # its flags as they were.
    # -fno-semantic-interposition: with -fPIC the compiler must assume any global function may
    # be replaced at load time, so it stops inlining them inside their own file (the step loop
    # lost ~5%); no rotorftc symbol is meant to be interposed.
    if(ROTORFTC_PIC AND NOT ROTORFTC_SANITIZE)
      set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      target_compile_options(${target} PRIVATE -fno-semantic-interposition)
    endif()
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} PUBLIC ${M_DEPS} PRIVATE rotorftc_options)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                   $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} INTERFACE ${M_DEPS})
  endif()
  add_library(rotorftc::${M_NAME} ALIAS ${target})
  # Installed and exported as rotorftc::<name> (cmake/RotorftcInstall.cmake).
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME})
  install(TARGETS ${target} EXPORT rotorftcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY ROTORFTC_MODULES ${target})
endfunction()

# rotorftc_test(NAME <name> SOURCES ... DEPS ... [LABELS ...])
function(rotorftc_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} rotorftc_options GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    ROTORFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROTORFTC_CLI="$<TARGET_FILE:rotorftc>")
  gtest_discover_tests(${T_NAME} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
