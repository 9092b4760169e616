// Figures: filled in once the report module lands.
#include "commands.hpp"
namespace rotorftc::app {
void plot_run_dir(const std::string&) {}
}  // namespace rotorftc::app
