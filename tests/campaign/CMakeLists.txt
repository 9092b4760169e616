rotorftc_test(NAME campaign_test SOURCES campaign_spec_test.cpp sampler_test.cpp runs_table_test.cpp executor_test.cpp
  DEPS rotorftc::campaign LABELS unit)
rotorftc_test(NAME campaign_cli_test SOURCES campaign_cli_test.cpp DEPS rotorftc::campaign LABELS cli)
target_include_directories(campaign_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
target_include_directories(campaign_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
add_dependencies(campaign_cli_test rotorftc)
# The persistent pool behind the Python module's BatchSimulation (unit label: in the sanitizer run).
rotorftc_test(NAME work_pool_test SOURCES work_pool_test.cpp DEPS rotorftc::campaign LABELS unit)
rotorftc_test(NAME campaign_outputs_test SOURCES campaign_outputs_test.cpp DEPS rotorftc::campaign LABELS cli)
target_include_directories(campaign_outputs_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
add_dependencies(campaign_outputs_test rotorftc)
