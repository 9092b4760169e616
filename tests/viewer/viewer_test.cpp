// write_view on run directories the test writes itself: what the page embeds must be what the
// files say (values, rotor layout, events), and bad input must name the file, line and column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../app/cli_helpers.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/viewer/viewer.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rotorftc::text::InputError;
using rotorftc::viewer::write_view;

namespace {

fs::path test_root() {
  return fs::temp_directory_path() / ("rotorftc_viewer_test_" + std::to_string(getpid()));
}

/// Removes this process's directories when the tests are done.
class Cleanup : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(test_root()); }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new Cleanup);

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test_root() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A log with `n` rotors: x = 0.1 t, y = -0.2 t, z = -1 - 0.01 t, phi = 0.01 t, rotor k at
/// 4000 + 10 k + t rpm, rotor 1 losing `loss` from t = 1 s. `rows` rows at 100 Hz.
std::string make_log(int n, int rows, bool reference, double loss = 0.3, bool quaternion = false) {
  std::ostringstream os;
  os << "t_s,x_m,y_m,z_m,phi_rad,theta_rad,psi_rad";
  if (quaternion) os << ",qw,qx,qy,qz";
  for (int k = 1; k <= n; ++k) os << ",omega" << k << "_rpm";
  for (int k = 1; k <= n; ++k) os << ",omega" << k << "_cmd_rpm";
  os << ",thrust_N";
  for (int k = 1; k <= n; ++k) os << ",fault" << k;
  if (reference) os << ",x_ref_m,y_ref_m,z_ref_m,ftc_mode";
  os << "\n";
  os.precision(10);
  for (int i = 0; i < rows; ++i) {
    const double t = 0.01 * i;
    os << t << ',' << 0.1 * t << ',' << -0.2 * t << ',' << -1 - 0.01 * t << ',' << 0.01 * t
       << ",0,0";
    if (quaternion) os << ',' << std::cos(0.005 * t) << ',' << std::sin(0.005 * t) << ",0,0";
    for (int k = 1; k <= n; ++k) os << ',' << 4000 + 10 * k + t;
    for (int k = 1; k <= n; ++k) os << ",4000";
    os << ",15.7";
    for (int k = 1; k <= n; ++k) os << ',' << (k == 1 && t >= 1.0 ? loss : 0.0);
    if (reference)
      os << ',' << 0.1 * t + 0.05 << ',' << -0.2 * t << ',' << -1 - 0.01 * t << ','
         << (t >= 1.5 ? 1 : 0);
    os << "\n";
  }
  return os.str();
}

std::string vehicle_yaml(const std::vector<std::array<double, 3>>& pos) {
  std::ostringstream os;
  os.precision(17);
  os << "name: {value: test}\nrotor_speed_max_rpm: {value: 6000, unit: rpm}\nrotors:\n  value:\n";
  for (std::size_t k = 0; k < pos.size(); ++k)
    os << "    - {position_m: [" << pos[k][0] << ", " << pos[k][1] << ", " << pos[k][2]
       << "], spin: " << (k % 2 ? "cw" : "ccw") << "}\n";
  os << "  unit: m\n";
  return os.str();
}

/// The JSON the page carries, read back out of the written HTML.
json embedded(const std::string& page_path) {
  const std::string page = slurp(page_path);
  const std::string open = "<script id=\"flight-data\" type=\"application/json\">";
  const auto a = page.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = page.find("</script>", a);
  return json::parse(page.substr(a + open.size(), b - a - open.size()));
}

/// Undo the delta coding: value[i] = scale * (v[0] + ... + v[i]).
std::vector<double> column(const json& data, const std::string& name) {
  const json& c = data.at("columns").at(name);
  const double scale = c.at("scale").get<double>();
  std::vector<double> out;
  long long acc = 0;
  for (const auto& d : c.at("v")) {
    acc += d.get<long long>();
    out.push_back(scale * static_cast<double>(acc));
  }
  return out;
}

