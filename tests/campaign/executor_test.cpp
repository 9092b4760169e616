// The campaign executor as a library (what the Python module calls): a cancelled campaign
// starts no new run, keeps the rows it wrote, writes no summary, and resume finishes it into
// the campaign flown straight through.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cli_helpers.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/executor.hpp"
#include "test_campaigns.hpp"

namespace rotorftc::testing {
namespace {

long rows(const std::filesystem::path& runs_csv) {
  const std::string t = read_file(runs_csv);
  return static_cast<long>(std::count(t.begin(), t.end(), '\n')) - 1;  // less the header
}

campaign::CampaignOptions options(const std::filesystem::path& out) {
  campaign::CampaignOptions o;
  o.out_dir = out.string();
  o.jobs = 2;
  o.progress = false;
  o.plot = false;
  return o;
}

// fly_batch, the loop run_campaign and `rotorftc paper` fly through: every flight once, each
// result handed over under one lock (no two finished() calls overlap), the same results on 1
// and 3 threads, and the first exception rethrown.
TEST(CampaignExecutor, FlyBatchHandsEveryResultOverOnceUnderOneLock) {
  for (unsigned jobs : {1u, 3u}) {
    std::vector<int> got(200, -1);
    std::atomic<int> inside{0};
    int overlaps = 0, calls = 0;
    campaign::fly_batch(
        got.size(), jobs, [](std::size_t i) { return static_cast<int>(i * i % 97); },
        [&](std::size_t i, int v) {
          overlaps += inside.fetch_add(1) != 0;
          ++calls;
          got[i] = v;
          inside.fetch_sub(1);
        });
    EXPECT_EQ(calls, 200) << jobs;
    EXPECT_EQ(overlaps, 0) << jobs;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], static_cast<int>(i * i % 97));
  }
  EXPECT_THROW(campaign::fly_batch(
                   50, 2,
                   [](std::size_t i) {
                     if (i == 7) throw std::runtime_error("flight 7");
                     return 0;
                   },
                   [](std::size_t, int) {}),
               std::runtime_error);
}

TEST(CampaignExecutor, CancelledBeforeTheStartFliesNothingAndResumeFliesEverything) {
  const TempDir d("executor_cancel_start");
  write_text(d.path() / "c.yaml", grid_campaign());
  const campaign::CampaignSpec c = campaign::load_campaign(d / "c.yaml");
  std::atomic<bool> cancel{true};
  campaign::CampaignOptions o = options(d.path() / "out");
  o.cancel = &cancel;
  const campaign::CampaignResult r = campaign::run_campaign(c, o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.flown, 0);
  EXPECT_EQ(rows(d.path() / "out" / "runs.csv"), 0);
  EXPECT_FALSE(std::filesystem::exists(d.path() / "out" / "summary.md"));

  campaign::CampaignOptions again = options(d.path() / "out");
  again.resume = true;
  const campaign::CampaignResult done = campaign::run_campaign(c, again);
  EXPECT_FALSE(done.cancelled);
  EXPECT_EQ(done.flown, c.runs());
  EXPECT_TRUE(std::filesystem::exists(d.path() / "out" / "summary.md"));
}

TEST(CampaignExecutor, CancelledPartWayKeepsItsRowsAndResumesIntoTheStraightCampaign) {
  const TempDir d("executor_cancel_mid");
  // Enough runs that the flag, set once the first rows are on disk, lands mid-campaign.
  write_text(d.path() / "c.yaml", campaign_head() + "seeds: 300\n");
  const campaign::CampaignSpec c = campaign::load_campaign(d / "c.yaml");
  std::atomic<bool> cancel{false}, finished{false};
  campaign::CampaignOptions o = options(d.path() / "cut");
  o.cancel = &cancel;
  std::thread watcher([&] {
    const auto csv = d.path() / "cut" / "runs.csv";
    while (!finished && !(std::filesystem::exists(csv) && rows(csv) >= 2))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    cancel = true;
  });
  const campaign::CampaignResult r = campaign::run_campaign(c, o);
  finished = true;
  watcher.join();
  ASSERT_TRUE(r.cancelled) << "all " << r.flown << " runs finished before the flag was seen";
  const long kept = rows(d.path() / "cut" / "runs.csv");
  EXPECT_EQ(kept, r.flown);
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, c.runs());

  campaign::CampaignOptions resume = options(d.path() / "cut");
  resume.resume = true;
  const campaign::CampaignResult rest = campaign::run_campaign(c, resume);
  EXPECT_EQ(rest.resumed, kept);
  EXPECT_EQ(rest.flown, c.runs() - kept);
  campaign::run_campaign(c, options(d.path() / "straight"));
  EXPECT_EQ(read_file(d.path() / "cut" / "runs.csv"),
            read_file(d.path() / "straight" / "runs.csv"));
}

}  // namespace
}  // namespace rotorftc::testing
