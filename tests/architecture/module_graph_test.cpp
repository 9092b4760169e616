// The module graph of docs/architecture.md, checked from the build files: the DEPS of every
// src/rotorftc/<module>/CMakeLists.txt form no cycle, no module reaches one it must know nothing
// of (io -> sim, the arrow issue 19 removed, among them), and every #include "rotorftc/<m>/..." in
// a module's sources names the module itself or one it depends on (directly or not), so that a
// header cannot bring back an arrow the link line no longer has.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Graph = std::map<std::string, std::vector<std::string>>;

const fs::path kModules = fs::path(ROTORFTC_SOURCE_DIR) / "src" / "rotorftc";

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The rotorftc modules named after DEPS in a rotorftc_module(...) call (rotorftc::x or
/// rotorftc_x; other targets such as Eigen3::Eigen are left out).
std::vector<std::string> module_deps(const std::string& cmake) {
  const auto call = cmake.find("rotorftc_module(");
  if (call == std::string::npos) return {};
  const auto end = cmake.find(')', call);
  std::istringstream words(cmake.substr(call, end - call));
  std::vector<std::string> deps;
  bool in_deps = false;
  for (std::string w; words >> w;) {
    if (w == "DEPS" || w == "SOURCES") {
      in_deps = w == "DEPS";
      continue;
    }
    if (!in_deps) continue;
    for (const std::string prefix : {"rotorftc::", "rotorftc_"})
      if (w.rfind(prefix, 0) == 0) deps.push_back(w.substr(prefix.size()));
  }
  return deps;
}

Graph module_graph() {
  Graph g;
  for (const auto& entry : fs::directory_iterator(kModules)) {
    const fs::path cmake = entry.path() / "CMakeLists.txt";
    if (entry.is_directory() && fs::exists(cmake))
      g[entry.path().filename().string()] = module_deps(read_file(cmake));
  }
  return g;
}

/// Every module `m` depends on, directly or through others (not m itself, unless in a cycle).
std::set<std::string> reachable(const Graph& g, const std::string& m) {
  std::set<std::string> seen;
  std::vector<std::string> todo = {m};
  while (!todo.empty()) {
    const std::string at = todo.back();
    todo.pop_back();
    const auto it = g.find(at);
    if (it == g.end()) continue;
    for (const auto& d : it->second)
      if (seen.insert(d).second) todo.push_back(d);
  }
  return seen;
}

TEST(ModuleGraph, TheBuildFilesAreRead) {
  const Graph g = module_graph();
  ASSERT_GE(g.size(), 10u);
  ASSERT_TRUE(g.count("io") && g.count("sim") && g.count("text") && g.count("scenario"));
  // The parser sees the arrows that exist: scenario -> io, scenario -> sim.
  const auto s = reachable(g, "scenario");
  EXPECT_TRUE(s.count("io") && s.count("sim") && s.count("text"));
  EXPECT_EQ(module_deps("rotorftc_module(NAME a SOURCES a.cpp\n  DEPS rotorftc::sim rotorftc_b "
                        "Eigen3::Eigen)"),
            (std::vector<std::string>{"sim", "b"}));
}

TEST(ModuleGraph, EveryDependencyIsAModuleAndThereIsNoCycle) {
  const Graph g = module_graph();
  for (const auto& [m, deps] : g) {
    for (const auto& d : deps) EXPECT_TRUE(g.count(d)) << m << " depends on unknown module " << d;
    EXPECT_FALSE(reachable(g, m).count(m)) << m << " depends on itself through a cycle";
  }
}

// What a module must know nothing of (docs/architecture.md's table), as arrows that must not
// exist, directly or through other modules.
TEST(ModuleGraph, NoModuleReachesWhatItMustNotKnow) {
  const Graph g = module_graph();
  const std::vector<std::pair<std::string, std::vector<std::string>>> forbidden = {
      {"text", {"math", "param", "model", "io", "sim"}},
      {"io", {"sim", "environment", "sensors", "estimation", "control", "scenario"}},
      {"model", {"text", "io", "sim", "control"}},
      {"sim", {"io", "control", "sensors", "estimation", "scenario"}},
      {"control", {"text", "io", "sim", "scenario"}},
      {"sensors", {"sim", "control", "io"}},
      {"estimation", {"sim", "control", "io"}},
      {"analysis", {"sim", "io"}},
      {"report", {"sim", "scenario"}},
      {"viewer", {"sim", "scenario"}},
  };
  for (const auto& [m, never] : forbidden) {
    ASSERT_TRUE(g.count(m)) << m;
    const auto r = reachable(g, m);
    for (const auto& n : never) EXPECT_FALSE(r.count(n)) << m << " must not depend on " << n;
  }
}

TEST(ModuleGraph, IncludesFollowTheDependencies) {
  const Graph g = module_graph();
  int includes = 0;
  for (const auto& [m, deps] : g) {
    std::set<std::string> allowed = reachable(g, m);
    allowed.insert(m);
    for (const auto& entry : fs::recursive_directory_iterator(kModules / m)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const std::string key = "#include \"rotorftc/";
        const auto at = line.find(key);
        if (at == std::string::npos || line.find_first_not_of(" \t") != at) continue;
        const auto from = at + key.size();
        const std::string target = line.substr(from, line.find('/', from) - from);
        ++includes;
        EXPECT_TRUE(allowed.count(target))
            << entry.path().string() << ":" << n << ": module " << m << " includes " << target
            << ", which is not among its DEPS (src/rotorftc/" << m << "/CMakeLists.txt)";
      }
    }
  }
  EXPECT_GT(includes, 100);  // the walk found the sources
}

// A scenario is data: scenario.hpp holds every controller's parameters, so it includes their
// parameter headers (control/params.hpp, control/ftc/params.hpp), not the controllers, the
// allocators or the simulator; a change to a controller's class then rebuilds only its users.
TEST(ModuleGraph, TheScenarioIncludesParametersNotControllers) {
  const fs::path scenario = kModules / "scenario" / "scenario.hpp";
  std::ifstream in(scenario);
  std::string line;
  int checked = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string key = "#include \"rotorftc/";
    if (line.rfind(key, 0) != 0) continue;
    const std::string rel = line.substr(key.size(), line.rfind('"') - key.size());
    const std::string text = read_file(kModules / rel);
    ++checked;
    for (const char* machinery : {"public Controller", "public ControlAllocator",
                                  "class Simulation", "class FaultMonitor"})
      EXPECT_EQ(text.find(machinery), std::string::npos)
          << scenario.string() << ":" << n << " includes rotorftc/" << rel << ", which declares "
          << machinery << "; include the parameter header instead";
  }
  EXPECT_GT(checked, 5);  // the includes were found
}

}  // namespace
