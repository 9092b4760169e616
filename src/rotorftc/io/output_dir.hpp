#pragma once
// Output directories: never mix a new run into an old one unless the user says --force.
#include <string>

namespace rotorftc::io {

/// Creates `dir` (and parents). If it exists and is not empty, throws InputError unless `force`;
/// with force, files are overwritten one by one as they are written (nothing else is deleted).
void prepare_output_dir(const std::string& dir, bool force);

/// Writes `text` to `path` atomically (temporary file, then rename).
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace rotorftc::io
