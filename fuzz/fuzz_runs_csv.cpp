// libFuzzer target: a campaign output directory's campaign.yaml and runs.csv, as `merge` and
// `--resume` read them back. The input is CAMPAIGN_YAML NUL RUNS_CSV; without a NUL byte the
// whole input is runs.csv and campaign.yaml is written by campaign_file_text for a small campaign
// whose seed, seeds, samples and sampling bounds come from the first bytes (so the identity
// round trip is fuzzed too). Contract:
// - read_dir_info parses or throws text::InputError; a file rotorftc wrote reads back with its id
//   and the same run layout (run_spec equal for every run);
// - scan_runs_file parses or throws text::InputError; every row kept has an index in [0, runs),
//   once, agrees with its index (row_matches_index), and is in canonical form (join of its split,
//   no CR); the kept rows sort (sort_runs_file) into increasing indices and read back whole.
#include <cstring>
#include <vector>

#include "fuzz_support.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/text/csv.hpp"

namespace {

using namespace rotorftc;

constexpr std::int64_t kMaxFuzzRuns = 4096;  // larger layouts parse but are not scanned

// A small campaign from the first bytes: 1-3 seeds, a two-value grid, 0-3 samples of a uniform
// key with bounds from the bytes.
campaign::CampaignSpec small_campaign(const std::uint8_t* data, std::size_t size) {
  auto byte = [&](std::size_t i) { return i < size ? data[i] : std::uint8_t{0}; };
  campaign::CampaignSpec c;
  c.name = "fuzz";
  c.base_path = "/nonexistent/base.yaml";
  c.seed = byte(0) * 977u + byte(1);
  c.seeds = 1 + byte(2) % 3;
  c.grid.push_back({"faults.0.loss", {"0.25", "0.5"}, 1});
  c.samples = byte(3) % 4;
  if (c.samples > 0) {
    campaign::SampledKey k;
    k.key = "faults.0.t_start_s";
    k.lo = byte(4) / 7.0;
    k.hi = k.lo + 1.0 + byte(5) / 3.0;
    c.sampled.push_back(k);
  }
  c.rotor_columns = 1 + byte(6) % 8;
  return c;
}

void check_rows(const fuzz::fs::path& dir, const campaign::CampaignSpec& layout) {
  const std::int64_t runs = layout.runs();
  const fuzz::fs::path file = dir / campaign::kRunsFile;
  const std::vector<std::string> header = campaign::runs_header(layout);
  std::vector<bool> done(static_cast<std::size_t>(runs), false), seen(done);
  std::size_t dropped = 0;
  std::vector<std::int64_t> repeated;
  std::string kept = text::join_csv(header);
  const std::int64_t n = campaign::scan_runs_file(
      file, layout, &done, &dropped, &repeated, [&](std::int64_t index, const std::string& line) {
        if (index < 0 || index >= runs || seen[static_cast<std::size_t>(index)])
          fuzz::finding("scan_runs_file kept an index out of range or twice");
        seen[static_cast<std::size_t>(index)] = true;
        if (campaign::row_index(line) != index) fuzz::finding("row_index disagrees with scan");
        if (line.empty() || line.back() != '\n' || line.find('\r') != std::string::npos)
          fuzz::finding("a kept row is not one canonical line");
        const auto fields = text::split_csv(std::string_view(line).substr(0, line.size() - 1));
        if (text::join_csv(fields) != line) fuzz::finding("a kept row is not in canonical form");
        std::string why;
        if (!campaign::row_matches_index(fields, layout, index, header.size(), &why))
          fuzz::finding("a kept row contradicts its index");
        kept += line;
      });
  if (n < 0 || n > runs) fuzz::finding("scan_runs_file: kept count out of range");
  const fuzz::fs::path out = dir / "runs_sorted.csv";
  fuzz::write_input(out, reinterpret_cast<const std::uint8_t*>(kept.data()), kept.size());
  fuzz::expect_no_throw("sort_runs_file on the kept rows", [&] {
    campaign::sort_runs_file(out);
    std::vector<bool> again(static_cast<std::size_t>(runs), false);
    std::int64_t last = -1;
    std::size_t d2 = 0;
    const fuzz::fs::path sorted = dir / "sorted";
    fuzz::fs::create_directories(sorted);
    fuzz::fs::rename(out, sorted / campaign::kRunsFile);
    const std::int64_t m =
        campaign::scan_runs_file(sorted / campaign::kRunsFile, layout, &again, &d2, nullptr,
                                 [&](std::int64_t index, const std::string&) {
                                   if (index <= last) fuzz::finding("sorted rows out of order");
                                   last = index;
                                 });
    if (d2 != 0 || m != n) fuzz::finding("the kept rows did not all read back");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::fs::path dir = fuzz::scratch_dir() / "runs_dir";
  fuzz::fs::remove_all(dir);
  fuzz::fs::create_directories(dir);
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  campaign::CampaignSpec written;
  const bool own = nul == nullptr;
  if (own) {
    written = small_campaign(data, size);
    const std::string yaml = campaign::campaign_file_text(written, campaign::Shard{});
    fuzz::write_input(dir / campaign::kCampaignFile,
                      reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
    fuzz::write_input(dir / campaign::kRunsFile, data, size);
  } else {
    const std::size_t cut = static_cast<std::size_t>(nul - data);
    fuzz::write_input(dir / campaign::kCampaignFile, data, cut);
    fuzz::write_input(dir / campaign::kRunsFile, nul + 1, size - cut - 1);
  }
  fuzz::expect_parse_or_input_error([&] {
    const campaign::DirInfo d = campaign::read_dir_info(dir);
    if (d.runs < 1 || d.runs > campaign::kMaxRuns || d.layout.runs() != d.runs)
      fuzz::finding("read_dir_info: runs unchecked");
    if (own) {
      if (d.id != campaign::campaign_id(campaign::identity_yaml(written)))
        fuzz::finding("campaign.yaml of rotorftc's own did not read back its id");
      if (d.runs != written.runs()) fuzz::finding("the run count did not read back");
      for (std::int64_t i = 0; i < d.runs; ++i) {
        const campaign::RunSpec a = campaign::run_spec(written, i),
                                b = campaign::run_spec(d.layout, i);
        if (a.seed != b.seed || a.point != b.point || a.values != b.values)
          fuzz::finding("the run layout did not read back");
      }
    }
    if (d.runs <= kMaxFuzzRuns) check_rows(dir, d.layout);
  });
  return 0;
}
