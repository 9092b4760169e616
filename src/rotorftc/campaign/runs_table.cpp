#include "rotorftc/campaign/runs_table.hpp"

#include "rotorftc/text/csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "rotorftc/campaign/sampler.hpp"
#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::campaign {

namespace {

// Columns before the varied keys, and the derived columns right after them.
const std::vector<std::string> kLeading = {"index", "point", "replicate", "seed"};
const std::vector<std::string> kDerived = {"fault_rotor", "fault_loss", "turbulence"};

std::string opt(double v, bool present) {
  return present && std::isfinite(v) ? number_text(v) : std::string();
}

std::string one_line(std::string s) {
  for (auto& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

void add_leading(std::vector<std::string>& f, const RunSpec& r) {
  f.push_back(std::to_string(r.index));
  f.push_back(std::to_string(r.point));
  f.push_back(std::to_string(r.replicate));
  f.push_back(std::to_string(r.seed));
  for (const auto& v : r.values) f.push_back(v);
}

}  // namespace

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"status",
                                  "status_time_s",
                                  "fault_onset_s",
                                  "position_rmse_m",
                                  "position_rmse_after_fault_m",
                                  "max_position_error_m",
                                  "max_position_error_after_fault_m",
                                  "max_altitude_loss_m",
                                  "position_rmse_settled_m",
                                  "attitude_rmse_rad",
                                  "yaw_rmse_rad",
                                  "max_tilt_rad"};
    for (const char* name :
         {"rotor_speed_max_rpm_", "rotor_speed_mean_rpm_", "rotor_saturation_fraction_"})
      for (int i = 1; i <= 4; ++i) c.push_back(name + std::to_string(i));
    for (const char* name : {"recovered", "recovery_time_s", "control_steps", "message"})
      c.push_back(name);
    return c;
  }();
  return cols;
}

std::vector<std::string> runs_header(const std::vector<std::string>& varied_keys) {
  std::vector<std::string> h = kLeading;
  h.insert(h.end(), varied_keys.begin(), varied_keys.end());
  h.insert(h.end(), kDerived.begin(), kDerived.end());
  h.insert(h.end(), metric_columns().begin(), metric_columns().end());
  return h;
}

std::string format_row(const RunSpec& r, const scenario::Scenario& s, const scenario::Metrics& m) {
  std::vector<std::string> f;
  f.reserve(kLeading.size() + r.values.size() + kDerived.size() + metric_columns().size());
  add_leading(f, r);
  const bool has_fault = !s.faults.empty();
  f.push_back(has_fault ? std::to_string(s.faults.front().rotor + 1) : "");
  f.push_back(has_fault ? number_text(s.faults.front().loss) : "");
  f.push_back(s.wind.dryden.enabled ? "true" : "false");
  const bool fault = m.fault_onset_s >= 0;
  f.push_back(m.status);
  f.push_back(number_text(m.status_time_s));
  f.push_back(opt(m.fault_onset_s, fault));
  f.push_back(number_text(m.position_rmse_m));
  f.push_back(opt(m.position_rmse_after_fault_m, fault));
  f.push_back(number_text(m.max_position_error_m));
  f.push_back(opt(m.max_position_error_after_fault_m, fault));
  f.push_back(opt(m.max_altitude_loss_m, fault));
  f.push_back(opt(m.position_rmse_settled_m, fault));
  f.push_back(number_text(m.attitude_rmse_rad));
  f.push_back(number_text(m.yaw_rmse_rad));
  f.push_back(number_text(m.max_tilt_rad));
  for (const auto* a :
       {&m.rotor_speed_max_rpm, &m.rotor_speed_mean_rpm, &m.rotor_saturation_fraction})
    for (const double v : *a) f.push_back(number_text(v));
  f.push_back(m.recovered ? "true" : "false");
  f.push_back(opt(m.recovery_time_s, fault));
  f.push_back(std::to_string(m.control_steps));
  f.push_back(one_line(m.status_reason));
  return io::join_csv(f);
}

