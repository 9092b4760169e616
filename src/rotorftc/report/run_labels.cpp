#include "rotorftc/report/run_labels.hpp"

#include "rotorftc/text/format.hpp"
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::report {
namespace {

std::string number_text(double v) { return text::general_text(v, 4); }

template <class T>
T get_or(const YAML::Node& node, const char* key, T fallback) {
  if (!node || !node.IsMap()) return fallback;
  const YAML::Node v = node[key];
  if (!v || v.IsNull()) return fallback;
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    return fallback;
  }
}

struct FaultText {
  std::string full, brief;
};

FaultText describe_fault(const YAML::Node& f) {
  const std::string type = get_or<std::string>(f, "type", "step");
  const int rotor = get_or<int>(f, "rotor", 1);
  const double loss = get_or<double>(f, "loss", 0.0);
  const double t0 = get_or<double>(f, "t_start_s", 0.0);
  const double t_end = get_or<double>(f, "t_end_s", INFINITY);
  const std::string on = " on rotor " + std::to_string(rotor);
  const std::string r = "rotor " + std::to_string(rotor);
  FaultText out;
  if (type == "ramp") {
    const double from = get_or<double>(f, "loss_start", 0.0);
    const double ramp = get_or<double>(f, "ramp_s", 0.0);
    out.brief = "loss ramping to " + percent_text(loss);
    out.full = "loss" + on + " ramping " + percent_text(from) + " to " + percent_text(loss) +
               " from " + number_text(t0) + " s over " + number_text(ramp) + " s";
  } else if (type == "intermittent") {
    const double period = get_or<double>(f, "period_s", 1.0);
    const double duty = get_or<double>(f, "duty", 0.5);
    out.brief = "intermittent " + percent_text(loss) + " loss";
    out.full = "intermittent " + percent_text(loss) + " loss" + on + " from " + number_text(t0) +
               " s (" + number_text(period) + " s period, " + percent_text(duty) + " on)";
  } else if (loss >= 1.0) {
    out.brief = r + " lost";
    out.full = r + " lost at " + number_text(t0) + " s";
  } else {
    out.brief = percent_text(loss) + " loss";
    out.full = percent_text(loss) + " loss" + on + " at " + number_text(t0) + " s";
  }
  if (std::isfinite(t_end)) out.full += ", cleared at " + number_text(t_end) + " s";
  return out;
}

std::string describe_controller(const YAML::Node& c) {
  const std::string type = get_or<std::string>(c, "type", "indi_mrac");
  const bool mrac = get_or<bool>(c ? c["mrac"] : YAML::Node(), "enabled", true);
  if (type == "ftc_indi") return "fault-tolerant INDI";
  if (type == "indi" || !mrac) return "INDI alone";
  return "INDI + MRAC";
}

std::string describe_air(const YAML::Node& w) {
  const bool dryden = get_or<bool>(w ? w["dryden"] : YAML::Node(), "enabled", false);
  double mean = 0.0;
  if (w && w.IsMap() && w["mean_mps"] && w["mean_mps"].IsSequence()) {
    for (const auto& v : w["mean_mps"]) {
      try {
        mean += v.as<double>() * v.as<double>();
      } catch (const YAML::Exception&) {
      }
    }
  }
  mean = std::sqrt(mean);
  std::string out = dryden ? "Dryden turbulence" : (mean > 0 ? "" : "calm air");
  if (mean > 0)
    out += (out.empty() ? "" : ", ") + std::string("mean wind ") + number_text(mean) + " m/s";
  return out;
}

}  // namespace

std::string percent_text(double fraction) { return text::general_text(100.0 * fraction, 3) + "%"; }

std::string RunLabels::summary() const {
  std::string out;
  for (const auto* part : {&fault, &controller, &air}) {
    if (part->empty()) continue;
    out += (out.empty() ? "" : ", ") + *part;
  }
  return out;
}

RunLabels read_run_labels(const std::filesystem::path& run_dir) {
  RunLabels labels;
  const auto file = run_dir / "scenario.yaml";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return labels;
  YAML::Node root;
  try {
    root = YAML::Load(text::read_text_file(file.string()));
  } catch (const YAML::Exception&) {
    return labels;
  } catch (const text::InputError&) {
    return labels;
  }
  if (!root.IsMap()) return labels;
  std::vector<FaultText> faults;
  if (const YAML::Node fs = root["faults"]; fs && fs.IsSequence()) {
    for (const auto& f : fs) {
      if (f.IsMap() && get_or<double>(f, "loss", 0.0) > 0.0) faults.push_back(describe_fault(f));
    }
  }
  if (faults.empty()) {
    labels.fault = labels.fault_short = "no fault";
  }
  for (const auto& f : faults) {
    labels.fault += (labels.fault.empty() ? "" : "; ") + f.full;
    labels.fault_short += (labels.fault_short.empty() ? "" : "; ") + f.brief;
  }
  labels.controller = describe_controller(root["controller"]);
  labels.air = describe_air(root["wind"]);
  return labels;
}

}  // namespace rotorftc::report
