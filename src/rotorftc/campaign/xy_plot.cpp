#include "rotorftc/campaign/xy_plot.hpp"

#include "rotorftc/text/atomic_file.hpp"

#include <fstream>
#include <sstream>

#include "rotorftc/report/figure_script.hpp"
#include "rotorftc/report/gnuplot.hpp"

namespace rotorftc::campaign {
namespace {

// Colours of the report module's comparison runs, then dashed repeats.
constexpr const char* kColors[] = {"#0072BD", "#D95319", "#EDB120", "#7E2F8E",
                                   "#77AC30", "#4DBEEE", "#A2142F", "#000000"};
constexpr int kNumColors = 8;

// Text in a script comment: one line (a line break would end the comment and start a command).
std::string comment_text(const std::string& text) {
  std::string out = text;
  for (auto& ch : out)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = ' ';
  return out;
}

}  // namespace

std::string xy_script(const XyFigure& fig, const std::filesystem::path& folder) {
  std::ostringstream o;
  o << "# rotorftc campaign figure '" << fig.name << "': " << comment_text(fig.title) << "\n"
    << "# Written by rotorftc campaign. Rerun from any folder:  gnuplot "
    << (folder / (fig.name + ".gp")).string() << "\n# It reads " << fig.data_file
    << " beside this script and writes " << fig.name << ".png / " << fig.name
    << ".svg beside it.\n\n"
    << "# ---- settings (override: gnuplot -e \"formats='svg'; width=1600\" " << fig.name
    << ".gp) ----\n"
    << "if (!exists(\"formats\")) formats = 'png svg'\n"
    << "if (!exists(\"width\")) width = 1200\n"
    << "if (!exists(\"height\")) height = 800\n"
    << "if (!exists(\"font_spec\")) font_spec = 'Sans,11'\n\n"
    << "script = exists(\"ARG0\") ? ARG0 : ''\n"
    << "here = ''\n"
    << "do for [i = strlen(script):1:-1] { if (script[i:i] eq '/') { here = script[1:i]; break } "
       "}\n"
    << "if (strlen(script) == 0) { here = " << report::detail::gp_quote(folder.string() + "/")
    << " }  # read from stdin\n"
    << "data = here." << report::detail::gp_quote(fig.data_file) << "\n\n"
    << "set encoding utf8\nset datafile separator comma\nset datafile columnheaders\n"
    << "set datafile missing ''\n"
    << "set grid xtics ytics lc rgb '#cccccc' lw 1 dt 1\n"
    << "set key outside right top Left reverse\n";
  for (int k = 0; k < 2 * kNumColors; ++k)
    o << "set style line " << (k + 1) << " lc rgb '" << kColors[k % kNumColors]
      << "' lw 2 pt 7 ps 0.8" << (k >= kNumColors ? " dt 2" : "") << "\n";
  o << "set xlabel " << report::detail::gp_quote(fig.xlabel) << "\nset ylabel "
    << report::detail::gp_quote(fig.ylabel) << "\n";
  if (fig.log_y) o << "set logscale y\n";
  if (fig.y_max > fig.y_min) o << "set yrange [" << fig.y_min << ":" << fig.y_max << "]\n";
  o << "\ndo for [fmt in formats] {\n"
    << "  if (fmt eq 'svg') {\n"
    << "    set terminal svg size width, height noenhanced font font_spec background rgb 'white'\n"
    << "  } else {\n"
    << "    set terminal pngcairo size width, height noenhanced font font_spec background rgb "
       "'white'\n"
    << "  }\n"
    << "  set output here." << report::detail::gp_quote(fig.name + ".") << ".fmt\n"
    << "  set title " << report::detail::gp_quote(fig.title) << " font ',13'\n"
    << "  plot ";
  for (std::size_t k = 0; k < fig.curves.size(); ++k) {
    const auto& c = fig.curves[k];
    const int style = static_cast<int>(k % (2 * kNumColors)) + 1;
    o << (k ? ", \\\n       " : "") << "data using " << report::detail::gp_quote(fig.x_column)
      << ":" << report::detail::gp_quote(c.y_column);
    if (!c.low_column.empty() && !c.high_column.empty())
      o << ":" << report::detail::gp_quote(c.low_column) << ":"
        << report::detail::gp_quote(c.high_column) << " with yerrorlines";
    else
      o << " with linespoints";
    o << " ls " << style << " title " << report::detail::gp_quote(c.title);
  }
  o << "\n  set output\n}\n";
  return o.str();
}

std::string xy_paper_script(const XyFigure& fig, const XyPaperText& text,
                            const std::filesystem::path& folder) {
  using report::detail::gp_quote;
  const std::string title = text.title.empty() ? fig.title : text.title;
  std::ostringstream o;
  o << "# rotorftc campaign figure '" << fig.name << "' (paper style): " << comment_text(title)
    << "\n"
    << "# Written by rotorftc campaign --style paper. Rerun from any folder:  gnuplot "
    << (folder / (fig.name + ".gp")).string() << "\n# It reads " << fig.data_file
    << " beside this script and writes " << fig.name << "_single.pdf (3.5 in wide) and " << fig.name
    << "_double.pdf (7.16 in) beside it.\n\n"
    << "# ---- settings (override: gnuplot -e \"widths='single'; font_pt=9\" " << fig.name
    << ".gp) ----\n"
    << "if (!exists(\"widths\")) widths = 'single double'\n"
    << "if (!exists(\"font_pt\")) font_pt = 8   # text size at print size (pt)\n"
    << "if (!exists(\"font_name\")) font_name = 'Sans'\n"
    << "# pdfcairo draws text at 4/3 x fontscale x the font's size: fontscale 0.75 prints "
       "font_pt.\n"
    << "font_spec = sprintf('%s,%g', font_name, font_pt)\n"
    << "title_font = sprintf(',%g', font_pt)\n\n"
    << "script = exists(\"ARG0\") ? ARG0 : ''\n"
    << "here = ''\n"
    << "do for [i = strlen(script):1:-1] { if (script[i:i] eq '/') { here = script[1:i]; break } "
       "}\n"
    << "if (strlen(script) == 0) { here = " << gp_quote(folder.string() + "/")
    << " }  # read from stdin\n"
    << "data = here." << gp_quote(fig.data_file) << "\n\n"
    << "set encoding utf8\nset datafile separator comma\nset datafile columnheaders\n"
    << "set datafile missing ''\n"
    << "set grid xtics ytics lc rgb '#dddddd' lw 0.5 dt 1\n"
    << "set tics scale 0.6\n"
    << "set key inside " << text.key
    << " vertical Left reverse samplen 2 spacing 1 opaque box lw 0.5\n";
  for (int k = 0; k < 2 * kNumColors; ++k)
    o << "set style line " << (k + 1) << " lc rgb '" << kColors[k % kNumColors]
      << "' lw 1.5 pt 7 ps 0.35" << (k >= kNumColors ? " dt 2" : "") << "\n";
  o << "set xlabel " << gp_quote(fig.xlabel) << " offset 0,0.4\nset ylabel "
    << gp_quote(text.ylabel.empty() ? fig.ylabel : text.ylabel) << "\n";
  if (fig.log_y) o << "set logscale y\n";
  if (fig.y_max > fig.y_min) o << "set yrange [" << fig.y_min << ":" << fig.y_max << "]\n";
  o << "\ndo for [w in widths] {\n"
    << "  if (w ne 'single' && w ne 'double') { print 'unknown width '.w.' (use single or "
       "double)'; continue }\n"
    << "  width_in = (w eq 'single') ? 3.5 : 7.16\n"
    << "  height_in = (w eq 'single') ? 2.6 : 3.0\n"
    << "  set terminal pdfcairo size width_in, height_in noenhanced font font_spec fontscale 0.75 "
       "linewidth 1 background rgb 'white'\n"
    << "  set output here." << gp_quote(fig.name + "_") << ".w.'.pdf'\n"
    << "  set title " << gp_quote(title);
  if (!text.subtitle.empty()) o << ".\"\\n\"." << gp_quote(text.subtitle);
  o << " font title_font\n  plot ";
  for (std::size_t k = 0; k < fig.curves.size(); ++k) {
    const auto& c = fig.curves[k];
    const int style = static_cast<int>(k % (2 * kNumColors)) + 1;
    o << (k ? ", \\\n       " : "") << "data using " << gp_quote(fig.x_column) << ":"
      << gp_quote(c.y_column);
    if (!c.low_column.empty() && !c.high_column.empty())
      o << ":" << gp_quote(c.low_column) << ":" << gp_quote(c.high_column) << " with yerrorlines";
    else
      o << " with linespoints";
    o << " ls " << style << " title " << gp_quote(c.title);
  }
  o << "\n  set output\n}\n";
  return o.str();
}

namespace {

// Runs gnuplot on each figure's script in folder; what went wrong, empty if nothing.
std::vector<std::string> render_figures(const std::vector<XyFigure>& figures,
                                        const std::filesystem::path& folder,
                                        std::vector<std::string> messages) {
  const auto command = report::gnuplot_command("");
  const auto exe = report::find_executable(command);
  if (!exe) {
    messages.push_back(std::string(report::kGnuplotMissingHint) + "; scripts are in " +
                       folder.string());
    return messages;
  }
  for (const auto& f : figures) {
    const auto run = report::run_gnuplot(*exe, folder / (f.name + ".gp"));
    if (!run.ok())
      messages.push_back("gnuplot failed on " + (folder / (f.name + ".gp")).string() + ": " +
                         run.stderr_text);
  }
  return messages;
}

}  // namespace

std::vector<std::string> write_figures(const std::vector<XyFigure>& figures,
                                       const std::filesystem::path& folder, bool render) {
  std::vector<std::string> messages;
  for (const auto& f : figures) {
    text::write_text_file_atomic((folder / (f.name + ".gp")).string(), xy_script(f, folder));
  }
  if (!render || figures.empty()) return messages;
  return render_figures(figures, folder, std::move(messages));
}

std::vector<std::string> write_paper_figures(const std::vector<XyFigure>& figures,
                                             const std::vector<XyPaperText>& text,
                                             const std::filesystem::path& folder, bool render) {
  std::vector<std::string> messages;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    const auto& f = figures[k];
    text::write_text_file_atomic(
        (folder / (f.name + ".gp")).string(),
        xy_paper_script(f, k < text.size() ? text[k] : XyPaperText{}, folder));
  }
  if (!render || figures.empty()) return messages;
  return render_figures(figures, folder, std::move(messages));
}

}  // namespace rotorftc::campaign
