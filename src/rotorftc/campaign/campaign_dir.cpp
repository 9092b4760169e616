#include "rotorftc/campaign/campaign_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <charconv>
#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "rotorftc/text/atomic_file.hpp"
#include "rotorftc/math/types.hpp"

#include "rotorftc/text/format.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::campaign {

Shard parse_shard(const std::string& text) {
  const auto fail = [&]() -> Shard {
    throw text::InputError(
        "--shard " + text +
        ": expected K/N with whole numbers 0 <= K < N (0-based: shard K runs the runs "
        "K, K + N, K + 2N, ...)");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return fail();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 8 || b.size() > 8)
    return fail();
  Shard s;
  if (!text::parse_integer(a, &s.index, std::int64_t{0}) ||
      !text::parse_integer(b, &s.count, std::int64_t{1}) || s.index >= s.count)
    return fail();
  return s;
}

std::string campaign_file_text(const CampaignSpec& c, const Shard& shard) {
  const std::string identity = identity_yaml(c);
  YAML::Emitter head;
  head << YAML::BeginMap << YAML::Key << "id" << YAML::Value << campaign_id(identity) << YAML::Key
       << "source" << YAML::Value << c.file << YAML::Key << "shard" << YAML::Value << shard.text()
       << YAML::EndMap;
  return "# Resolved campaign written by rotorftc campaign. `--resume` and `rotorftc merge` "
         "compare its id\n"
         "# (a hash of everything below `shard`); the shard K/N runs the runs K, K + N, K + 2N, "
         "...\n" +
         std::string(head.c_str()) + "\n" + identity;
}

namespace {

double layout_number(const YAML::Node& n) {
  const std::string t = n.as<std::string>();
  double v = 0.0;
  const char* end = t.data() + t.size();
  const auto r = std::from_chars(t.data(), end, v);
  if (t.empty() || r.ec != std::errc() || r.ptr != end || std::isnan(v))
    throw std::runtime_error("'" + t + "' is not a number");
  return v;
}

std::vector<std::string> layout_strings(const YAML::Node& n) {
  std::vector<std::string> v;
  if (!n.IsSequence()) throw std::runtime_error("expected a list");
  for (const auto& x : n) v.push_back(x.as<std::string>());
  return v;
}

// The run layout of the identity that campaign.yaml holds (identity_yaml's fields).
CampaignSpec read_layout(const YAML::Node& root) {
  CampaignSpec c;
  c.name = root["name"].as<std::string>();
  c.base_path = root["base"].as<std::string>();
  c.base_sets = layout_strings(root["set"]);
  c.seed = root["seed"].as<std::uint64_t>();
  c.seeds = root["seeds"].as<std::int64_t>();
  c.samples = root["samples"].as<std::int64_t>();
  c.rotor_columns = root["rotor_columns"].as<int>();
  if (c.seeds < 1 || c.seeds > kMaxRuns || c.samples < 0 || c.samples > kMaxRuns ||
      c.rotor_columns < 1 || c.rotor_columns > kMaxRotors)
    throw std::runtime_error("seeds, samples or rotor_columns out of range");
  double size =
      static_cast<double>(c.seeds) * static_cast<double>(std::max<std::int64_t>(c.samples, 1));
  for (const auto& a : root["grid"]) {
    GridAxis g;
    g.key = a["key"].as<std::string>();
    g.values = layout_strings(a["values"]);
    if (g.values.empty()) throw std::runtime_error("grid: " + g.key + ": no values");
    size *= static_cast<double>(g.values.size());
    if (size > static_cast<double>(kMaxRuns)) throw std::runtime_error("more than kMaxRuns runs");
    c.grid.push_back(std::move(g));
  }
  for (const auto& k : root["sample"]) {
    SampledKey s;
    s.key = k["key"].as<std::string>();
    if (k["uniform"] || k["integer"]) {
      const YAML::Node b = k["uniform"] ? k["uniform"] : k["integer"];
      s.dist = k["uniform"] ? Distribution::kUniform : Distribution::kInteger;
      if (!b.IsSequence() || b.size() != 2) throw std::runtime_error(s.key + ": expected [lo, hi]");
      s.lo = layout_number(b[0]);
      s.hi = layout_number(b[1]);
    } else if (k["normal"]) {
      s.dist = Distribution::kNormal;
      s.mean = layout_number(k["normal"]["mean"]);
      s.sd = layout_number(k["normal"]["sd"]);
      s.lo = layout_number(k["normal"]["lo"]);
      s.hi = layout_number(k["normal"]["hi"]);
    } else if (k["choice"]) {
      s.dist = Distribution::kChoice;
      s.choices = layout_strings(k["choice"]);
      if (s.choices.empty()) throw std::runtime_error(s.key + ": empty choice");
    } else {
      throw std::runtime_error(s.key + ": no distribution");
    }
    c.sampled.push_back(std::move(s));
  }
  if ((c.samples > 0) != !c.sampled.empty())
    throw std::runtime_error("samples and sample disagree");
  return c;
}

// The identity text of campaign.yaml: everything after its shard line.
std::string identity_part(const std::string& text) {
  const auto at = text.find("\nshard: ");
  if (at == std::string::npos) return {};
  const auto end = text.find('\n', at + 1);
  return end == std::string::npos ? std::string() : text.substr(end + 1);
}

}  // namespace

