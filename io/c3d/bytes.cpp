#include "io/c3d/bytes.h"

#include <string>

#include "io/file_error.h"
#include "io/text_util.h"

namespace markerlab::c3d {

namespace fs = std::filesystem;

FileReader::FileReader(const fs::path& path)
    : path_(path), in_(text_util::openForReading(path, "C3D")) {
  in_.seekg(0, std::ios::end);
  const std::streamoff size = in_.tellg();
  if (size < 0) throw FileError(path, "", "cannot determine the file size");
  size_ = static_cast<std::size_t>(size);
}

void FileReader::read(std::size_t offset, std::size_t count, Bytes& out, const std::string& where) {
  out.resize(count);
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset), std::ios::beg);
  in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(count));
  if (!in_)
    throw FileError(path_, where,
                    "read failed after " + std::to_string(in_.gcount()) + " of " +
                        std::to_string(count) + " bytes from byte " + std::to_string(offset) +
                        " (the file is " + std::to_string(size_) +
                        " bytes when opened: changed while it was read?)");
}

}  // namespace markerlab::c3d
