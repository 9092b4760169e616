#pragma once
// Small x-y figures of campaign summaries, drawn by gnuplot with the report module's
// conventions: <name>.gp (rerunnable from any folder: it finds its data beside itself via ARG0,
// settings overridable with gnuplot -e), <name>.csv, <name>.png and <name>.svg.
#include <filesystem>
#include <string>
#include <vector>

namespace rotorftc::campaign {

struct XyCurve {
  std::string y_column;
  std::string title;
  std::string low_column, high_column;  // error bars when both are set
};

struct XyFigure {
  std::string name;  // file stem
  std::string title;
  std::string xlabel, ylabel;
  std::string data_file;  // CSV beside the script, x column first
  std::string x_column;
  std::vector<XyCurve> curves;
  bool log_y = false;
  double y_min = 0.0, y_max = 0.0;  // y range when y_max > y_min, else autoscale
};

/// Paper style (--style paper) of a figure: title without the campaign id, a second line, the
/// key's place inside the plot (gnuplot words: "bottom left", "top left", ...).
struct XyPaperText {
  std::string title, subtitle;
  std::string key = "top right";
  std::string ylabel;  // shorter y label for the small plot (empty: the figure's)
};

/// The gnuplot script of a figure whose data lie in `folder`.
std::string xy_script(const XyFigure& fig, const std::filesystem::path& folder);

/// The paper-style script: <name>_single.pdf (3.5 in) and <name>_double.pdf (7.16 in) by
/// pdfcairo, 8 pt text at print size, the key inside the plot.
std::string xy_paper_script(const XyFigure& fig, const XyPaperText& text,
                            const std::filesystem::path& folder);

/// Writes each figure's script into folder (the data must be there already) and, when `render`,
/// runs gnuplot on each. Returns what went wrong (gnuplot missing or failing), empty if nothing.
std::vector<std::string> write_figures(const std::vector<XyFigure>& figures,
                                       const std::filesystem::path& folder, bool render);
/// The same with the paper-style scripts (text[k] for figures[k]).
std::vector<std::string> write_paper_figures(const std::vector<XyFigure>& figures,
                                             const std::vector<XyPaperText>& text,
                                             const std::filesystem::path& folder, bool render);

}  // namespace rotorftc::campaign
