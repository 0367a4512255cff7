#pragma once
// Whole-file reads for the terrain readers (private to terrain/src).

#include <filesystem>
#include <fstream>
#include <string>

#include "cliffhop/core/error.hpp"

namespace cliffhop::terrain::detail {

/// The bytes of \p path; InputError "\p what: no such file" when it cannot be opened.
inline std::string readWholeFile(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("is a directory, not " + what, "", path.string());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("no such " + what + " (or it cannot be read)", "", path.string());
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError("could not be read", "", path.string());
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(bytes.data(), size)) {
    throw InputError("could not be read", "", path.string());
  }
  return bytes;
}

}  // namespace cliffhop::terrain::detail
