// Crash-safe output files: every file swarmsim writes goes to PATH.tmp, is flushed to disk and
// renamed over PATH, so a reader sees the old file or the whole new one, never half of one.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace swarmsim::engine {

// A file that could not be written (full disk, file-size limit, permissions): not bad input, so
// the command line exits 1, not 2.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The temporary name a file is written under before it is renamed into place.
std::string temporary_path(const std::string& path);

// Writes `content` to temporary_path(path), fsyncs it, renames it over `path` and fsyncs the
// folder. On failure the temporary file is removed, `path` is untouched and WriteError names it.
void write_file_atomic(const std::string& path, std::string_view content);

// For files written by a library (HDF5): fsyncs the finished `tmp`, renames it over `path` and
// fsyncs the folder; WriteError (and `tmp` removed) when any step fails.
void commit_file(const std::string& tmp, const std::string& path);

}  // namespace swarmsim::engine