std::string error_row(const RunSpec& r, std::size_t n_varied, const std::string& message) {
  std::vector<std::string> f;
  add_leading(f, r);
  f.resize(kLeading.size() + n_varied);
  f.resize(f.size() + kDerived.size());
  f.push_back("error");
  f.resize(f.size() + metric_columns().size() - 2);
  f.push_back(one_line(message));
  return io::join_csv(f);
}

std::vector<std::string> read_header(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {};
  io::LineReader in(path.string(), io::kMaxRunsLineBytes, io::kMaxRunsCsvBytes);
  std::string line;
  bool terminated = false;
  if (!in.next(&line, &terminated) || !terminated) return {};
  return io::split_csv(line);
}

std::int64_t row_index(std::string_view line) {
  std::int64_t v = 0;
  std::size_t i = 0;
  for (; i < line.size() && line[i] >= '0' && line[i] <= '9'; ++i) {
    if (v > kMaxRuns * 10) return -1;
    v = v * 10 + (line[i] - '0');
  }
  if (i == 0 || i >= line.size() || line[i] != ',') return -1;
  return v;
}

std::string row_field(std::string_view line, std::size_t field) {
  const auto f = io::split_csv(line);
  return field < f.size() ? f[field] : std::string();
}

std::int64_t scan_runs_file(const std::filesystem::path& path,
                            const std::vector<std::string>& expected_header, std::int64_t runs,
                            std::vector<bool>* done, std::size_t* dropped,
                            std::vector<std::int64_t>* repeated,
                            const std::function<void(std::int64_t, const std::string&)>& append) {
  io::LineReader in(path.string(), io::kMaxRunsLineBytes, io::kMaxRunsCsvBytes);
  std::string line;
  bool terminated = false;
  if (!in.next(&line, &terminated) || !terminated) {
    if (!line.empty()) ++*dropped;
    return 0;  // empty, or the header itself cut short
  }
  if (io::split_csv(line) != expected_header)
    throw io::InputError(io::located(
        path.string(), 1,
        "the header differs from this campaign's runs.csv columns (another campaign?)"));
  std::int64_t kept = 0;
  const std::size_t fields = expected_header.size();
  while (in.next(&line, &terminated)) {
    if (!terminated) {  // no newline: a row cut short by an interruption
      if (!line.empty()) ++*dropped;
      break;
    }
    const std::int64_t index = row_index(line);
    if (index < 0 || index >= runs || io::split_csv(line).size() != fields) {
      ++*dropped;
      continue;
    }
    if ((*done)[static_cast<std::size_t>(index)]) {
      ++*dropped;
      if (repeated != nullptr) repeated->push_back(index);
      continue;
    }
    (*done)[static_cast<std::size_t>(index)] = true;
    line += '\n';
    append(index, line);
    ++kept;
  }
  return kept;
}

void sort_runs_file(const std::filesystem::path& path) {
  struct Entry {
    std::int64_t index;
    std::uint64_t offset;
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(io::located(path.string(), 0, "cannot be read"));
  std::string header, line;
  std::getline(in, header);
  std::vector<Entry> entries;
  bool sorted = true;
  for (;;) {
    const auto offset = static_cast<std::uint64_t>(in.tellg());
    if (!std::getline(in, line)) break;
    const Entry e{row_index(line), offset};
    sorted = sorted && (entries.empty() || entries.back().index < e.index);
    entries.push_back(e);
  }
  if (sorted) return;
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.index < b.index; });
  // Rewritten by rename: callers hold the directory's lock (DirLock), so no other process
  // appends meanwhile. Written whole or not at all (io::IoError).
  io::AtomicFile out(path.string());
  out.write(header + '\n');
  in.clear();
  for (const auto& e : entries) {
    in.seekg(static_cast<std::streamoff>(e.offset));
    std::getline(in, line);
    out.write(line + '\n');
  }
  if (!in) throw io::InputError(io::located(path.string(), 0, "changed while being sorted"));
  out.commit();
}

}  // namespace rotorftc::campaign
