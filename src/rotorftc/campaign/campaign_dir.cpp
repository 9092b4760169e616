#include "rotorftc/campaign/campaign_dir.hpp"

#include <cstdio>

#include "rotorftc/text/error.hpp"
#include "rotorftc/io/yaml_util.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::campaign {

Shard parse_shard(const std::string& text) {
  const auto fail = [&]() -> Shard {
    throw io::InputError(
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
  if (!io::parse_integer(a, &s.index, std::int64_t{0}) || !io::parse_integer(b, &s.count, std::int64_t{1}) || s.index >= s.count) return fail();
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

DirInfo read_dir_info(const std::filesystem::path& dir) {
  const std::string file = (dir / kCampaignFile).string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw io::InputError(io::located(file, 0, "missing: not a campaign output directory"));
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
    throw io::InputError(io::located(file, 0, std::string("malformed campaign file: ") + e.what()));
  }
  if (d.runs < 1 || d.runs > kMaxRuns)  // checked before anything is sized by it
    throw io::InputError(io::located(file, io::line_of(root["runs"]),
                                     "runs = " + std::to_string(d.runs) +
                                         ": expected a whole number in [1, " +
                                         std::to_string(kMaxRuns) + "]"));
  return d;
}

std::filesystem::path run_dir(const std::filesystem::path& dir, std::int64_t index,
                              std::int64_t runs) {
  const int digits = static_cast<int>(std::to_string(std::max<std::int64_t>(runs - 1, 0)).size());
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*lld", digits, static_cast<long long>(index));
  return dir / kRunDirs / buf;
}

}  // namespace rotorftc::campaign
