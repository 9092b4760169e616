# Dependency arrows point one way: app -> io -> sim -> control/sensors/environment -> model -> math.
foreach(module math param model analysis environment sensors control sim io viewer report scenario campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rotorftc/${module}/CMakeLists.txt AND NOT module IN_LIST ROTORFTC_EXCLUDE)
    add_subdirectory(rotorftc/${module})
  endif()
endforeach()
add_subdirectory(app)
