#pragma once
// Analysis results: results.json (the stable output scripts read, formats.md) and curve.csv.
#include <filesystem>
#include <string>

#include "core/analysis.h"

namespace markerlab {

std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool);
std::string curveToCsv(const StudyAnalysis& analysis);

// Writes folder/results.json and folder/curve.csv, each to a temporary file renamed into
// place. An existing results.json is an error unless `overwrite`.
void writeResults(const std::filesystem::path& folder, const StudyAnalysis& analysis,
                  const std::string& tool, bool overwrite);

}  // namespace markerlab
