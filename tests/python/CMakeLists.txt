# pytest suite of the Python module (docs/python.md), one ctest per file, run with Debian's
# interpreter against the module in build/python. Label `python`.
if(TARGET rotorftc_python)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ROTORFTC_CLI=$<TARGET_FILE:rotorftc>;ROTORFTC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