std::string error_of(const std::string& dir) {
  try {
    write_view(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(WriteView, FourRotorRunDirEmbedsTheLogTheLayoutAndTheEvents) {
  const fs::path d = fresh_dir("quad");
  write(d / "log.csv", make_log(4, 301, true));
  const double s = 0.25 / std::numbers::sqrt2;
  write(d / "vehicle.yaml", vehicle_yaml({{s, s, 0}, {-s, -s, 0}, {s, -s, 0}, {-s, s, 0}}));
  write(
      d / "metrics.json",
      R"({"status": "completed", "fault_onset_s": 1.0, "detected_rotor": 1, "detection_delay_s": 0.2})");
  const std::string path = write_view(d.string());
  EXPECT_EQ(fs::path(path), d / "view.html");
  const std::string page = slurp(path);
  EXPECT_FALSE(contains(page, "__ROTORFTC_FLIGHT_DATA__"));
  EXPECT_TRUE(contains(page, "<canvas id=\"scene\">"));
  // Self-contained: no script or style comes from elsewhere.
  EXPECT_FALSE(contains(page, "<script src"));
  EXPECT_FALSE(contains(page, "<link"));

  const json j = embedded(path);
  const json& m = j.at("meta");
  EXPECT_EQ(m.at("rotor_count"), 4);
  EXPECT_EQ(m.at("source_kind"), "run");
  EXPECT_EQ(m.at("status"), "completed");
  EXPECT_TRUE(m.at("layout_from_file").get<bool>());
  EXPECT_NEAR(m.at("rotors")[1].at("position_m")[0].get<double>(), -s, 1e-12);
  EXPECT_EQ(m.at("rotors")[2].at("spin"), "ccw");
  EXPECT_EQ(m.at("rotors")[3].at("spin"), "cw");
  EXPECT_EQ(m.at("rpm_max"), 6000.0);  // the vehicle's limit, not the log's maximum
  EXPECT_EQ(m.at("embedded_rows"), 301);

  // Values: what make_log wrote, to the stored quantum.
  const auto t = column(j, "t_s"), x = column(j, "x_m"), y = column(j, "y_m"),
             w3 = column(j, "omega3_rpm");
  ASSERT_EQ(t.size(), 301u);
  for (std::size_t i = 0; i < t.size(); i += 37) {
    EXPECT_NEAR(t[i], 0.01 * static_cast<double>(i), 1e-4);
    EXPECT_NEAR(x[i], 0.1 * t[i], 1e-4);
    EXPECT_NEAR(y[i], -0.2 * t[i], 1e-4);
    EXPECT_NEAR(w3[i], 4030 + t[i], 0.06);
  }
  const auto f1 = column(j, "fault1");
  EXPECT_NEAR(f1[150], 0.3, 1e-4);
  EXPECT_NEAR(f1[50], 0.0, 1e-12);
  // Only what the page needs: the command columns stay out.
  EXPECT_FALSE(j.at("columns").contains("omega1_cmd_rpm"));
  EXPECT_TRUE(j.at("columns").contains("x_ref_m"));

  // Events: onset from metrics.json, detection at onset + delay, the mode switch from ftc_mode.
  const json& ev = m.at("events");
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].at("kind"), "fault_onset");
  EXPECT_DOUBLE_EQ(ev[0].at("t_s").get<double>(), 1.0);
  EXPECT_TRUE(contains(ev[0].at("detail").get<std::string>(), "rotor 1"));
  EXPECT_EQ(ev[1].at("kind"), "fault_detected");
  EXPECT_NEAR(ev[1].at("t_s").get<double>(), 1.2, 1e-12);
  EXPECT_EQ(ev[1].at("detail"), "rotor 1");
  EXPECT_EQ(ev[2].at("kind"), "mode_switch");
  EXPECT_NEAR(ev[2].at("t_s").get<double>(), 1.5, 1e-9);
  EXPECT_EQ(ev[2].at("detail"), "mode 0 -> 1");
}

TEST(WriteView, SixRotorReplayDirHasSixRotorsAndNoReference) {
  const fs::path d = fresh_dir("hexa");
  write(d / "log.csv", make_log(6, 50, false, 0.0, true));
  std::vector<std::array<double, 3>> pos;
  for (int k = 0; k < 6; ++k)
    pos.push_back({0.3 * std::cos(k * std::numbers::pi / 3),
                   0.3 * std::sin(k * std::numbers::pi / 3), -0.02});
  write(d / "vehicle.yaml", vehicle_yaml(pos));
  write(d / "summary.json",
        R"({"command": "replay", "status": "completed", "fault_onset_s": null})");
  const json j = embedded(write_view(d.string()));
  const json& m = j.at("meta");
  EXPECT_EQ(m.at("rotor_count"), 6);
  EXPECT_EQ(m.at("rotors").size(), 6u);
  EXPECT_EQ(m.at("source_kind"), "replay");
  EXPECT_NEAR(m.at("rotors")[2].at("position_m")[1].get<double>(),
              0.3 * std::sin(2 * std::numbers::pi / 3), 1e-5);
  EXPECT_TRUE(j.at("columns").contains("omega6_rpm"));
  EXPECT_FALSE(j.at("columns").contains("omega7_rpm"));
  EXPECT_FALSE(j.at("columns").contains("x_ref_m"));
  EXPECT_TRUE(m.at("events").empty());  // fault_onset_s is null and no fault in the log
  // Quaternion columns are carried when the log has them.
  const auto qx = column(j, "qx");
  EXPECT_NEAR(qx[40], std::sin(0.005 * 0.4), 1e-5);
}

TEST(WriteView, WithoutVehicleYamlRotorsGoOnA25cmCircleAndThePageSaysSo) {
  const fs::path d = fresh_dir("hexa_fallback");
  write(d / "log.csv", make_log(6, 20, false, 0.0));
  const json m = embedded(write_view(d.string())).at("meta");
  ASSERT_EQ(m.at("rotors").size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto& p = m.at("rotors")[static_cast<std::size_t>(k)].at("position_m");
    const double x = p[0].get<double>(), y = p[1].get<double>();
    EXPECT_NEAR(std::hypot(x, y), 0.25, 1e-12);
    EXPECT_NEAR(std::atan2(y, x), std::remainder(k * std::numbers::pi / 3, 2 * std::numbers::pi),
                1e-12);
  }
  EXPECT_FALSE(m.at("layout_from_file").get<bool>());
  EXPECT_TRUE(contains(m.at("notes").dump(), "no vehicle.yaml"));

  // Four rotors without vehicle.yaml: the "+" numbering of the project's S500 (1 right, 3 front).
  const fs::path q = fresh_dir("quad_fallback");
  write(q / "log.csv", make_log(4, 200, true));
  const json mq = embedded(write_view(q.string())).at("meta");
  EXPECT_NEAR(mq.at("rotors")[0].at("position_m")[1].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(mq.at("rotors")[2].at("position_m")[0].get<double>(), 0.25, 1e-12);
  // No metrics: the onset is the first row where a fault column is above zero.
  ASSERT_FALSE(mq.at("events").empty());
  EXPECT_NEAR(mq.at("events")[0].at("t_s").get<double>(), 1.0, 1e-9);
}

TEST(WriteView, OutFileIsHonouredAndNoTemporaryIsLeft) {
  const fs::path d = fresh_dir("out");
  write(d / "log.csv", make_log(4, 10, true));
  const fs::path out = d / "elsewhere.html";
  EXPECT_EQ(fs::path(write_view(d.string(), out.string())), out);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(d / "view.html"));
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_TRUE(e.path().extension() != ".tmp") << e.path();
}

TEST(WriteView, EventsFileIsUsedAndCannotCloseTheDataScript) {
  const fs::path d = fresh_dir("events");
  write(d / "log.csv", make_log(4, 200, true));
  write(d / "events.csv",
        "t_s,kind,detail\n1.1,fault_detected,rotor 1 </script><b>x</b>\n0.5,mode_switch,a, b\n");
  const std::string path = write_view(d.string());
  const std::string page = slurp(path);
  const std::string tpl = rotorftc::viewer::view_template();
  auto count = [](const std::string& s) {
    std::size_t n = 0;
    for (auto p = s.find("</script>"); p != std::string::npos; p = s.find("</script>", p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(page), count(tpl));
  const json ev = embedded(path).at("meta").at("events");
  // events.csv's detection and mode switch replace the ones the log would give; sorted by time.
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0].at("kind"), "mode_switch");
  EXPECT_EQ(ev[0].at("detail"), "a, b");
  EXPECT_EQ(ev[1].at("kind"), "fault_onset");
  EXPECT_EQ(ev[2].at("kind"), "fault_detected");
  EXPECT_EQ(ev[2].at("detail"), "rotor 1 </script><b>x</b>");
}

TEST(WriteView, NonFiniteTailIsCutAndSaid) {
  const fs::path d = fresh_dir("diverged");
  std::string log = make_log(4, 30, false);
  log += "0.30,nan,0,0,0,0,0,4000,4000,4000,4000,4000,4000,4000,4000,15.7,0,0,0,0\n";
  write(d / "log.csv", log);
  const json j = embedded(write_view(d.string()));
  EXPECT_EQ(j.at("meta").at("embedded_rows"), 30);
  EXPECT_TRUE(contains(j.at("meta").at("notes").dump(), "non-finite"));
}

TEST(WriteView, LongLogsAreThinnedByAStrideKeepingTheLastRow) {
  const fs::path d = fresh_dir("long");
  const int rows = static_cast<int>(rotorftc::viewer::kMaxEmbeddedRows) + 1001;
  write(d / "log.csv", make_log(4, rows, false));
  const json j = embedded(write_view(d.string()));
  const auto t = column(j, "t_s");
  // stride 2: rows 0, 2, ..., and the last one (odd index)
  EXPECT_EQ(t.size(), static_cast<std::size_t>(rows / 2 + 1));
  EXPECT_NEAR(t[1] - t[0], 0.02, 1e-9);
  EXPECT_NEAR(t.back(), 0.01 * (rows - 1), 1e-4);
}

TEST(WriteViewErrors, MissingDirectoryOrLogNamesThePath) {
  const fs::path d = fresh_dir("errors") / "nope";
  std::string e = error_of(d.string());
  EXPECT_TRUE(contains(e, d.string())) << e;
  EXPECT_TRUE(contains(e, "no such directory")) << e;

  const fs::path empty = fresh_dir("empty");
  e = error_of(empty.string());
  EXPECT_TRUE(contains(e, (empty / "log.csv").string())) << e;
  EXPECT_TRUE(contains(e, "no such file")) << e;
}

TEST(WriteViewErrors, MalformedCsvNamesFileLineAndWhatWasExpected) {
  const fs::path d = fresh_dir("malformed");
  const std::string good = make_log(4, 5, false);
  const std::string header = good.substr(0, good.find('\n') + 1);
  const std::string row1 =
      good.substr(header.size(), good.find('\n', header.size()) + 1 - header.size());

  write(d / "log.csv", header + row1 + "0.01,1,2\n");
  std::string e = error_of(d.string());
  EXPECT_TRUE(contains(e, "log.csv:3:")) << e;
  EXPECT_TRUE(contains(e, "3 fields, expected 20")) << e;

  std::string bad = row1;
  bad.replace(bad.find(',') + 1, 1, "abc");  // x_m
  write(d / "log.csv", header + bad);
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "log.csv:2:")) << e;
  EXPECT_TRUE(contains(e, "column 'x_m' = 'abc")) << e;
  EXPECT_TRUE(contains(e, "expected a number")) << e;

  write(d / "log.csv", "t_s,x_m,y_m,z_m,phi_rad,theta_rad,omega1_rpm\n0,0,0,0,0,0,0\n");
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "log.csv:1:")) << e;
  EXPECT_TRUE(contains(e, "no column 'psi_rad'")) << e;

  write(d / "log.csv",
        "t_s,x_m,y_m,z_m,phi_rad,theta_rad,psi_rad,omega1_rpm,omega3_rpm\n0,0,0,0,0,0,0,1,1\n");
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "omega3_rpm' without omega2_rpm")) << e;

  write(d / "log.csv", header);
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "no data rows")) << e;

  write(d / "log.csv", header + row1 + row1);  // t = 0 twice is fine; then going back is not
  EXPECT_EQ(error_of(d.string()), "(no error)");
  write(d / "log.csv", good + row1);
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "log.csv:7:")) << e;
  EXPECT_TRUE(contains(e, "non-decreasing")) << e;
}

