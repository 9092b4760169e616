#pragma once
// Human labels of a run for paper figures ("20% loss on rotor 1 at 10 s", "INDI + MRAC",
// "calm air"), from the run directory's scenario.yaml rather than its run id.
#include <filesystem>
#include <string>

namespace rotorftc::report {

struct RunLabels {
  std::string fault;        // "20% loss on rotor 1 at 10 s", "rotor 1 lost at 10 s", "no fault"
  std::string fault_short;  // "20% loss", "rotor 1 lost", "no fault" (legends across runs)
  std::string controller;   // "INDI + MRAC", "INDI alone", "fault-tolerant INDI" (ftc_indi)
  std::string air;          // "calm air", "Dryden turbulence", "mean wind 3 m/s"

  /// The non-empty parts joined with ", " (empty when nothing is known).
  std::string summary() const;
};

/// Reads run_dir/scenario.yaml (as `rotorftc run` writes it; absent keys take the scenario
/// defaults). Without the file, or when it cannot be parsed, every label is empty: the caller
/// falls back to the run id.
RunLabels read_run_labels(const std::filesystem::path& run_dir);

/// A loss fraction as a percentage: 0.2 -> "20%", 0.505 -> "50.5%".
std::string percent_text(double fraction);

}  // namespace rotorftc::report
