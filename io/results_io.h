#pragma once
// Analysis results: results.json (the stable output scripts read, formats.md) and curve.csv.
#include <filesystem>
#include <string>

#include "core/study/analysis.h"

namespace markerlab {

// What results.json names as its study when it was the built-in demo study.
inline const std::string kBuiltinDemoStudy = "builtin:demo";

// `study`: the study file the results were computed from, as it is to be written (empty: none).
std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool,
                          const std::string& study = "");
std::string curveToCsv(const StudyAnalysis& analysis);

// Writes folder/results.json and folder/curve.csv, each to a temporary file renamed into
// place. An existing results.json is an error unless `overwrite`. `study` (a path, or
// kBuiltinDemoStudy) is recorded relative to the folder, so the results can be opened again.
void writeResults(const std::filesystem::path& folder, const StudyAnalysis& analysis,
                  const std::string& tool, bool overwrite, const std::string& study = "");

// results.json read back: the parameters and, per actor, the sweep, the frequencies and the
// best set (not the basis and weights, which are recomputed from the study). Errors name the
// file and the field.
struct ResultsFile {
  std::string tool;
  std::string study;  // resolved against the file's folder; kBuiltinDemoStudy; empty if none
  StudyAnalysis analysis;
};
ResultsFile readResults(const std::filesystem::path& path);

// The saved results joined to the study they came from: each actor is prepared again
// (stabilisation, basis, the complete set's weights) so that views can show and animate it,
// and must have the same markers as in the file. Throws FileError naming resultsPath.
StudyAnalysis resultsForStudy(const ResultsFile& results, const std::filesystem::path& resultsPath,
                              const Study& study, const Progress* progress = nullptr);

}  // namespace markerlab
