rotorftc_test(NAME analysis_test SOURCES acai_test.cpp DEPS rotorftc::analysis LABELS unit)
# Not a test: prints the ACAI tables of docs/vehicles.md from the vehicle files.
add_executable(acai_tables acai_tables.cpp)
target_link_libraries(acai_tables PRIVATE rotorftc::analysis yaml-cpp rotorftc_options)
target_compile_definitions(acai_tables PRIVATE ROTORFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