TEST(WriteViewErrors, VehicleAndMetricsProblemsNameTheFile) {
  const fs::path d = fresh_dir("vehicle_errors");
  write(d / "log.csv", make_log(4, 5, false));
  write(d / "vehicle.yaml", vehicle_yaml({{0.2, 0, 0}, {-0.2, 0, 0}, {0, 0.2, 0}}));
  std::string e = error_of(d.string());
  EXPECT_TRUE(contains(e, "vehicle.yaml:5:")) << e;  // where the list starts
  EXPECT_TRUE(contains(e, "3 rotors, expected 4")) << e;

  write(
      d / "vehicle.yaml",
      "rotors:\n  value:\n    - {position_m: [0.2, 0, 0], spin: ccw}\n    - {position_m: [-0.2, 0, "
      "0], spin: ccw}\n"
      "    - {position_m: [0, 0.2], spin: cw}\n    - {position_m: [0, -0.2, 0], spin: sideways}\n");
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "vehicle.yaml:5:")) << e;
  EXPECT_TRUE(contains(e, "rotors[2].position_m")) << e;
  EXPECT_TRUE(contains(e, "a list of 3 numbers")) << e;

  fs::remove(d / "vehicle.yaml");
  write(d / "metrics.json", "{\"fault_onset_s\": \"soon\"}");
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "metrics.json")) << e;
  EXPECT_TRUE(contains(e, "expected a number or null")) << e;

  write(d / "metrics.json", "{not json");
  e = error_of(d.string());
  EXPECT_TRUE(contains(e, "metrics.json")) << e;
  EXPECT_TRUE(contains(e, "not valid JSON")) << e;
}

