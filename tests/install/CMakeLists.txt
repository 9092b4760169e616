# `cmake --install` into a temporary prefix, then examples/cpp_consumer configured, built and run
# against it (find_package(rotorftc) from the prefix only), the installed CLI run, and (when the
# Python module is built) `import rotorftc` from the prefix. Not in the sanitizer build: the
# consumer would have to be built with the sanitizer's flags too.
if(NOT ROTORFTC_SANITIZE)
  set(python "")
  if(TARGET rotorftc_python)
    set(python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME install_consumer_test
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
      -DGENERATOR=${CMAKE_GENERATOR}
      -DPYTHON=${python}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install_consumer_test PROPERTIES LABELS install TIMEOUT 300)
endif()
