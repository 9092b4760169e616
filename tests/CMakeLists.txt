# One folder of tests per module; each folder's CMakeLists.txt uses rotorftc_test().
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT name IN_LIST ROTORFTC_EXCLUDE AND NOT "tests/${name}" IN_LIST ROTORFTC_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()
