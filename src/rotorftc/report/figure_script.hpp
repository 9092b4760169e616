#pragma once
// Figure descriptions and the gnuplot scripts that draw them (internal to rotorftc::report).
// A script reads its data from CSV files beside it and writes <name>.png / <name>.svg beside it,
// finding its own folder from ARG0, so `gnuplot /any/path/figures/rates.gp` works from any cwd.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rotorftc::report::detail {

/// Line styles every script defines (numbers are gnuplot `ls` indices).
enum Style : int {
  kMeasured = 1,    // solid blue
  kCommand = 2,     // dashed orange: command or reference
  kComponent1 = 3,  // solid blue / orange / green: the three components of a vector
  kComponent2 = 4,
  kComponent3 = 5,
  kComponent1Dashed = 6,
  kComponent2Dashed = 7,
  kComponent3Dashed = 8,
  kLimit = 9,  // dash-dot dark red: actuator limit (Eq. 10)
  kRun1 = 11,  // comparison runs, kRun1 + k for run k (up to 8 colours, then they repeat)
};
inline constexpr int kRunStyles = 8;

/// A table written as CSV (header of names, shortest round-trip numbers) for gnuplot to read.
struct DataTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  void add(std::string name, std::vector<double> values) {
    names.push_back(std::move(name));
    columns.push_back(std::move(values));
  }
  bool has(std::string_view name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

/// Writes every stride-th row (and the last), stride = ceil(rows / max_rows); max_rows 0 keeps
/// all. Throws std::runtime_error naming the file when it cannot be written.
void write_data_csv(const std::filesystem::path& file, const DataTable& table,
                    std::size_t max_rows);

struct Curve {
  std::string data_file;  // CSV beside the script
  std::string x_column;
  std::string y_column;
  std::string title;
  int style = kMeasured;
  bool dashed = false;  // the style's colour, dashed (an estimate beside its true value)
};

struct HLine {
  double value = 0.0;
  std::string title;  // empty: no key entry
  int style = kLimit;
};

struct VLine {
  double t_s = 0.0;
  std::string label;  // drawn at the top of each panel
  std::string color;  // e.g. "#555555"
};

struct Panel {
  std::string ylabel;
  std::string paper_ylabel;  // shorter label for the small panels of paper figures (empty: ylabel)
  std::vector<Curve> curves;
  std::vector<HLine> hlines;
  std::optional<std::pair<double, double>> yrange;  // empty: autoscale
  double paper_ytic = 0.0;  // paper style: y tic step (0: gnuplot's), about 4 tics per panel
};

/// Panels stacked over a shared time axis.
struct TimeFigure {
  std::string name;      // file stem: <name>.gp, .png, .svg
  std::string title;     // figure title
  std::string subtitle;  // paper style: second title line (the run in words)
  std::string xlabel = "time t (s)";
  std::vector<Panel> panels;
  std::vector<VLine> events;
  double t0_s = 0.0, t1_s = 0.0;  // x range (ignored when t1 <= t0)
};

struct Marker {
  double x = 0.0, y = 0.0, z = 0.0;
  std::string label;
};

/// One 3D path figure (x, y, z columns), optional reference, labelled markers.
struct PathFigure {
  std::string name;
  std::string title;
  std::string subtitle;  // paper style: second title line
  std::string xlabel, ylabel, zlabel;
  std::vector<Curve> curves;  // x_column and y_column used; z in z_columns
  std::vector<std::string> z_columns;
  std::vector<Marker> markers;
  double paper_xtic = 0.0, paper_ytic = 0.0;  // paper style: tic steps (0: gnuplot's)
};

struct ScriptSettings {
  int width_px = 1200;
  int height_px = 800;
  bool png = true;
  bool svg = true;
  std::string font = "Sans,11";
  std::filesystem::path folder;  // absolute folder of the script (fallback when ARG0 is empty)
  // Paper style: <name>_single.pdf / <name>_double.pdf by pdfcairo; the pixel size, png/svg and
  // font above are not used.
  bool paper = false;
  bool paper_single = true;
  bool paper_double = true;
  int paper_font_pt = 8;
};

/// File names a paper-style script writes: <name>_single.pdf and/or <name>_double.pdf.
std::vector<std::string> paper_outputs(std::string_view name, const ScriptSettings& settings);

/// A gnuplot string literal: single quotes doubled, line breaks replaced by spaces.
std::string gp_quote(std::string_view text);
/// A number as gnuplot reads it back exactly (NaN for non-finite values).
std::string gp_number(double v);

std::string time_figure_script(const TimeFigure& fig, const ScriptSettings& settings);
std::string path_figure_script(const PathFigure& fig, const ScriptSettings& settings);

}  // namespace rotorftc::report::detail
