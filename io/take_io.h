#pragma once
// One entry point for reading and writing a take, whatever its format: the CLI and the GUI open
// takes by path and should not need to know the formats.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "c3d_reader.h"
#include "core/capture/take.h"

namespace markerlab {

struct TakeReadInfo {
  // "Matt:" when the file's prefixed labels all carry that one subject prefix (Vicon writes
  // "Subject:Marker") and they are more than half of the labels; the take's names are then
  // without it. Empty otherwise: no prefix, several subjects, few prefixed labels, or a name
  // that would then appear twice.
  std::string subjectPrefix;
  std::vector<std::string> originalNames;  // the labels as the file has them
  // C3D float storage: samples marked valid whose coordinates are NaN or infinite (read as
  // gaps).
  long nonFiniteSamples = 0;
  std::optional<C3dInfo> c3d;  // what the C3D reader reported, for a C3D file
  std::string format;          // the reader that read it: "C3D", "TRC" or "CSV"
  // What the file got wrong but could still be read despite (a C3D header contradicting its
  // parameters, a take whose content is not what its extension says), each naming the file:
  // for the user to see, never silently dropped by a caller that shows messages.
  std::vector<std::string> warnings;
};

// C3D (readC3d), TRC (readTrcTake) or CSV (readCsvTake, 100 Hz unless the file says
// otherwise), chosen by the file's content (take_reader.h), else by its extension (.c3d,
// .trc, .csv, any case): a TRC file named .txt reads. A subject prefix common to every label
// is removed (see TakeReadInfo), so that layouts name markers without it. Throws FileError for
// a missing file, or one that is none of the three by content or extension (saying what it
// looks like).
Take readTake(const std::filesystem::path& path);
Take readTakeWithInfo(const std::filesystem::path& path, TakeReadInfo& info);

// Removes the subject prefix ("Name:") of the marker names when all prefixed names share it,
// they are more than half of the names and no name would then appear twice; returns it
// (empty when nothing was removed).
std::string stripSubjectPrefix(Take& take);

// By extension: .c3d (writeC3d), .trc (writeTrcTake), .csv (writeCsvTake); atomic. Throws
// FileError for another extension.
void writeTake(const std::filesystem::path& path, const Take& take);

}  // namespace markerlab