DirInfo read_dir_info(const std::filesystem::path& dir) {
  const std::string file = (dir / kCampaignFile).string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw text::InputError(text::located(file, 0, "missing: not a campaign output directory"));
  const YAML::Node root = io::load_yaml_file(file);
  DirInfo d;
  try {
    d.id = root["id"].as<std::string>();
    d.source = root["source"].as<std::string>();
    d.shard = parse_shard(root["shard"].as<std::string>());
    d.name = root["name"].as<std::string>();
    d.base = root["base"].as<std::string>();
    for (const auto& s : root["set"]) d.sets.push_back(s.as<std::string>());
    d.runs = root["runs"].as<std::int64_t>();
  } catch (const std::exception& e) {
    throw text::InputError(
        text::located(file, 0, std::string("malformed campaign file: ") + e.what()));
  }
  if (d.runs < 1 || d.runs > kMaxRuns)  // checked before anything is sized by it
    throw text::InputError(text::located(file, io::line_of(root["runs"]),
                                         "runs = " + std::to_string(d.runs) +
                                             ": expected a whole number in [1, " +
                                             std::to_string(kMaxRuns) + "]"));
  const std::string actual = campaign_id(identity_part(text::read_text_file(file)));
  if (actual != d.id)
    throw text::InputError(text::located(
        file, io::line_of(root["id"]),
        "id " + display_text(d.id) + " is not the hash of the campaign below it (" + actual +
            "): the file was changed after rotorftc wrote it, so its runs cannot be trusted; "
            "rerun the campaign, or restore the file"));
  try {
    d.layout = read_layout(root);
  } catch (const std::exception& e) {
    throw text::InputError(
        text::located(file, 0, std::string("malformed campaign file: ") + e.what()));
  }
  if (d.layout.runs() != d.runs)
    throw text::InputError(text::located(file, io::line_of(root["runs"]),
                                         "runs = " + std::to_string(d.runs) +
                                             " but the grid, samples "
                                             "and seeds give " +
                                             std::to_string(d.layout.runs())));
  return d;
}

namespace {

// This process's command line, arguments separated by spaces (Linux /proc; "rotorftc" elsewhere).
std::string own_command_line() {
  std::string all;
  const int fd = ::open("/proc/self/cmdline", O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    std::string chunk(4096, '\0');
    for (ssize_t n; (n = ::read(fd, chunk.data(), chunk.size())) > 0 && all.size() < 8192;)
      all.append(chunk.data(), static_cast<std::size_t>(n));
    ::close(fd);
  }
  while (!all.empty() && all.back() == '\0') all.pop_back();
  for (char& c : all)
    if (c == '\0' || c == '\n') c = ' ';
  if (all.size() > 2000) all = all.substr(0, 2000) + "...";
  return all.empty() ? std::string("rotorftc") : all;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream os;
  os << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return os.str();
}

// "pid 123 on host h, started 2026-01-01T00:00:00Z: rotorftc campaign ..."
std::string describe_holder(int fd) {
  std::string text(4096, '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  std::string pid, host, started, command;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    if (key == "pid") pid = value;
    if (key == "host") host = value;
    if (key == "started") started = value;
    if (key == "command") command = value;
  }
  if (pid.empty()) return "another process (its lock file names no holder yet)";
  return "pid " + pid + " on host " + host + ", started " + started + ": " + command;
}

}  // namespace

DirLock::DirLock(const std::filesystem::path& dir, Mode mode) {
  const std::string file = (dir / kLockFile).string();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0 && mode == Mode::kShared) return;  // a read-only input
  if (fd_ < 0) text::throw_io_error(file, "cannot open the lock file", errno);
  const int op = (mode == Mode::kExclusive ? LOCK_EX : LOCK_SH) | LOCK_NB;
  while (::flock(fd_, op) != 0) {
    if (errno == EINTR) continue;
    const int err = errno;
    const std::string holder = err == EWOULDBLOCK ? describe_holder(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) text::throw_io_error(file, "cannot lock", err);
    throw text::InputError(
        text::located(dir.string(), 0,
                      "in use by another rotorftc process (" + holder +
                          "); wait for it to finish or choose another directory"));
  }
  if (mode == Mode::kShared) return;
  const std::string text = "pid: " + std::to_string(::getpid()) + "\nhost: " + text::host_name() +
                           "\nstarted: " + utc_now() + "\ncommand: " + own_command_line() + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    text::throw_io_error(file, "cannot write the lock file", errno);
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (removing it would race)
}

namespace {

// A regular file (not a link) named like AtomicFile's temporaries.
bool is_temporary(const std::filesystem::path& p) {
  if (p.filename().string().rfind(text::kTempPrefix, 0) != 0) return false;
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

bool empty_but_lock(const std::filesystem::path& dir) {
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename() != kLockFile && !is_temporary(it->path())) return false;
  return true;
}

void remove_stale_temporaries(const std::filesystem::path& dir) {
  for (const auto& d : {dir, dir / kFiguresDir, dir / kFiguresDir / "paper"}) {
    struct stat st {};
    if (::lstat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) continue;  // never through a link
    std::error_code ec;
    std::vector<std::filesystem::path> stale;
    for (std::filesystem::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (is_temporary(it->path())) stale.push_back(it->path());
    for (const auto& p : stale) ::unlink(p.c_str());
  }
}

std::filesystem::path run_dir(const std::filesystem::path& dir, std::int64_t index,
                              std::int64_t runs) {
  const int digits = static_cast<int>(std::to_string(std::max<std::int64_t>(runs - 1, 0)).size());
  return dir / kRunDirs / text::zero_padded(static_cast<long long>(index), digits);
}

}  // namespace rotorftc::campaign
