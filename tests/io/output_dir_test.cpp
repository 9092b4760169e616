// io::StagedDir and the clearing of stale staging directories (issue 23, items 1 and 7): nothing
// is removed through a symbolic link, and only what rotorftc made and can prove it made (its
// marker inside) is removed; the log-size estimate counts at most one row per physics step.
#include "rotorftc/io/output_dir.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rotorftc::io {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("rotorftc_io_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> staging_dirs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(kStagingPrefix, 0) == 0) out.push_back(e.path());
  return out;
}

// A victim's folder: what a cleanup that follows links would delete.
fs::path make_victim(const fs::path& root) {
  const fs::path v = root / "victim";
  fs::create_directories(v / "runs" / "007");
  fs::create_directories(v / "figures");
  for (const char* f : {"log.csv", "metrics.json", "summary.md", "figures/rates.png",
                        "runs/007/log.csv", "keep.txt"})
    write(v / f, "x");
  return v;
}

void expect_victim_intact(const fs::path& v) {
  for (const char* f : {"log.csv", "metrics.json", "summary.md", "figures/rates.png",
                        "runs/007/log.csv", "keep.txt"})
    EXPECT_EQ(read(v / f), "x") << (v / f);
}

TEST(StagedDir, CommitPublishesNoMarkerAndLeavesNoStage) {
  TempDir d("commit");
  {
    StagedDir s((d.path() / "out").string(), false);
    write(fs::path(s.path()) / "log.csv", "new");
    s.commit();
  }
  EXPECT_EQ(read(d.path() / "out" / "log.csv"), "new");
  EXPECT_FALSE(fs::exists(d.path() / "out" / kStagingMarker));
  EXPECT_TRUE(staging_dirs(d.path()).empty());
  {
    StagedDir s((d.path() / "out").string(), true);
    write(fs::path(s.path()) / "log.csv", "newer");
    s.commit();
  }
  EXPECT_EQ(read(d.path() / "out" / "log.csv"), "newer");
  EXPECT_FALSE(fs::exists(d.path() / "out" / kStagingMarker));
  EXPECT_TRUE(staging_dirs(d.path()).empty());
  {
    StagedDir s((d.path() / "other").string(), false);  // destroyed without commit
  }
  EXPECT_FALSE(fs::exists(d.path() / "other"));
  EXPECT_TRUE(staging_dirs(d.path()).empty());
}

// A staging directory left by a process that died (here: _exit without destructors), whose
// contents now include links to a victim's folder and files: the next StagedDir beside it
// removes it, links and all, and the victim keeps every file.
TEST(StagedDir, AStaleStageIsClearedWithoutFollowingLinksInIt) {
  TempDir d("stale_links");
  const fs::path victim = make_victim(d.path());
  const fs::path parent = d.path() / "p";
  fs::create_directories(parent);
  const pid_t pid = ::fork();
  if (pid == 0) {
    StagedDir* s = new StagedDir((parent / "a").string(), false);
    write(fs::path(s->path()) / "log.csv", "half");
    fs::create_directory_symlink(victim, fs::path(s->path()) / "figures");
    fs::create_directory_symlink(victim, fs::path(s->path()) / "runs");
    fs::create_symlink(victim / "keep.txt", fs::path(s->path()) / "metrics.json");
    ::_exit(0);  // as if killed: the stage stays
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_EQ(staging_dirs(parent).size(), 1u);
  {
    StagedDir next((parent / "b").string(), false);
    next.commit();
  }
  EXPECT_TRUE(staging_dirs(parent).empty());
  expect_victim_intact(victim);
}

TEST(RemoveStagingDir, ASymlinkOrADirectoryWithoutTheMarkerIsLeftAlone) {
  TempDir d("unproven");
  const fs::path victim = make_victim(d.path());
  const fs::path link = d.path() / (std::string(kStagingPrefix) + "h-1-0");
  fs::create_directory_symlink(victim, link);
  testing::internal::CaptureStderr();
  EXPECT_FALSE(remove_staging_dir(link.string()));
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("symbolic link"), std::string::npos) << err;
  EXPECT_TRUE(fs::is_symlink(link));
  expect_victim_intact(victim);

  const fs::path plain = d.path() / (std::string(kStagingPrefix) + "h-2-0");
  fs::create_directories(plain);
  write(plain / "log.csv", "someone's");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(remove_staging_dir(plain.string()));
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("no rotorftc marker"), std::string::npos) << err;
  EXPECT_EQ(read(plain / "log.csv"), "someone's");

  // A marker that is a link (to a file that says the right thing) proves nothing either.
  const fs::path fake = d.path() / (std::string(kStagingPrefix) + "h-3-0");
  fs::create_directories(fake);
  {
    StagedDir s((d.path() / "real").string(), false);
    fs::copy_file(fs::path(s.path()) / kStagingMarker, d.path() / "marker_copy");
  }
  fs::create_symlink(d.path() / "marker_copy", fake / kStagingMarker);
  write(fake / "log.csv", "someone's");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(remove_staging_dir(fake.string()));
  testing::internal::GetCapturedStderr();
  EXPECT_EQ(read(fake / "log.csv"), "someone's");
}

TEST(RemoveTreeNoFollow, RemovesATreeButOnlyTheLinksInIt) {
  TempDir d("tree");
  const fs::path victim = make_victim(d.path());
  const fs::path t = d.path() / "tree";
  fs::create_directories(t / "a" / "b");
  write(t / "a" / "b" / "f", "1");
  fs::create_directory_symlink(victim, t / "a" / "link");
  fs::create_symlink(victim / "keep.txt", t / "file_link");
  EXPECT_TRUE(remove_tree_no_follow(t.string()));
  EXPECT_FALSE(fs::exists(t));
  expect_victim_intact(victim);
  fs::create_directory_symlink(victim, d.path() / "top_link");
  EXPECT_TRUE(remove_tree_no_follow((d.path() / "top_link").string()));
  EXPECT_FALSE(fs::is_symlink(d.path() / "top_link"));
  expect_victim_intact(victim);
}

// Rows are written at most once per physics step (CsvLog::on_step runs once per step): at a
// rate above 1 / dt_s the log has duration / dt_s + 1 rows, whatever the rate asked for.
TEST(LogSize, TheEstimateCountsAtMostOneRowPerPhysicsStep) {
  const double per_row = 40 * 18.0 + 1.0;
  EXPECT_DOUBLE_EQ(estimated_log_bytes(5.0, 1e6, 40, 1e-3), 5001 * per_row);
  EXPECT_DOUBLE_EQ(estimated_log_bytes(5.0, 1e6, 40, 1e-3),
                   estimated_log_bytes(5.0, 1e3, 40, 1e-3));
  EXPECT_DOUBLE_EQ(estimated_log_bytes(5.0, 100.0, 40, 1e-3), 501 * per_row);
}

}  // namespace
}  // namespace rotorftc::io
