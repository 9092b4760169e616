#include "rotorftc/text/csv.hpp"
#include "rotorftc/campaign/merge.hpp"

#include <filesystem>
#include <fstream>
#include <memory>

#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/runs_table.hpp"
#include "rotorftc/campaign/summary.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/text/text_file.hpp"
#include "rotorftc/text/atomic_file.hpp"

namespace rotorftc::campaign {
namespace {
namespace fs = std::filesystem;

// campaign.yaml with its shard line replaced by 0/1.
std::string as_whole(const std::string& text, const std::string& file) {
  const auto at = text.find("\nshard: ");
  if (at == std::string::npos) throw io::InputError(io::located(file, 0, "no shard line"));
  const auto end = text.find('\n', at + 1);
  return text.substr(0, at) + "\nshard: 0/1" + text.substr(end);
}
}  // namespace

MergeResult merge_campaigns(const std::vector<std::string>& inputs, const std::string& out_dir,
                            bool force, bool plot) {
  if (inputs.empty()) throw io::InputError("merge: expected at least one campaign directory");
  // ---- check every input before writing; inputs are locked shared (a campaign still writing
  // one holds it exclusively), --out exclusively
  std::vector<std::unique_ptr<DirLock>> locks;
  for (const auto& in : inputs)
    if (std::filesystem::is_directory(in))
      locks.push_back(std::make_unique<DirLock>(in, DirLock::Mode::kShared));
  std::vector<DirInfo> infos;
  for (const auto& in : inputs) {
    infos.push_back(read_dir_info(in));
    if (infos.back().id != infos.front().id)
      throw io::InputError(io::located((fs::path(in) / kCampaignFile).string(), 0,
                                       "another campaign than " + inputs.front() + " (id " +
                                           infos.back().id + " versus " + infos.front().id +
                                           "): only shards of one campaign merge"));
    std::error_code ec_in, ec_out;
    const fs::path cin = fs::weakly_canonical(in, ec_in), cout = fs::weakly_canonical(out_dir, ec_out);
    if (!ec_in && !ec_out && cin == cout)
      throw io::InputError(in + ": an input cannot also be the --out directory");
  }
  const std::int64_t runs = infos.front().runs;
  if (runs < 1)
    throw io::InputError(io::located((fs::path(inputs.front()) / kCampaignFile).string(), 0,
                                     "runs = " + std::to_string(runs) +
                                         ": expected a whole number of runs >= 1"));
  const auto header = read_header(fs::path(inputs.front()) / kRunsFile);
  if (header.empty())
    throw io::InputError(
        io::located((fs::path(inputs.front()) / kRunsFile).string(), 0, "missing or empty"));
  std::vector<bool> done(static_cast<std::size_t>(runs), false);
  {
    std::vector<int> who(static_cast<std::size_t>(runs), -1);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      std::size_t dropped = 0;
      std::vector<std::int64_t> repeated;
      std::vector<bool> mine(static_cast<std::size_t>(runs), false);
      scan_runs_file(fs::path(inputs[k]) / kRunsFile, header, runs, &mine, &dropped, &repeated,
                     [&](std::int64_t index, const std::string&) {
                       const auto i = static_cast<std::size_t>(index);
                       if (who[i] >= 0)
                         throw io::InputError(
                             inputs[k] + ": run " + std::to_string(index) + " is also in " +
                             inputs[static_cast<std::size_t>(who[i])] + ": the inputs overlap");
                       who[i] = static_cast<int>(k);
                     });
    }
  }
  // ---- write
  {
    std::error_code ec;
    if (fs::is_symlink(out_dir, ec))
      throw io::InputError(io::located(out_dir, 0,
                                       "is a symbolic link: rotorftc never writes through one"));
    if (!force && fs::exists(out_dir, ec) && !empty_but_lock(out_dir))
      throw io::InputError(io::located(out_dir, 0,
                                       "output directory exists and is not empty; choose another "
                                       "--out or pass --force to replace what rotorftc wrote "
                                       "there"));
    fs::create_directories(out_dir, ec);
    if (ec) io::throw_io_error(out_dir, "cannot create the directory", ec.value());
  }
  locks.push_back(std::make_unique<DirLock>(out_dir, DirLock::Mode::kExclusive));
  const fs::path out(out_dir);
  {
    // campaign.yaml first: an interrupted merge never leaves a directory that looks whole
    std::error_code ec;
    for (const char* name : {kCampaignFile, kRunsFile, kSummaryFile, kFiguresDir, kRunDirs})
      fs::remove_all(out / name, ec);
  }
  const std::string first_yaml = (fs::path(inputs.front()) / kCampaignFile).string();
  const std::string whole_yaml = as_whole(io::read_text_file(first_yaml), first_yaml);
  MergeResult r;
  r.runs = runs;
  {
    io::AtomicFile o((out / kRunsFile).string());
    o.write(io::join_csv(header));
    for (const auto& in : inputs) {
      std::size_t dropped = 0;
      r.merged += scan_runs_file(fs::path(in) / kRunsFile, header, runs, &done, &dropped, nullptr,
                                 [&](std::int64_t, const std::string& line) { o.write(line); });
    }
    o.commit();
  }
  for (const auto& in : inputs) {
    const fs::path logs = fs::path(in) / kRunDirs;
    if (fs::is_directory(logs)) {
      std::error_code ec;
      fs::create_directories(out / kRunDirs, ec);
      if (!ec)
        fs::copy(logs, out / kRunDirs,
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
      if (ec) io::throw_io_error((out / kRunDirs).string(), "cannot copy the kept logs", ec.value());
    }
  }
  sort_runs_file(out / kRunsFile);
  for (std::int64_t i = 0; i < runs; ++i)
    if (!done[static_cast<std::size_t>(i)]) {
      ++r.missing;
      if (r.missing_first.size() < 20) r.missing_first.push_back(i);
    }
  io::write_text_file_atomic((out / kCampaignFile).string(), whole_yaml);
  SummaryOptions so;
  so.plot = plot;
  r.messages = write_summary(out, so).messages;
  return r;
}

}  // namespace rotorftc::campaign
