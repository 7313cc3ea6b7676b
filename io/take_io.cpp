#include "take_io.h"

#include <string>
#include <system_error>
#include <unordered_set>
#include <vector>

#include "c3d_writer.h"
#include "csv_take.h"
#include "file_error.h"
#include "file_kind.h"
#include "take_reader.h"
#include "text_util.h"
#include "trc_take.h"

namespace markerlab {
namespace {

// "unsupported take format '.bvh'", or `withoutExtension` for a name without one.
std::string extensionFault(const std::filesystem::path& path, const std::string& withoutExtension) {
  return path.extension().empty() ? withoutExtension
                                  : "unsupported take format '" + path.extension().string() + "'";
}

[[noreturn]] void unsupported(const std::filesystem::path& path, const std::string& what) {
  throw FileError(path, "",
                  extensionFault(path, "a take file needs an extension") +
                      " (expected .c3d, .trc or .csv" + what + ")");
}

// By content; else by extension, so that a damaged take gets its reader's exact message.
const TakeReader& chooseReader(const std::filesystem::path& path, TakeReadInfo& info) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path, "", "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw FileError(path, "", "is a folder, not a take file");
  const std::string first = firstBytes(path);
  const TakeReader* byExtension = takeReaderByExtension(path);
  if (const TakeReader* byContent = takeReaderByContent(path, first)) {
    if (byExtension && byExtension != byContent)
      info.warnings.push_back(path.string() + ": read as " + std::string(byContent->name) +
                              " by its content, although its extension says " +
                              std::string(byExtension->name));
    return *byContent;
  }
  if (byExtension) return *byExtension;
  throw FileError(path, "",
                  extensionFault(path, "a take file without an extension") +
                      ", and the content is " + describeFile(path) +
                      ", not a take (expected a C3D, TRC or CSV take, by content or by the "
                      "extension .c3d, .trc or .csv)");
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
  info = TakeReadInfo{};
  const TakeReader& reader = chooseReader(path, info);
  Take take = reader.read(path, info);
  info.format = reader.name;
  info.originalNames = take.markerNames;
  info.subjectPrefix = stripSubjectPrefix(take);
  return take;
}

Take readTake(const std::filesystem::path& path) {
  TakeReadInfo info;
  return readTakeWithInfo(path, info);
}

void writeTake(const std::filesystem::path& path, const Take& take) {
  const std::string extension = text_util::lowerExtension(path);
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
