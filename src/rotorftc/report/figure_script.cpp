#include "rotorftc/report/figure_script.hpp"

#include "rotorftc/text/atomic_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

namespace rotorftc::report::detail {
namespace {

// Layout of stacked panels, in screen coordinates (0..1) so panels align exactly.
constexpr double kLeft = 0.09, kRight = 0.80;  // key sits right of kRight
constexpr double kTop = 0.91, kBottom = 0.09, kGap = 0.015;
constexpr const char* kEventColor = "#555555";

std::string file_stem_comment(std::string_view text) {
  std::string out(text);
  for (auto& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

// Header shared by all scripts: how to rerun, settings, own folder, styles.
std::string preamble(std::string_view name, std::string_view title, const ScriptSettings& s,
                     const std::vector<std::string>& data_files) {
  std::ostringstream o;
  std::string formats;
  if (s.png) formats += "png";
  if (s.svg) formats += formats.empty() ? "svg" : " svg";
  o << "# rotorftc figure '" << name << "': " << file_stem_comment(title) << "\n"
    << "# Written by rotorftc::report. Rerun from any folder:  gnuplot "
    << file_stem_comment((s.folder / (std::string(name) + ".gp")).string()) << "\n"
    << "# It reads the data beside this script and writes " << name << ".png / " << name
    << ".svg beside it.\n"
    << "# Restyle freely: settings, line styles, labels below; each data file's header names its "
       "columns.\n\n"
    << "# ---- settings (override from the command line: gnuplot -e \"formats='svg'; width=1600\" "
    << name << ".gp) ----\n"
    << "if (!exists(\"formats\")) formats = " << gp_quote(formats)
    << "   # files to write: png and/or svg\n"
    << "if (!exists(\"width\")) width = " << s.width_px << "        # canvas size (px)\n"
    << "if (!exists(\"height\")) height = " << s.height_px << "\n"
    << "if (!exists(\"font_spec\")) font_spec = " << gp_quote(s.font) << "\n\n"
    << "# ---- this script's folder: gnuplot sets ARG0 to the script's path --------------\n"
    << "script = exists(\"ARG0\") ? ARG0 : ''\n"
    << "here = ''\n"
    << "do for [i = strlen(script):1:-1] { if (script[i:i] eq '/') { here = script[1:i]; break } "
       "}\n";
  const auto folder = s.folder.string();
  if (!folder.empty() && folder.find_first_of("\r\n") == std::string::npos) {
    o << "if (strlen(script) == 0) { here = " << gp_quote(folder + "/")
      << " }  # read from stdin\n";
  }
  for (std::size_t i = 0; i < data_files.size(); ++i) {
    o << "data" << (i + 1) << " = here." << gp_quote(data_files[i]) << "\n";
  }
  o << "\n# ---- style -------------------------------------------------------------------\n"
    << "set encoding utf8\n"
    << "set datafile separator comma\n"
    << "set datafile columnheaders\n"
    << "set grid xtics ytics lc rgb '#cccccc' lw 1 dt 1\n"
    << "set key outside right top Left reverse\n"
    << "set style line 1 lc rgb '#0072BD' lw 2        # measured\n"
    << "set style line 2 lc rgb '#D95319' lw 2 dt 2   # command / reference\n"
    << "set style line 3 lc rgb '#0072BD' lw 2        # components x/p/north\n"
    << "set style line 4 lc rgb '#D95319' lw 2        #            y/q/east\n"
    << "set style line 5 lc rgb '#77AC30' lw 2        #            z/r/altitude\n"
    << "set style line 6 lc rgb '#0072BD' lw 1.5 dt 2\n"
    << "set style line 7 lc rgb '#D95319' lw 1.5 dt 2\n"
    << "set style line 8 lc rgb '#77AC30' lw 1.5 dt 2\n"
    << "set style line 9 lc rgb '#A2142F' lw 1.5 dt 4 # actuator limits (Eq. 10)\n";
  const char* run_colors[kRunStyles] = {"#0072BD", "#D95319", "#EDB120", "#7E2F8E",
                                        "#77AC30", "#4DBEEE", "#A2142F", "#000000"};
  for (int k = 0; k < kRunStyles; ++k) {
    o << "set style line " << (kRun1 + k) << " lc rgb '" << run_colors[k] << "' lw 2"
      << (k == 0 ? "        # comparison runs\n" : "\n");
  }
  return o.str();
}

std::string terminal_loop_begin(std::string_view name) {
  std::ostringstream o;
  o << "\n# ---- draw once per format ------------------------------------------------------\n"
    << "do for [fmt in formats] {\n"
    << "  if (fmt ne 'png' && fmt ne 'svg') { print 'unknown format '.fmt.' (use png or svg)'; "
       "continue }\n"
    << "  if (fmt eq 'svg') {\n"
    << "    set terminal svg size width, height noenhanced font font_spec background rgb 'white'\n"
    << "  } else {\n"
    << "    set terminal pngcairo size width, height noenhanced font font_spec background rgb "
       "'white'\n"
    << "  }\n"
    << "  set output here." << gp_quote(std::string(name) + ".") << ".fmt\n";
  return o.str();
}

// Distinct data files in order of first use, and the variable naming each.
struct DataVars {
  std::vector<std::string> files;
  std::map<std::string, std::string> var;
  void add(const std::string& f) {
    if (var.count(f) != 0) return;
    files.push_back(f);
    var[f] = "data" + std::to_string(files.size());
  }
};

std::string using_clause(const std::string& x, const std::string& y) {
  return "using " + gp_quote(x) + ":" + gp_quote(y);
}

std::string title_clause(const std::string& title) {
  return title.empty() ? std::string("notitle") : "title " + gp_quote(title);
}

// ---- paper style --------------------------------------------------------------------------------
// Layout in inches, converted to screen fractions inside the script (the page height depends on
// the width and the number of panels).
constexpr double kPaperLeftIn = 0.7, kPaperRightIn = 0.12;
constexpr double kPaperTitleIn = 0.42;   // two title lines
constexpr double kPaperBottomIn = 0.5;   // x tics and x label
constexpr double kPaperKeyRowIn = 0.14;  // each row of the legend below
constexpr std::size_t kPaperKeyColumns =
    2;  // legend columns at single width (gnuplot fills columns)
constexpr double kPaperGapIn = 0.07;

std::string paper_widths(const ScriptSettings& s) {
  std::string w;
  if (s.paper_single) w += "single";
  if (s.paper_double) w += w.empty() ? "double" : " double";
  return w;
}

// The paper scripts' header: how to rerun, settings, own folder, styles (thinner lines).
std::string paper_preamble(std::string_view name, std::string_view title, const ScriptSettings& s,
                           const std::vector<std::string>& data_files) {
  std::ostringstream o;
  o << "# rotorftc figure '" << name << "' (paper style): " << file_stem_comment(title) << "\n"
    << "# Written by rotorftc::report (--style paper). Rerun from any folder:  gnuplot "
    << file_stem_comment((s.folder / (std::string(name) + ".gp")).string()) << "\n"
    << "# It reads the data beside this script and writes vector PDFs beside it: " << name
    << "_single.pdf (one journal column, 3.5 in wide) and " << name
    << "_double.pdf (two columns, 7.16 in).\n"
    << "# Restyle freely: settings, line styles, labels below; each data file's header names its "
       "columns.\n\n"
    << "# ---- settings (override from the command line: gnuplot -e \"widths='single'; font_pt=9\" "
    << name << ".gp) ----\n"
    << "if (!exists(\"widths\")) widths = " << gp_quote(paper_widths(s))
    << "   # single: 3.5 in, double: 7.16 in\n"
    << "if (!exists(\"font_pt\")) font_pt = " << s.paper_font_pt
    << "   # text size at print size (pt), titles too\n"
    << "if (!exists(\"font_name\")) font_name = 'Sans'\n"
    << "single_in = 3.5; double_in = 7.16\n"
    << "# pdfcairo draws text at 4/3 x fontscale x the font's size: fontscale 0.75 makes font_pt "
       "the\n"
    << "# printed size in points.\n"
    << "font_spec = sprintf('%s,%g', font_name, font_pt)\n"
    << "title_font = sprintf(',%g', font_pt)\n\n"
    << "# ---- this script's folder: gnuplot sets ARG0 to the script's path --------------\n"
    << "script = exists(\"ARG0\") ? ARG0 : ''\n"
    << "here = ''\n"
    << "do for [i = strlen(script):1:-1] { if (script[i:i] eq '/') { here = script[1:i]; break } "
       "}\n";
  const auto folder = s.folder.string();
  if (!folder.empty() && folder.find_first_of("\r\n") == std::string::npos) {
    o << "if (strlen(script) == 0) { here = " << gp_quote(folder + "/")
      << " }  # read from stdin\n";
  }
  for (std::size_t i = 0; i < data_files.size(); ++i) {
    o << "data" << (i + 1) << " = here." << gp_quote(data_files[i]) << "\n";
  }
  o << "\n# ---- style -------------------------------------------------------------------\n"
    << "set encoding utf8\n"
    << "set datafile separator comma\n"
    << "set datafile columnheaders\n"
    << "set grid xtics ytics lc rgb '#dddddd' lw 0.5 dt 1\n"
    << "set tics scale 0.6\n"
    << "set style line 1 lc rgb '#0072BD' lw 1.5        # measured\n"
    << "set style line 2 lc rgb '#D95319' lw 1.5 dt 2   # command / reference\n"
    << "set style line 3 lc rgb '#0072BD' lw 1.5        # components x/p/north\n"
    << "set style line 4 lc rgb '#D95319' lw 1.5        #            y/q/east\n"
    << "set style line 5 lc rgb '#77AC30' lw 1.5        #            z/r/altitude\n"
    << "set style line 6 lc rgb '#0072BD' lw 1.2 dt 2\n"
    << "set style line 7 lc rgb '#D95319' lw 1.2 dt 2\n"
    << "set style line 8 lc rgb '#77AC30' lw 1.2 dt 2\n"
    << "set style line 9 lc rgb '#A2142F' lw 1.2 dt 4   # actuator limits (Eq. 10)\n";
  const char* run_colors[kRunStyles] = {"#0072BD", "#D95319", "#EDB120", "#7E2F8E",
                                        "#77AC30", "#4DBEEE", "#A2142F", "#000000"};
  for (int k = 0; k < kRunStyles; ++k) {
    o << "set style line " << (kRun1 + k) << " lc rgb '" << run_colors[k] << "' lw 1.5"
      << (k == 0 ? "        # comparison runs\n" : "\n");
  }
  return o.str();
}

// Opens the loop over widths: sets width_in, height_in (from the given expression) and the PDF.
std::string paper_loop_begin(std::string_view name, const std::string& height_expr) {
  std::ostringstream o;
  o << "\n# ---- draw once per width ------------------------------------------------------\n"
    << "do for [w in widths] {\n"
    << "  if (w ne 'single' && w ne 'double') { print 'unknown width '.w.' (use single or "
       "double)'; continue }\n"
    << "  width_in = (w eq 'single') ? single_in : double_in\n"
    << "  height_in = " << height_expr << "\n"
    << "  set terminal pdfcairo size width_in, height_in noenhanced font font_spec fontscale 0.75 "
       "linewidth 1 background rgb 'white'\n"
    << "  set output here." << gp_quote(std::string(name) + "_") << ".w.'.pdf'\n";
  return o.str();
}

// Title and subtitle as one gnuplot string expression, on two lines.
std::string paper_title(const std::string& title, const std::string& subtitle) {
  if (subtitle.empty()) return gp_quote(title);
  return gp_quote(title) + ".\"\\n\"." + gp_quote(subtitle);
}

// The key of a panel: the first panel with titled curves puts its key below the panels; a later
// panel shows its own only when its entries differ from every key already drawn.
std::vector<int> paper_key_placement(const std::vector<Panel>& panels) {
  std::vector<int> where(panels.size(), 0);  // 0 none, 1 below, 2 inside
  std::vector<std::string> shown;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    std::string entries;
    for (const auto& c : panels[i].curves) {
      if (!c.title.empty()) entries += c.title + "\n";
    }
    for (const auto& l : panels[i].hlines) {
      if (!l.title.empty()) entries += l.title + "\n";
    }
    bool titled = false;
    for (const auto& c : panels[i].curves) titled = titled || !c.title.empty();
    for (const auto& l : panels[i].hlines) titled = titled || !l.title.empty();
    if (!titled || std::find(shown.begin(), shown.end(), entries) != shown.end()) continue;
    where[i] = shown.empty() ? 1 : 2;
    shown.push_back(entries);
  }
  return where;
}

// A panel's `plot` command: its curves, then its horizontal lines, one item a line.
void plot_panel(std::ostringstream& o, const Panel& p, DataVars& vars) {
  std::vector<std::string> items;
  for (const auto& c : p.curves) {
    items.push_back(vars.var[c.data_file] + " " + using_clause(c.x_column, c.y_column) +
                    " with lines ls " + std::to_string(c.style) + (c.dashed ? " dt 2 " : " ") +
                    title_clause(c.title));
  }
  for (const auto& l : p.hlines) {
    items.push_back(gp_number(l.value) + " with lines ls " + std::to_string(l.style) + " " +
                    title_clause(l.title));
  }
  o << "  plot ";
  for (std::size_t k = 0; k < items.size(); ++k) {
    o << (k ? ", \\\n       " : "") << items[k];
  }
  o << "\n";
}

// One panel of a paper-style time figure: margins, axes, key and plot (inside the format loop).
void paper_time_panel(std::ostringstream& o, const TimeFigure& fig, std::size_t i, int key,
                      DataVars& vars) {
  const std::size_t n = fig.panels.size();
  const auto& p = fig.panels[i];
  const bool last = i + 1 == n;
  const auto& ylabel = p.paper_ylabel.empty() ? p.ylabel : p.paper_ylabel;
  o << "\n  # panel " << (i + 1) << ": " << file_stem_comment(ylabel) << "\n"
    << "  set tmargin at screen 1 - top_in / height_in - " << i << " * (ph + pg)"
    << "; set bmargin at screen 1 - top_in / height_in - " << i << " * (ph + pg) - ph\n";
  if (last)
    o << "  set format x '%g'; set xlabel " << gp_quote(fig.xlabel) << " offset 0,0.3\n";
  else
    o << "  set format x ''; unset xlabel\n";
  o << "  set ylabel " << gp_quote(ylabel) << "\n";
  if (p.yrange) {
    o << "  set yrange [" << gp_number(p.yrange->first) << ":" << gp_number(p.yrange->second)
      << "]\n";
  } else {
    o << "  set autoscale y\n";
  }
  if (p.paper_ytic > 0)
    o << "  set ytics " << gp_number(p.paper_ytic) << "\n";
  else
    o << "  set ytics autofreq\n";
  if (key == 1)
    o << "  set key at screen 0.5, 0.04 / height_in center bottom horizontal Left reverse "
         "samplen 2 width -1   # one legend for all panels, below them\n";
  else if (key == 2)
    o << "  set key inside top right horizontal Left reverse samplen 2 opaque box lw 0.5\n";
  else
    o << "  unset key\n";
  plot_panel(o, p, vars);
}

std::string paper_time_figure_script(const TimeFigure& fig, const ScriptSettings& settings) {
  DataVars vars;
  for (const auto& p : fig.panels) {
    for (const auto& c : p.curves) vars.add(c.data_file);
  }
  const auto keys = paper_key_placement(fig.panels);
  std::size_t key_rows = 0;  // of the legend below: up to kPaperKeyColumns entries a row
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    if (keys[i] != 1) continue;
    std::size_t n = 0;
    for (const auto& c : fig.panels[i].curves) n += !c.title.empty();
    for (const auto& l : fig.panels[i].hlines) n += !l.title.empty();
    key_rows = (n + kPaperKeyColumns - 1) / kPaperKeyColumns;
  }
  std::ostringstream o;
  o << paper_preamble(fig.name, fig.title, settings, vars.files);
  o << "panel_in = " << (fig.panels.size() == 1 ? "1.6" : "0.95")
    << "; gap_in = " << gp_number(kPaperGapIn) << "; top_in = " << gp_number(kPaperTitleIn)
    << "; bottom_in = "
    << gp_number(kPaperBottomIn + kPaperKeyRowIn * static_cast<double>(key_rows))
    << "   # layout (in)\n"
    << "panels = " << fig.panels.size() << "\n";
  if (fig.t1_s > fig.t0_s) {
    o << "set xrange [" << gp_number(fig.t0_s) << ":" << gp_number(fig.t1_s) << "]\n";
  }
  if (!fig.events.empty())
    o << "\n# ---- events (from metrics.json) ---------------------------------------------\n";
  for (std::size_t k = 0; k < fig.events.size(); ++k) {
    const auto& e = fig.events[k];
    const auto color = gp_quote(e.color.empty() ? kEventColor : e.color);
    o << "set arrow " << (k + 1) << " from " << gp_number(e.t_s) << ", graph 0 to "
      << gp_number(e.t_s) << ", graph 1 nohead front lc rgb " << color << " lw 1.2 dt 3\n"
      << "set label " << (k + 1) << " " << gp_quote(e.label) << " at " << gp_number(e.t_s)
      << ", graph 1 offset 0.4,-0.8 front textcolor rgb " << color << "\n";
  }
  o << paper_loop_begin(fig.name,
                        "top_in + bottom_in + panels * panel_in * (w eq 'single' ? 1.0 : 0.85) "
                        "+ (panels - 1) * gap_in");
  o << "  ph = panel_in * (w eq 'single' ? 1.0 : 0.85) / height_in; pg = gap_in / height_in\n"
    << "  set lmargin at screen " << gp_number(kPaperLeftIn) << " / width_in\n"
    << "  set rmargin at screen 1 - " << gp_number(kPaperRightIn) << " / width_in\n"
    << "  set multiplot title " << paper_title(fig.title, fig.subtitle) << " font title_font\n";
  for (std::size_t i = 0; i < fig.panels.size(); ++i) paper_time_panel(o, fig, i, keys[i], vars);
  o << "  unset multiplot\n  set output\n}\n";
  return o.str();
}

std::string paper_path_figure_script(const PathFigure& fig, const ScriptSettings& settings) {
  DataVars vars;
  for (const auto& c : fig.curves) vars.add(c.data_file);
  std::ostringstream o;
  o << paper_preamble(fig.name, fig.title, settings, vars.files);
  o << "set xlabel " << gp_quote(fig.xlabel) << "\n"
    << "set ylabel " << gp_quote(fig.ylabel) << "\n"
    << "set zlabel " << gp_quote(fig.zlabel) << " rotate parallel\n"
    << "set grid xtics ytics ztics lc rgb '#dddddd' lw 0.5\n"
    << "set view 60, 30, 1.1, 1.0\n"
    << "set view equal xy   # same scale east and north: circles stay circles\n"
    << "set xyplane relative 0\n";
  if (fig.paper_xtic > 0) o << "set xtics " << gp_number(fig.paper_xtic) << "\n";
  if (fig.paper_ytic > 0) o << "set ytics " << gp_number(fig.paper_ytic) << "\n";
  o << "set key at screen 0.5, screen 0.02 center bottom horizontal Left reverse samplen 2 "
       "width -2\n";
  for (std::size_t k = 0; k < fig.markers.size(); ++k) {
    const auto& m = fig.markers[k];
    o << "set label " << (k + 1) << " " << gp_quote(m.label) << " at " << gp_number(m.x) << ", "
      << gp_number(m.y) << ", " << gp_number(m.z)
      << " point pt 7 ps 0.6 lc rgb '#333333' offset 0.6,0.4 front\n";
  }
  o << paper_loop_begin(fig.name, "(w eq 'single') ? 3.0 : 3.6");
  o << "  set title " << paper_title(fig.title, fig.subtitle) << " font title_font\n  splot ";
  for (std::size_t k = 0; k < fig.curves.size(); ++k) {
    const auto& c = fig.curves[k];
    o << (k ? ", \\\n        " : "") << vars.var[c.data_file] << " using " << gp_quote(c.x_column)
      << ":" << gp_quote(c.y_column) << ":" << gp_quote(fig.z_columns.at(k)) << " with lines ls "
      << c.style << " " << title_clause(c.title);
  }
  o << "\n  set output\n}\n";
  return o.str();
}

}  // namespace

std::vector<std::string> paper_outputs(std::string_view name, const ScriptSettings& settings) {
  std::vector<std::string> out;
  if (settings.paper_single) out.push_back(std::string(name) + "_single.pdf");
  if (settings.paper_double) out.push_back(std::string(name) + "_double.pdf");
  return out;
}

bool DataTable::has(std::string_view name) const {
  for (const auto& n : names) {
    if (n == name) return true;
  }
  return false;
}

void write_data_csv(const std::filesystem::path& file, const DataTable& table,
                    std::size_t max_rows) {
  text::AtomicFile out(file.string());  // throws text::IoError naming the file and the OS error
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    if (c) out.write(",");
    out.write(table.names[c]);
  }
  out.write("\n");
  const std::size_t n = table.rows();
  const std::size_t stride = (max_rows == 0 || n <= max_rows) ? 1 : (n + max_rows - 1) / max_rows;
  char buf[64];
  auto write_row = [&](std::size_t r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const auto res = std::to_chars(buf, buf + sizeof buf, table.columns[c][r]);
      if (c) out.write(",");
      out.write(buf, static_cast<std::size_t>(res.ptr - buf));
    }
    out.write("\n");
  };
  for (std::size_t r = 0; r < n; r += stride) write_row(r);
  if (n > 0 && (n - 1) % stride != 0) write_row(n - 1);
  out.commit();
}