// The command line on real run and replay directories made by the built rotorftc.
TEST(ViewCli, RunAndReplayDirectoriesGiveAPageAndBadInputExitsTwo) {
  using rotorftc::testing::run_cli;
  const fs::path root = fresh_dir("cli");
  const std::string src = ROTORFTC_SOURCE_DIR;
  // A run: the paper's 40% fault on rotor 1 at t = 10 s (scenarios/paper/fault40.yaml), cut to 12
  // s.
  const fs::path run = root / "run";
  auto r =
      run_cli("run " + src + "/scenarios/paper/fault40.yaml --set duration_s=12 --no-plot --out " +
              run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_cli("view " + run.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, (run / "view.html").string())) << r.output;
  const json jr = embedded((run / "view.html").string());
  EXPECT_EQ(jr.at("meta").at("rotor_count"), 4);
  EXPECT_EQ(jr.at("meta").at("source_kind"), "run");
  ASSERT_FALSE(jr.at("meta").at("events").empty());
  EXPECT_EQ(jr.at("meta").at("events")[0].at("kind"), "fault_onset");
  EXPECT_NEAR(jr.at("meta").at("events")[0].at("t_s").get<double>(), 10.0, 1e-9);
  EXPECT_TRUE(jr.at("columns").contains("x_ref_m"));

  // A replay: two seconds of hover commands, no controller columns, no reference.
  const fs::path replay = root / "replay";
  write(root / "commands.csv",
        "t_s,omega1_cmd_rpm,omega2_cmd_rpm,omega3_cmd_rpm,omega4_cmd_rpm\n0,4400,4400,4400,4400\n2,"
        "4400,4400,4400,4400\n");
  r = run_cli("replay " + (root / "commands.csv").string() + " --vehicle " + src +
              "/vehicles/s500.yaml --out " + replay.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = root / "replay.html";
  r = run_cli("view " + replay.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json jp = embedded(out.string());
  EXPECT_EQ(jp.at("meta").at("source_kind"), "replay");
  EXPECT_FALSE(jp.at("columns").contains("x_ref_m"));
  EXPECT_TRUE(jp.at("meta").at("events").empty());

  r = run_cli("view " + (root / "nope").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "rotorftc: error:")) << r.output;
  EXPECT_TRUE(contains(r.output, "no such directory")) << r.output;
}
