#include "atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

#include "file_error.h"

namespace markerlab {

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  writeFileAtomically(path, [contents](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write) {
  namespace fs = std::filesystem;
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw FileError(path, "", "cannot write: folder " + folder.string() + " does not exist");
  // A unique name per call so that two writers of the same target never share a temp file.
  std::random_device rd;
  // Appended piece by piece: GCC 12's -Wrestrict misreads "literal" + std::string&& at -O3.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp";
  name += std::to_string(rd() & 0xFFFFFF);
  const fs::path temp = folder / name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw FileError(path, "",
                      std::string("cannot create temporary file: ") + std::strerror(errno));
    try {
      write(out);
    } catch (...) {
      out.close();
      fs::remove(temp, ec);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      fs::remove(temp, ec);
      throw FileError(path, "", "write failed (disk full?)");
    }
  }
  fs::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw FileError(path, "", "cannot rename temporary file into place: " + ec.message());
  }
}

void writeRowsAtomically(const std::filesystem::path& path, std::string head, long long rows,
                         const std::function<void(long long row, std::string& text)>& row) {
  constexpr std::size_t kPieceBytes = std::size_t{4} << 20;
  writeFileAtomically(path, [&](std::ostream& out) {
    std::string& text = head;
    const auto writeText = [&] {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    };
    for (long long r = 0; r < rows; ++r) {
      row(r, text);
      if (text.size() >= kPieceBytes) writeText();
    }
    writeText();
  });
}

std::filesystem::path outputFileIn(const std::filesystem::path& folder, std::string_view name,
                                   bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) throw FileError(folder, "", "cannot create the output folder");
  const fs::path path = folder / name;
  if (!overwrite && fs::exists(path))
    throw FileError(path, "", "exists already; choose another folder or pass --force");
  return path;
}

}  // namespace markerlab