std::string gp_quote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'')
      out += "''";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  out += '\'';
  return out;
}

std::string gp_number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // gnuplot reads "3" as an integer (integer division!), so keep numbers real.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string time_figure_script(const TimeFigure& fig, const ScriptSettings& settings) {
  if (settings.paper) return paper_time_figure_script(fig, settings);
  DataVars vars;
  for (const auto& p : fig.panels) {
    for (const auto& c : p.curves) vars.add(c.data_file);
  }
  std::ostringstream o;
  o << preamble(fig.name, fig.title, settings, vars.files);
  o << "set lmargin at screen " << gp_number(kLeft) << "\n"
    << "set rmargin at screen " << gp_number(kRight) << "\n";
  if (fig.t1_s > fig.t0_s) {
    o << "set xrange [" << gp_number(fig.t0_s) << ":" << gp_number(fig.t1_s) << "]\n";
  }
  if (!fig.events.empty())
    o << "\n# ---- events (from metrics.json) ---------------------------------------------\n";
  for (std::size_t k = 0; k < fig.events.size(); ++k) {
    const auto& e = fig.events[k];
    const auto color = gp_quote(e.color.empty() ? kEventColor : e.color);
    o << "set arrow " << (k + 1) << " from " << gp_number(e.t_s) << ", graph 0 to "
      << gp_number(e.t_s) << ", graph 1 nohead front lc rgb " << color << " lw 1.5 dt 3\n"
      << "set label " << (k + 1) << " " << gp_quote(e.label) << " at " << gp_number(e.t_s)
      << ", graph 1 offset 0.5,-0.9 front textcolor rgb " << color << "\n";
  }
  o << terminal_loop_begin(fig.name);
  o << "  set multiplot title " << gp_quote(fig.title) << " font ',13'\n";
  const std::size_t n = fig.panels.size();
  const double h = (kTop - kBottom - kGap * static_cast<double>(n > 0 ? n - 1 : 0)) /
                   static_cast<double>(n > 0 ? n : 1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = fig.panels[i];
    const double top = kTop - static_cast<double>(i) * (h + kGap);
    const bool last = i + 1 == n;
    o << "\n  # panel " << (i + 1) << ": " << file_stem_comment(p.ylabel) << "\n"
      << "  set tmargin at screen " << gp_number(top) << "; set bmargin at screen "
      << gp_number(top - h) << "\n";
    if (last)
      o << "  set format x '%g'; set xlabel " << gp_quote(fig.xlabel) << "\n";
    else
      o << "  set format x ''; unset xlabel\n";
    o << "  set ylabel " << gp_quote(p.ylabel) << "\n";
    if (p.yrange) {
      o << "  set yrange [" << gp_number(p.yrange->first) << ":" << gp_number(p.yrange->second)
        << "]\n";
    } else {
      o << "  set autoscale y\n";
    }
    plot_panel(o, p, vars);
  }
  o << "  unset multiplot\n  set output\n}\n";
  return o.str();
}

