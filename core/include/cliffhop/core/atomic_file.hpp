#pragma once
/// \file atomic_file.hpp
/// Writing output files so that a reader never sees half of one: write to a temporary name in
/// the same directory, flush, then rename over the target (atomic on POSIX file systems).

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <system_error>

#include "cliffhop/core/error.hpp"

namespace cliffhop {

/// Write \p path through \p fill, atomically. On any failure (the directory does not exist,
/// \p fill throws, the disk is full) the temporary file is removed, \p path is untouched and
/// the error propagates; file-system failures are InputError naming \p path.
inline void writeFileAtomically(const std::filesystem::path& path,
                                const std::function<void(std::ostream&)>& fill,
                                std::ios::openmode mode = std::ios::out) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("cannot be written: directory '" + dir.string() + "' does not exist", "",
                     path.string());
  }
  std::random_device rd;
  const fs::path tmp =
      dir / ("." + path.filename().string() + ".tmp" + std::to_string(rd() % 1000000));
  try {
    {
      std::ofstream out(tmp, mode | std::ios::trunc);
      if (!out) throw InputError("cannot be written (permission denied?)", "", path.string());
      fill(out);
      out.flush();
      if (!out) throw InputError("could not be written completely (disk full?)", "", path.string());
    }
    fs::rename(tmp, path, ec);
    if (ec) throw InputError("could not be renamed into place: " + ec.message(), "", path.string());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

/// Text convenience for \ref writeFileAtomically.
inline void writeTextFileAtomically(const std::filesystem::path& path, const std::string& text) {
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace cliffhop
