rotorftc_test(NAME report_test
  SOURCES log_table_test.cpp plot_test.cpp comparison_test.cpp summary_test.cpp
  DEPS rotorftc::report nlohmann_json::nlohmann_json LABELS unit)
