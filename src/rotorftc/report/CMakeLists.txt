# Figures and summary tables from run directories (gnuplot scripts + data, rendered by gnuplot).
rotorftc_module(NAME report
  SOURCES log_table.cpp run_info.cpp run_labels.cpp gnuplot.cpp figure_script.cpp plot.cpp summary.cpp
  DEPS rotorftc::text nlohmann_json::nlohmann_json yaml-cpp)
