#include "take_io.h"

#include <string>
#include <system_error>
#include <unordered_set>
#include <vector>

#include "c3d_reader.h"
#include "c3d_writer.h"
#include "csv_take.h"
#include "file_error.h"
#include "trc_take.h"

namespace markerlab {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return extension;
}

[[noreturn]] void unsupported(const std::filesystem::path& path, const std::string& what) {
  throw FileError(path, "",
                  (path.extension().empty()
                       ? std::string("a take file needs an extension")
                       : "unsupported take format '" + path.extension().string() + "'") +
                      " (expected .c3d, .trc or .csv" + what + ")");
}

}  // namespace

std::string stripSubjectPrefix(Take& take) {
  // The one "Subject:" that the prefixed labels share; unprefixed labels (unnamed
  // trajectories, e.g. c3d.org sample04's "RS", "LS") may sit beside them.
  // A lone prefixed label among plain ones is more likely a name with a colon: the prefix
  // must be on more than half of the labels.
  std::string prefix;
  std::size_t prefixed = 0;
  for (const std::string& name : take.markerNames) {
    const std::size_t colon = name.find(':');
    if (colon == std::string::npos) continue;
    ++prefixed;
    if (colon == 0 || colon + 1 == name.size()) return {};
    if (prefix.empty())
      prefix = name.substr(0, colon + 1);
    else if (name.compare(0, colon + 1, prefix) != 0)
      return {};  // two subjects: the prefix tells them apart
  }
  if (prefix.empty() || 2 * prefixed <= take.markerNames.size()) return {};
  std::vector<std::string> names = take.markerNames;
  std::unordered_set<std::string> seen;
  for (std::string& name : names) {
    if (name.starts_with(prefix)) name.erase(0, prefix.size());
    if (!seen.insert(name).second) return {};  // "Matt:RS" beside "RS": keep both as written
  }
  take.markerNames = std::move(names);
  return prefix;
}

Take readTakeWithInfo(const std::filesystem::path& path, TakeReadInfo& info) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path, "", "no such file");
  const std::string extension = lowerExtension(path);
  Take take;
  info = TakeReadInfo{};
  if (extension == ".c3d") {
    C3dInfo c3d;
    take = readC3d(path, &c3d);
    info.nonFiniteSamples = c3d.nonFiniteSamples;
    info.c3d = c3d;
  } else if (extension == ".trc") {
    take = readTrcTake(path);
  } else if (extension == ".csv") {
    take = readCsvTake(path);
  } else {
    unsupported(path, "");
  }
  info.originalNames = take.markerNames;
  info.subjectPrefix = stripSubjectPrefix(take);
  return take;
}

Take readTake(const std::filesystem::path& path) {
  TakeReadInfo info;
  return readTakeWithInfo(path, info);
}

void writeTake(const std::filesystem::path& path, const Take& take) {
  const std::string extension = lowerExtension(path);
  if (extension == ".c3d")
    writeC3d(path, take);
  else if (extension == ".trc")
    writeTrcTake(path, take);
  else if (extension == ".csv")
    writeCsvTake(path, take);
  else
    unsupported(path, " to write");
}

}  // namespace markerlab
