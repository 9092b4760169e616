#include "rotorftc/io/output_dir.hpp"

#include <filesystem>
#include <fstream>

#include "rotorftc/text/error.hpp"

namespace rotorftc::io {

void prepare_output_dir(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw InputError(located(dir, 0, "exists and is not a directory"));
    if (!fs::is_empty(dir, ec) && !force)
      throw InputError(located(dir, 0,
                               "output directory exists and is not empty; choose another "
                               "--out or pass --force to overwrite the files rotorftc writes"));
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(located(dir, 0, "cannot create the directory: " + ec.message()));
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(located(path, 0, "cannot be opened for writing"));
    out << text;
    if (!out) throw InputError(located(path, 0, "write failed"));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(located(path, 0, "cannot be written: " + ec.message()));
}

}  // namespace rotorftc::io
