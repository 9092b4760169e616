# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... [-DPYTHON=...] -P this
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f include/rotorftc/scenario/runner.hpp include/rotorftc/control/controller.hpp
          lib/cmake/rotorftc/rotorftcConfig.cmake lib/cmake/rotorftc/rotorftcConfigVersion.cmake
          lib/cmake/rotorftc/rotorftcTargets.cmake share/rotorftc/vehicles/s500.yaml
          share/rotorftc/scenarios/paper/fault50.yaml share/rotorftc/campaigns/quick.yaml
          bin/rotorftc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install test: ${prefix}/${f} was not installed")
  endif()
endforeach()

step("installed rotorftc keys" ${prefix}/bin/rotorftc keys)
if(NOT step_output MATCHES "faults\\[\\]\\.loss")
  message(FATAL_ERROR "install test: `rotorftc keys` of the installed binary lists no faults[].loss")
endif()

# The consumer sees rotorftc only through the prefix (no path into the source or build tree).
step("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp_consumer
     -B ${WORK_DIR}/consumer -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_PREFIX_PATH=${prefix})
step("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
step("run the consumer" ${WORK_DIR}/consumer/cpp_consumer)
message(STATUS "consumer output:\n${step_output}")
if(NOT step_output MATCHES "\"status\": \"completed\"")
  message(FATAL_ERROR "install test: the consumer's flight did not complete:\n${step_output}")
endif()

if(PYTHON)
  file(GLOB pkg ${prefix}/lib/python3/dist-packages/rotorftc/_rotorftc*.so)
  if(NOT pkg)
    message(FATAL_ERROR "install test: the Python module was not installed")
  endif()
  step("import the installed Python module" ${CMAKE_COMMAND} -E env
       PYTHONPATH=${prefix}/lib/python3/dist-packages ${PYTHON}
       ${CMAKE_CURRENT_LIST_DIR}/check_installed.py)
  if(NOT step_output MATCHES "^${prefix}")
    message(FATAL_ERROR "install test: imported ${step_output}, not the installed module")
  endif()
endif()

# Pulled in with add_subdirectory, rotorftc builds neither tests nor benchmarks (configure only).
set(sub ${WORK_DIR}/subdir)
file(MAKE_DIRECTORY ${sub})
file(WRITE ${sub}/CMakeLists.txt "cmake_minimum_required(VERSION 3.20)
project(uses_rotorftc LANGUAGES CXX)
add_subdirectory(${SOURCE_DIR} rotorftc)
if(ROTORFTC_BUILD_TESTS OR ROTORFTC_BUILD_BENCH OR TARGET rotorftc_bench OR TARGET sim_test)
  message(FATAL_ERROR \"tests or benchmarks are on under add_subdirectory\")
endif()
if(NOT TARGET rotorftc::rotorftc OR NOT TARGET rotorftc::control)
  message(FATAL_ERROR \"rotorftc::rotorftc / rotorftc::control missing under add_subdirectory\")
endif()
")
step("configure a project that adds rotorftc as a subdirectory" ${CMAKE_COMMAND} -S ${sub}
     -B ${sub}/build -G ${GENERATOR} -DROTORFTC_BUILD_PYTHON=OFF)
