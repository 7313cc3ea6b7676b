#include "io/c3d/bytes.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "io/file_error.h"

namespace markerlab::c3d {

namespace fs = std::filesystem;

Bytes readWholeFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "", "no such file");
  if (fs::is_directory(path, ec)) throw FileError(path, "", "is a folder, not a C3D file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw FileError(path, "", "cannot determine the file size");
  in.seekg(0, std::ios::beg);
  Bytes bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!in) throw FileError(path, "", "read failed after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

}  // namespace markerlab::c3d
