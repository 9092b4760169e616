#pragma once
// Figures of a run directory (DIR/log.csv + DIR/metrics.json) and comparisons across runs, drawn
// by gnuplot. Every figure is <name>.gp (a rerunnable, restylable script), <name>.csv (its data)
// and <name>.png / <name>.svg. See docs/figures.md for what each figure shows.
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rotorftc::report {

/// kDefault: PNG + SVG for the screen (1200x800 px, 11 pt), into figures/.
/// kPaper: vector PDF (pdfcairo) at journal column widths, 8 pt text at print size, one legend
/// below the panels, titles from the scenario, into figures/paper/ (docs/figures.md).
enum class FigureStyle { kDefault, kPaper };
/// Paper figure widths: single column 3.5 in, double column 7.16 in (IEEE/Elsevier), or both.
enum class PaperWidth { kSingle, kDouble, kBoth };

inline constexpr double kSingleColumnIn = 3.5;
inline constexpr double kDoubleColumnIn = 7.16;

/// "default" | "paper"; throws std::invalid_argument naming the value otherwise.
FigureStyle parse_figure_style(const std::string& text);
/// "single" | "double" | "both"; throws std::invalid_argument naming the value otherwise.
PaperWidth parse_paper_width(const std::string& text);

struct PlotOptions {
  std::string gnuplot;  // executable; empty: $ROTORFTC_GNUPLOT if set, else "gnuplot" on PATH
  int width_px = 1200;  // canvas size of PNG and SVG
  int height_px = 800;
  bool png = true;                // pngcairo, for viewing
  bool svg = true;                // svg, for papers
  std::size_t max_points = 5000;  // rows per figure data file (every k-th row kept); 0 keeps all
  std::string font = "Sans,11";   // gnuplot font spec
  FigureStyle style = FigureStyle::kDefault;  // kPaper ignores the size, formats and font above
  PaperWidth paper_width = PaperWidth::kBoth;
  int paper_font_pt = 8;  // printed text size of paper figures (titles too)
  /// Figures drawn inside a staging directory (absolute) that is then renamed to final_dir
  /// (absolute): the scripts name the final folder. Empty: drawn in place.
  std::filesystem::path staging_dir;
  /// plot_run: write the figures here instead of run_dir/figures (or figures/paper).
  std::filesystem::path output_dir;
  std::filesystem::path final_dir;

  /// Throws std::invalid_argument naming the field and value (size <= 0, no format).
  void validate() const;
};

struct PlotResult {
  std::vector<std::filesystem::path> figures;  // image files written (png, svg)
  std::vector<std::filesystem::path> scripts;  // gnuplot scripts written, one per figure
  std::vector<std::string> warnings;           // skipped figures or curves, gnuplot's own warnings
  std::vector<std::string> errors;  // gnuplot missing or failed: those images are missing
  bool gnuplot_found = false;

  bool ok() const { return errors.empty(); }
};

/// A list of (label, run directory).
using RunList = std::vector<std::pair<std::string, std::filesystem::path>>;

/// Figures of one run into run_dir/figures (paper style: run_dir/figures/paper): rates, euler,
/// rotors, moments, position, path3d, position_error, effectiveness, adaptive, wind (those whose
/// columns exist). Writes nothing outside
/// run_dir/figures. Bad input (missing log.csv, no t_s column, empty file, non-numeric field,
/// invalid metrics.json) throws std::runtime_error naming the file and line. A missing or
/// failing gnuplot does not throw: data and scripts are written and PlotResult says why the
/// images are missing.
PlotResult plot_run(const std::filesystem::path& run_dir, const PlotOptions& options = {});

/// Comparison figures into out_dir, one curve per run: compare_position_error, compare_rotor1_speed
/// (with its limit), compare_roll, compare_yaw; fault onsets marked. Titles start with
/// title_prefix (when non-empty). Data goes to out_dir/compare_run<k>.csv. Throws like plot_run.
/// Paper style writes into out_dir/paper and names each run by its fault ("20% loss") when its
/// scenario.yaml says so.
PlotResult plot_comparison(const RunList& runs, const std::filesystem::path& out_dir,
                           const std::string& title_prefix, const PlotOptions& options = {});

}  // namespace rotorftc::report
