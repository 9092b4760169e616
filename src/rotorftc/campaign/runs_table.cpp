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

// Messages (status reasons, error texts) on one line: line breaks and other control
// characters become spaces, so every row stays one line.
std::string one_line(std::string s) {
  for (auto& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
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

std::vector<std::string> result_columns(int rotor_columns) {
  std::vector<std::string> c = kDerived;
  const auto m = scenario::metric_columns(rotor_columns);
  c.insert(c.end(), m.begin(), m.end());
  c.push_back("message");
  return c;
}

std::vector<std::string> runs_header(const std::vector<std::string>& varied_keys,
                                     int rotor_columns) {
  std::vector<std::string> h = kLeading;
  h.insert(h.end(), varied_keys.begin(), varied_keys.end());
  const auto rest = result_columns(rotor_columns);
  h.insert(h.end(), rest.begin(), rest.end());
  return h;
}

std::vector<std::string> runs_header(const CampaignSpec& c) {
  return runs_header(c.varied_keys(), c.rotor_columns);
}

std::string format_row(const RunSpec& r, const scenario::Scenario& s, const scenario::Metrics& m,
                       int rotor_columns) {
  std::vector<std::string> f;
  add_leading(f, r);
  const bool has_fault = !s.faults.empty();
  f.push_back(has_fault ? std::to_string(s.faults.front().rotor + 1) : "");
  f.push_back(has_fault ? number_text(s.faults.front().loss) : "");
  f.push_back(s.wind.dryden.enabled ? "true" : "false");
  const auto cells = scenario::metric_cells(m, rotor_columns);
  f.insert(f.end(), cells.begin(), cells.end());
  f.push_back(one_line(m.status_reason));
  return text::join_csv(f);
}

std::string error_row(const RunSpec& r, std::size_t n_varied, int rotor_columns,
                      const std::string& message) {
  std::vector<std::string> f;
  add_leading(f, r);
  f.resize(kLeading.size() + n_varied);
  const auto rest = result_columns(rotor_columns);
  const std::size_t start = f.size();
  f.resize(start + rest.size());
  f[start + static_cast<std::size_t>(std::find(rest.begin(), rest.end(), "status") -
                                     rest.begin())] = "error";
  f.back() = one_line(message);
  return text::join_csv(f);
}

bool known_row_status(const std::string& status) {
  const auto& all = scenario::flight_statuses();
  return status == "error" || std::find(all.begin(), all.end(), status) != all.end();
}

bool row_matches_index(const std::vector<std::string>& f, const CampaignSpec& c, std::int64_t index,
                       std::size_t header_size, std::string* why) {
  auto fail = [&](const std::string& w) {
    *why = w;
    return false;
  };
  if (f.size() != header_size)
    return fail(std::to_string(f.size()) + " fields, expected " + std::to_string(header_size));
  if (f[0] != std::to_string(index)) return fail("index '" + f[0] + "' is not in canonical form");
  const RunSpec r = run_spec(c, index);
  if (f[1] != std::to_string(r.point) || f[2] != std::to_string(r.replicate) ||
      f[3] != std::to_string(r.seed))
    return fail("run " + std::to_string(index) + " has point " + std::to_string(r.point) +
                ", replicate " + std::to_string(r.replicate) + " and seed " +
                std::to_string(r.seed) + ", the row says " + f[1] + ", " + f[2] + " and " + f[3]);
  const auto keys = c.varied_keys();
  for (std::size_t i = 0; i < r.values.size(); ++i)
    if (f[kLeading.size() + i] != r.values[i])
      return fail("run " + std::to_string(index) + " has " + keys[i] + " = " + r.values[i] +
                  ", the row says " + f[kLeading.size() + i]);
  const std::size_t status = kLeading.size() + r.values.size() + kDerived.size();
  if (!known_row_status(f[status])) return fail("unknown status '" + f[status] + "'");
  return true;
}

std::vector<std::string> read_header(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return {};
  text::LineReader in(path.string(), text::kMaxRunsLineBytes, text::kMaxRunsCsvBytes);
  std::string line;
  bool terminated = false;
  if (!in.next(&line, &terminated) || !terminated) return {};
  return text::split_csv(line);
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
  const auto f = text::split_csv(line);
  return field < f.size() ? f[field] : std::string();
}

std::int64_t scan_runs_file(const std::filesystem::path& path, const CampaignSpec& c,
                            std::vector<bool>* done, std::size_t* dropped,
                            std::vector<std::int64_t>* repeated,
                            const std::function<void(std::int64_t, const std::string&)>& append,
                            std::string* first_bad) {
  const std::vector<std::string> expected_header = runs_header(c);
  const std::int64_t runs = c.runs();
  text::LineReader in(path.string(), text::kMaxRunsLineBytes, text::kMaxRunsCsvBytes);
  std::string line;
  bool terminated = false;
  if (!in.next(&line, &terminated) || !terminated) {
    if (!line.empty()) ++*dropped;
    return 0;  // empty, or the header itself cut short
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (text::split_csv(line) != expected_header)
    throw text::InputError(text::located(
        path.string(), 1,
        "the header differs from this campaign's runs.csv columns (another campaign?)"));
  std::int64_t kept = 0;
  long line_no = 1;
  auto drop = [&](const std::string& why) {
    ++*dropped;
    if (first_bad != nullptr && first_bad->empty())
      *first_bad = "line " + std::to_string(line_no) + ": " + why;
  };
  while (in.next(&line, &terminated)) {
    ++line_no;
    if (!terminated) {  // no newline: a row cut short by an interruption
      if (!line.empty()) drop("cut short (no newline)");
      break;
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::int64_t index = row_index(line);
    if (index < 0 || index >= runs) {
      drop("no index of this campaign's " + std::to_string(runs) + " runs");
      continue;
    }
    const std::vector<std::string> fields = text::split_csv(line);
    std::string why;
    if (!row_matches_index(fields, c, index, expected_header.size(), &why)) {
      drop(why);
      continue;
    }
    if ((*done)[static_cast<std::size_t>(index)]) {
      drop("run " + std::to_string(index) + " repeated");
      if (repeated != nullptr) repeated->push_back(index);
      continue;
    }
    (*done)[static_cast<std::size_t>(index)] = true;
    append(index, text::join_csv(fields));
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
  if (!in) throw text::InputError(text::located(path.string(), 0, "cannot be read"));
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
  // appends meanwhile. Written whole or not at all (text::IoError).
  text::AtomicFile out(path.string());
  out.write(header + '\n');
  in.clear();
  for (const auto& e : entries) {
    in.seekg(static_cast<std::streamoff>(e.offset));
    std::getline(in, line);
    out.write(line + '\n');
  }
  if (!in) throw text::InputError(text::located(path.string(), 0, "changed while being sorted"));
  out.commit();
}

}  // namespace rotorftc::campaign
