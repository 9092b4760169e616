// libFuzzer target: a campaign file (campaigns/*.yaml), and the same bytes as the campaign.yaml
// of a campaign output directory (what `merge` and `--resume` read). The input is written as
// campaigns/input.yaml in a copy of the repository's campaigns, scenarios and vehicles, so
// `base: ../scenarios/...` resolves. Contract: load_campaign and read_dir_info parse or throw
// text::InputError; a campaign that loads gives a run count within kMaxRuns, its first and last
// runs' scenarios build or throw text::InputError, and its campaign.yaml (campaign_file_text)
// reads back (read_dir_info) with the same id, run count, runs.csv header and runs (the
// identity that --resume and merge check rows against).
#include "fuzz_support.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/runs_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  const fuzz::fs::path file = fuzz::scratch_dir() / "campaigns" / "input.yaml";
  fuzz::write_input(file, data, size);
  fuzz::expect_parse_or_input_error([&] {
    const campaign::CampaignSpec c = campaign::load_campaign(file.string());
    const std::int64_t runs = c.runs();
    if (runs < 1 || runs > campaign::kMaxRuns) fuzz::finding("a run count outside [1, kMaxRuns]");
    const std::string yaml = campaign::campaign_file_text(c, campaign::Shard{});
    const fuzz::fs::path own = fuzz::scratch_dir() / "campaign_own";
    fuzz::fs::create_directories(own);
    fuzz::write_input(own / campaign::kCampaignFile,
                      reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
    campaign::DirInfo back;
    fuzz::expect_no_throw("read_dir_info of campaign_file_text",
                          [&] { back = campaign::read_dir_info(own); });
    if (back.id != campaign::campaign_id(campaign::identity_yaml(c)) || back.runs != runs ||
        campaign::runs_header(back.layout) != campaign::runs_header(c))
      fuzz::finding("campaign.yaml did not read back its id, runs or header");
    for (const std::int64_t i : {std::int64_t{0}, runs / 2, runs - 1}) {
      const campaign::RunSpec r = campaign::run_spec(c, i);
      if (r.values.size() != c.varied_keys().size()) fuzz::finding("a run without every value");
      const campaign::RunSpec b = campaign::run_spec(back.layout, i);
      if (b.values != r.values || b.seed != r.seed || b.point != r.point)
        fuzz::finding("campaign.yaml did not read back the runs");
      (void)campaign::make_scenario(c, r);
    }
  });
  const fuzz::fs::path dir = fuzz::scratch_dir() / "campaign_out";
  fuzz::fs::create_directories(dir);
  fuzz::write_input(dir / campaign::kCampaignFile, data, size);
  fuzz::expect_parse_or_input_error([&] {
    const campaign::DirInfo d = campaign::read_dir_info(dir);
    if (d.runs < 1 || d.runs > campaign::kMaxRuns) fuzz::finding("read_dir_info: runs unchecked");
    if (!(d.shard.count >= 1 && d.shard.index >= 0 && d.shard.index < d.shard.count))
      fuzz::finding("read_dir_info: shard unchecked");
  });
  return 0;
}
