# Dependency arrows point one way (docs/architecture.md): app -> campaign -> scenario -> io -> sim
# -> control/estimation/sensors/environment -> model -> param -> math; text below io, report and viewer.
foreach(module math text param model analysis environment sensors estimation control sim io viewer report scenario campaign)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rotorftc/${module}/CMakeLists.txt AND NOT module IN_LIST ROTORFTC_EXCLUDE)
    add_subdirectory(rotorftc/${module})
  endif()
endforeach()
add_subdirectory(app)
