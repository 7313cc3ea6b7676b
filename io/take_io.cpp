#include "take_io.h"

#include <string>
#include <system_error>

#include "c3d_reader.h"
#include "csv_take.h"
#include "file_error.h"

namespace markerlab {

Take readTake(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path, "", "no such file");
  std::string extension = path.extension().string();
  for (char& c : extension)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (extension == ".c3d") return readC3d(path);
  if (extension == ".csv") return readCsvTake(path);
  // TRC (Motion Analysis / OpenSim) goes here once its reader exists; add it to the message.
  throw FileError(
      path, "",
      (extension.empty() ? std::string("a take file needs an extension")
                         : "unsupported take format '" + path.extension().string() + "'") +
          " (expected .c3d or .csv)");
}

}  // namespace markerlab
