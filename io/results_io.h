#pragma once
// Analysis results: results.json (the stable output scripts read, formats.md) and curve.csv.
#include <filesystem>
#include <string>

#include "core/study/analysis.h"

namespace markerlab {

// What results.json names as its study when it was the built-in demo study.
inline const std::string kBuiltinDemoStudy = "builtin:demo";

// `study`: the study file the results were computed from, as it is to be written (empty: none);
// `studySha256`: the hash of its bytes as they were read (io/sha256; empty: none), written as
// `study_sha256` so that `merge` can tell parts of the same study from parts of an edited one;
// `studyFilesSha256`: the hash of the files it names (studyFilesSha256; empty: none), written
// as `study_files_sha256`, so that parts run on changed takes, layouts or scans are told apart.
std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool,
                          const std::string& study = "", const std::string& studySha256 = "",
                          const std::string& studyFilesSha256 = "");
// curve.csv: every number with the digits that read back to its bits (scripts compare runs).
std::string curveToCsv(const StudyAnalysis& analysis);
// The same table for a spreadsheet: numbers with at most 6 significant digits (csvNumber).
std::string curveToCsvToRead(const StudyAnalysis& analysis);

// Writes folder/results.json and folder/curve.csv, each to a temporary file renamed into
// place. An existing results.json is an error unless `overwrite`. `study` (a path, or
// kBuiltinDemoStudy) is recorded relative to the folder, so the results can be opened again.
void writeResults(const std::filesystem::path& folder, const StudyAnalysis& analysis,
                  const std::string& tool, bool overwrite, const std::string& study = "",
                  const std::string& studySha256 = "", const std::string& studyFilesSha256 = "");

// `study` (a path, or kBuiltinDemoStudy) as results.json in `folder` names it: relative to the
// folder where it can be, so that a folder holding both can be moved or shared as a whole.
std::string studyNameIn(const std::filesystem::path& folder, const std::string& study);

// Writes folder/curve.csv, then folder/results.json, each to a temporary file renamed into
// place (results.json last: where it is, its curve is whole). An existing results.json is an
// error unless `overwrite`.
void writeResultsFiles(const std::filesystem::path& folder, const std::string& resultsJson,
                       const std::string& curveCsv, bool overwrite);

// results.json read back: the parameters and, per actor, the sweep, the frequencies and the
// best set (not the basis and weights, which are recomputed from the study). Errors name the
// file and the field.
struct ResultsFile {
  std::string tool;
  std::string study;  // resolved against the file's folder; kBuiltinDemoStudy; empty if none
  std::string studySha256;  // of the study file's bytes when analysed; empty if not recorded
  std::string studyFilesSha256;  // of the files the study names; empty if not recorded
  StudyAnalysis analysis;
};
ResultsFile readResults(const std::filesystem::path& path);

// The saved results joined to the study they came from: each actor is prepared again
// (stabilisation, basis, the complete set's weights) so that views can show and animate it,
// and must have the same markers as in the file. Throws FileError naming resultsPath.
StudyAnalysis resultsForStudy(const ResultsFile& results, const std::filesystem::path& resultsPath,
                              const Study& study, const Progress* progress = nullptr);

}  // namespace markerlab
