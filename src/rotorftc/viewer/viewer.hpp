#pragma once
// The browser replay of a flight: `rotorftc view RUN_DIR` writes RUN_DIR/view.html, one
// self-contained page (three.js and the data inlined) that opens from file:// with no network.
#include <string>

#include <nlohmann/json.hpp>

namespace rotorftc::viewer {

/// Reads RUN_DIR/log.csv (columns by header name; the rotor count N from omega1_rpm..omegaN_rpm),
/// RUN_DIR/vehicle.yaml (the rotors block; when absent, N rotors on a 0.25 m circle, said so in
/// the page), RUN_DIR/metrics.json or summary.json (fault onset, detection, status) and the
/// optional RUN_DIR/events.csv, and writes the page to `out_file` (default RUN_DIR/view.html)
/// through a temporary file and a rename. Returns the path written.
/// Throws text::InputError "FILE:LINE: what was found: what was expected" on bad input.
std::string write_view(const std::string& run_dir, const std::string& out_file = "");

/// The data the page embeds (see docs/viewer.md for its format), without writing anything.
nlohmann::json flight_data(const std::string& run_dir);

/// The page itself: the template with `data` in place of its placeholder.
std::string render_page(const nlohmann::json& data);

/// The page template built from web/ (generated source: viewer_template.cpp).
const std::string& view_template();

/// Rows above this are thinned by a constant stride before embedding (a 400 s flight at 100 Hz
/// is 40000 rows and is embedded whole).
inline constexpr std::size_t kMaxEmbeddedRows = 50000;

}  // namespace rotorftc::viewer
