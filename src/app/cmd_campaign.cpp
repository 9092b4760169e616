// rotorftc campaign: many runs of a base scenario over a grid and/or random samples of scenario
// keys (docs/campaigns.md); rotorftc merge: join the directories of a campaign's shards.
#include <cstdio>

#include "commands.hpp"
#include "rotorftc/campaign/parallel.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/executor.hpp"
#include "rotorftc/campaign/merge.hpp"
#include "rotorftc/campaign/progress.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/text/error.hpp"
#include "run_dir.hpp"

namespace rotorftc::app {
namespace {

struct CampaignCliOptions {
  std::string file;
  std::string out;
  unsigned jobs = 0;
  bool resume = false;
  bool force = false;
  bool no_plot = false;
  bool quiet = false;
  std::string shard = "0/1";
  std::string keep_logs = "none";
  std::string style = "default";
  bool allow_large_log = false;
};

int run_campaign_cli(const CampaignCliOptions& o) {
  // Everything is checked before anything is written.
  campaign::CampaignOptions co;
  co.shard = campaign::parse_shard(o.shard);
  co.keep_logs = campaign::parse_keep_logs(o.keep_logs);
  const campaign::CampaignSpec spec = campaign::load_campaign(o.file);
  campaign::check_kept_log_size(spec, co.keep_logs, o.allow_large_log);
  io::check_output_path(o.out);  // a regular file is bad input (2), as for run and paper
  co.out_dir = o.out;
  co.jobs = campaign::checked_jobs(o.jobs);
  co.resume = o.resume;
  co.force = o.force;
  co.plot = !o.no_plot;
  co.progress = !o.quiet;
  if (o.style != "default" && o.style != "paper")
    throw text::InputError("--style " + o.style + ": expected default or paper");
  co.paper_figures = o.style == "paper";
  std::printf(
      "campaign %s: %lld runs (%lld grid points x %lld samples x %lld seeds)%s on %u threads\n",
      campaign::display_text(spec.name).c_str(), static_cast<long long>(spec.runs()),
      static_cast<long long>(spec.grid_size()),
      static_cast<long long>(std::max<std::int64_t>(spec.samples, 1)),
      static_cast<long long>(spec.seeds),
      co.shard.count > 1 ? (", shard " + co.shard.text()).c_str() : "", co.jobs);
  std::fflush(stdout);
  const campaign::CampaignResult r = campaign::run_campaign(spec, co);
  std::printf("flew %lld runs in %s (%.1f runs/s; %s in all with the summary)",
              static_cast<long long>(r.flown), campaign::format_duration(r.fly_s).c_str(),
              r.fly_s > 0 ? static_cast<double>(r.flown) / r.fly_s : 0.0,
              campaign::format_duration(r.wall_s).c_str());
  if (r.resumed > 0) std::printf("; %lld were already done", static_cast<long long>(r.resumed));
  if (r.dropped > 0)
    std::printf(
        " (%lld rows of runs.csv dropped: cut short, repeated or contradicting their "
        "index; first %s)",
        static_cast<long long>(r.dropped), campaign::display_text(r.first_dropped).c_str());
  std::printf("\n");
  for (const auto& m : r.messages) std::printf("figures: %s\n", campaign::display_text(m).c_str());
  std::printf("wrote %s (runs.csv, summary.md, figures/)\n", campaign::display_text(o.out).c_str());
  if (r.errors > 0) {
    std::fprintf(stderr,
                 "rotorftc: %lld runs failed with an error (status \"error\" in runs.csv)\n",
                 static_cast<long long>(r.errors));
    return 1;
  }
  return 0;
}

}  // namespace

void add_campaign_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<CampaignCliOptions>();
  CLI::App* c = app.add_subcommand("campaign",
                                   "Fly a campaign: a base scenario over a grid and/or random "
                                   "samples of scenario keys, in parallel; "
                                   "writes runs.csv, summary.md, figures/");
  c->add_option("campaign", o->file, "campaign YAML file (docs/campaigns.md)")->required();
  c->add_option("--out", o->out, "output directory")->required();
  c->add_option("--jobs,-j", o->jobs,
                "threads (default: all cores; at most 4 x the hardware threads)");
  auto* resume = c->add_flag("--resume", o->resume,
                             "finish the runs missing from --out/runs.csv (same campaign)");
  c->add_flag("--force", o->force, "start over in an existing, non-empty output directory")
      ->excludes(resume);
  c->add_option("--shard", o->shard,
                "K/N: fly only the runs K, K+N, K+2N, ... (0-based; default 0/1)");
  c->add_option("--keep-logs", o->keep_logs,
                "none | failures | all: keep run directories with log.csv (default none)");
  c->add_flag("--no-plot", o->no_plot,
              "summary without rendering figures (scripts and data are written)");
  c->add_flag("--quiet,-q", o->quiet, "no progress on stderr");
  c->add_flag("--allow-large-log", o->allow_large_log,
              "keep logs larger than 2 GB in all (refused otherwise, before any run)");
  c->add_option("--style", o->style,
                "default, or paper: also vector PDFs at 3.5 in and 7.16 in width, 8 pt text, "
                "into figures/paper/")
      ->capture_default_str();
  c->callback([o, &run]() { run = [o]() { return run_campaign_cli(*o); }; });
}

void add_merge_command(CLI::App& app, Runner& run) {
  struct MergeCli {
    std::vector<std::string> dirs;
    std::string out;
    bool force = false;
    bool no_plot = false;
  };
  auto o = std::make_shared<MergeCli>();
  CLI::App* m =
      app.add_subcommand("merge", "Join the output directories of a campaign's shards into one");
  m->add_option("dirs", o->dirs, "shard output directories")->required();
  m->add_option("--out", o->out, "merged output directory")->required();
  m->add_flag("--force", o->force, "write into an existing, non-empty output directory");
  m->add_flag("--no-plot", o->no_plot, "summary without rendering figures");
  m->callback([o, &run]() {
    run = [o]() {
      io::check_output_path(o->out);
      const campaign::MergeResult r =
          campaign::merge_campaigns(o->dirs, o->out, o->force, !o->no_plot);
      std::printf("merged %zu directories: %lld of %lld runs\n", o->dirs.size(),
                  static_cast<long long>(r.merged), static_cast<long long>(r.runs));
      if (r.dropped > 0)
        std::printf(
            "dropped %lld rows of the inputs (cut short, repeated or contradicting their "
            "index; first %s)\n",
            static_cast<long long>(r.dropped), campaign::display_text(r.first_dropped).c_str());
      for (const auto& msg : r.messages)
        std::printf("figures: %s\n", campaign::display_text(msg).c_str());
      std::printf("wrote %s (runs.csv, summary.md, figures/)\n",
                  campaign::display_text(o->out).c_str());
      if (r.missing > 0) {
        std::fprintf(stderr, "rotorftc: %lld runs are in no input (first:",
                     static_cast<long long>(r.missing));
        for (const auto i : r.missing_first)
          std::fprintf(stderr, " %lld", static_cast<long long>(i));
        std::fprintf(stderr, "); fly them with rotorftc campaign CAMPAIGN.yaml --out %s --resume\n",
                     campaign::display_text(o->out).c_str());
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace rotorftc::app
