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
  if (at == std::string::npos) throw text::InputError(text::located(file, 0, "no shard line"));
  const auto end = text.find('\n', at + 1);
  return text.substr(0, at) + "\nshard: 0/1" + text.substr(end);
}
}  // namespace

namespace {

// Every input's campaign.yaml (its id checked against its content), the same campaign in all,
// none of them the --out directory.
std::vector<DirInfo> read_inputs(const std::vector<std::string>& inputs,
                                 const std::string& out_dir) {
  std::vector<DirInfo> infos;
  for (const auto& in : inputs) {
    infos.push_back(read_dir_info(in));
    if (infos.back().id != infos.front().id)
      throw text::InputError(text::located((fs::path(in) / kCampaignFile).string(), 0,
                                           "another campaign than " + inputs.front() + " (id " +
                                               infos.back().id + " versus " + infos.front().id +
                                               "): only shards of one campaign merge"));
    std::error_code ec_in, ec_out;
    const fs::path cin = fs::weakly_canonical(in, ec_in),
                   cout = fs::weakly_canonical(out_dir, ec_out);
    if (!ec_in && !ec_out && cin == cout)
      throw text::InputError(in + ": an input cannot also be the --out directory");
  }
  return infos;
}

// No run in two inputs; every row checked against its index (scan_runs_file).
void check_overlap(const std::vector<std::string>& inputs, const CampaignSpec& layout) {
  const std::int64_t runs = layout.runs();
  std::vector<int> who(static_cast<std::size_t>(runs), -1);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    std::size_t dropped = 0;
    std::vector<std::int64_t> repeated;
    std::vector<bool> mine(static_cast<std::size_t>(runs), false);
    scan_runs_file(fs::path(inputs[k]) / kRunsFile, layout, &mine, &dropped, &repeated,
                   [&](std::int64_t index, const std::string&) {
                     const auto i = static_cast<std::size_t>(index);
                     if (who[i] >= 0)
                       throw text::InputError(
                           inputs[k] + ": run " + std::to_string(index) + " is also in " +
                           inputs[static_cast<std::size_t>(who[i])] + ": the inputs overlap");
                     who[i] = static_cast<int>(k);
                   });
  }
}

void prepare_out(const std::string& out_dir, bool force) {
  std::error_code ec;
  if (fs::is_symlink(out_dir, ec))
    throw text::InputError(
        text::located(out_dir, 0, "is a symbolic link: rotorftc never writes through one"));
  if (!force && fs::exists(out_dir, ec) && !empty_but_lock(out_dir))
    throw text::InputError(text::located(out_dir, 0,
                                         "output directory exists and is not empty; choose another "
                                         "--out or pass --force to replace what rotorftc wrote "
                                         "there"));
  fs::create_directories(out_dir, ec);
  if (ec) text::throw_io_error(out_dir, "cannot create the directory", ec.value());
}

void remove_merge_outputs(const fs::path& out) {
  for (const char* name : {kCampaignFile, kRunsFile, kSummaryFile, kFiguresDir, kRunDirs})
    io::remove_tree_no_follow((out / name).string());  // a link is unlinked, never followed
}

// The merged directory: campaign.yaml first (an interrupted merge leaves a directory that
// `campaign --resume` completes), runs.csv, kept logs, the sort, the summary.
void write_merged(const std::vector<std::string>& inputs, const fs::path& out,
                  const CampaignSpec& layout, const std::string& whole_yaml, bool plot,
                  std::vector<bool>* done, MergeResult* r) {
  text::write_text_file_atomic((out / kCampaignFile).string(), whole_yaml);
  {
    text::AtomicFile o((out / kRunsFile).string());
    o.write(text::join_csv(runs_header(layout)));
    for (const auto& in : inputs) {
      std::size_t dropped = 0;
      std::string why;
      r->merged += scan_runs_file(
          fs::path(in) / kRunsFile, layout, done, &dropped, nullptr,
          [&](std::int64_t, const std::string& line) { o.write(line); }, &why);
      r->dropped += static_cast<std::int64_t>(dropped);
      if (r->first_dropped.empty() && !why.empty())
        r->first_dropped = (fs::path(in) / kRunsFile).string() + " " + why;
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
      if (ec)
        text::throw_io_error((out / kRunDirs).string(), "cannot copy the kept logs", ec.value());
    }
  }
  sort_runs_file(out / kRunsFile);
  SummaryOptions so;
  so.plot = plot;
  r->messages = write_summary(out, so).messages;
}

}  // namespace

MergeResult merge_campaigns(const std::vector<std::string>& inputs, const std::string& out_dir,
                            bool force, bool plot) {
  if (inputs.empty()) throw text::InputError("merge: expected at least one campaign directory");
  // ---- check every input before writing; inputs are locked shared (a campaign still writing
  // one holds it exclusively), --out exclusively
  std::vector<std::unique_ptr<DirLock>> locks;
  for (const auto& in : inputs)
    if (std::filesystem::is_directory(in))
      locks.push_back(std::make_unique<DirLock>(in, DirLock::Mode::kShared));
  const std::vector<DirInfo> infos = read_inputs(inputs, out_dir);
  const CampaignSpec& layout = infos.front().layout;
  const std::int64_t runs = infos.front().runs;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    if (read_header(fs::path(inputs[k]) / kRunsFile).empty())
      throw text::InputError(
          text::located((fs::path(inputs[k]) / kRunsFile).string(), 0, "missing or empty"));
  check_overlap(inputs, layout);
  // ---- write
  prepare_out(out_dir, force);
  locks.push_back(std::make_unique<DirLock>(out_dir, DirLock::Mode::kExclusive));
  const fs::path out(out_dir);
  remove_stale_temporaries(out);
  const bool was_empty = empty_but_lock(out);
  const std::string first_yaml = (fs::path(inputs.front()) / kCampaignFile).string();
  const std::string whole_yaml = as_whole(text::read_text_file(first_yaml), first_yaml);
  remove_merge_outputs(out);  // --force: what an earlier campaign or merge wrote here
  MergeResult r;
  r.runs = runs;
  std::vector<bool> done(static_cast<std::size_t>(runs), false);
  try {
    write_merged(inputs, out, layout, whole_yaml, plot, &done, &r);
  } catch (const text::IoError& e) {
    // Nothing half-written stays: the directory is left empty, so a rerun (or a campaign
    // there) is accepted. Say what became of the old contents.
    remove_merge_outputs(out);
    std::string what = e.what();
    const std::string kept = " (what was there before is kept)";
    if (const auto at = what.find(kept); at != std::string::npos) what.erase(at, kept.size());
    throw text::IoError(what + "; merge stopped and removed what it had written: " + out_dir +
                        (was_empty ? " is empty, as it was before"
                                   : " is empty (--force had removed its old outputs)"));
  }
  for (std::int64_t i = 0; i < runs; ++i)
    if (!done[static_cast<std::size_t>(i)]) {
      ++r.missing;
      if (r.missing_first.size() < 20) r.missing_first.push_back(i);
    }
  return r;
}

}  // namespace rotorftc::campaign