std::string path_figure_script(const PathFigure& fig, const ScriptSettings& settings) {
  if (settings.paper) return paper_path_figure_script(fig, settings);
  DataVars vars;
  for (const auto& c : fig.curves) vars.add(c.data_file);
  std::ostringstream o;
  o << preamble(fig.name, fig.title, settings, vars.files);
  o << "set xlabel " << gp_quote(fig.xlabel) << "\n"
    << "set ylabel " << gp_quote(fig.ylabel) << "\n"
    << "set zlabel " << gp_quote(fig.zlabel) << " rotate parallel\n"
    << "set grid xtics ytics ztics lc rgb '#d9d9d9'\n"
    << "set view 60, 30, 1.25, 1.0\n"
    << "set view equal xy   # same scale east and north: circles stay circles\n"
    << "set xyplane relative 0\n";
  for (std::size_t k = 0; k < fig.markers.size(); ++k) {
    const auto& m = fig.markers[k];
    o << "set label " << (k + 1) << " " << gp_quote(m.label) << " at " << gp_number(m.x) << ", "
      << gp_number(m.y) << ", " << gp_number(m.z)
      << " point pt 7 ps 1.2 lc rgb '#333333' offset 1,0.5 front\n";
  }
  o << terminal_loop_begin(fig.name);
  o << "  set title " << gp_quote(fig.title) << " font ',13'\n  splot ";
  for (std::size_t k = 0; k < fig.curves.size(); ++k) {
    const auto& c = fig.curves[k];
    o << (k ? ", \\\n        " : "") << vars.var[c.data_file] << " using " << gp_quote(c.x_column)
      << ":" << gp_quote(c.y_column) << ":" << gp_quote(fig.z_columns.at(k)) << " with lines ls "
      << c.style << " " << title_clause(c.title);
  }
  o << "\n  set output\n}\n";
  return o.str();
}

}  // namespace rotorftc::report::detail
