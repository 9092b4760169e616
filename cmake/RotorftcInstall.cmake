# `cmake --install build --prefix P`: the libraries (one static library per module), the public
# headers, the `rotorftc` binary, the data (vehicles, scenarios, campaigns) and a CMake package
# config, so that another project can
#     find_package(rotorftc CONFIG REQUIRED)
#     target_link_libraries(app PRIVATE rotorftc::rotorftc)
# rotorftc::rotorftc links every module; rotorftc::<module> (math, model, control, sim, scenario,
# campaign, ...) link one and what it needs. docs/install.md.
include(CMakePackageConfigHelpers)

get_property(rotorftc_modules GLOBAL PROPERTY ROTORFTC_MODULES)
add_library(rotorftc_all INTERFACE)
target_link_libraries(rotorftc_all INTERFACE ${rotorftc_modules})
set_target_properties(rotorftc_all PROPERTIES EXPORT_NAME rotorftc)
add_library(rotorftc::rotorftc ALIAS rotorftc_all)
install(TARGETS rotorftc_all EXPORT rotorftcTargets)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/rotorftc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
if(TARGET rotorftc)
  set_target_properties(rotorftc PROPERTIES EXPORT_NAME cli)
  install(TARGETS rotorftc EXPORT rotorftcTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/vehicles ${PROJECT_SOURCE_DIR}/scenarios
                  ${PROJECT_SOURCE_DIR}/campaigns
        DESTINATION ${CMAKE_INSTALL_DATADIR}/rotorftc)

set(rotorftc_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/rotorftc)
install(EXPORT rotorftcTargets NAMESPACE rotorftc:: DESTINATION ${rotorftc_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rotorftcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rotorftcConfig.cmake INSTALL_DESTINATION ${rotorftc_cmake_dir}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotorftcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rotorftcConfig.cmake
              ${PROJECT_BINARY_DIR}/rotorftcConfigVersion.cmake
        DESTINATION ${rotorftc_cmake_dir})
