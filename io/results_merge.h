#pragma once
// results.json files of one study analysed in parts (`analyze --actor`, one actor per task of
// a cluster job) joined into the results of the whole study: byte for byte the results.json
// and curve.csv that one run over the whole study writes into the same folder.
#include <filesystem>
#include <string>
#include <vector>

namespace markerlab {

struct MergedResults {
  std::string study;                 // the study file the parts name, resolved
  std::vector<std::string> actors;   // the merged actors, in the study's order
  std::vector<std::string> missing;  // the study's actors that no part holds
  std::string resultsJson;           // the study named relative to the output folder
  std::string curveCsv;
};

// `parts`: results.json files, or folders holding one. Every actor's object is copied whole,
// so fields this version does not know pass through. Refuses, with a FileError naming the
// part and the field: a part whose tool, study (path, or study_sha256 where recorded) or
// parameters differ from the first part's; an actor that another part holds too, or that the
// study does not have; a part without a study file; a study-level field other than the ones
// merge knows (one computed over all actors cannot be joined from parts). `folder`: where
// the merged files are to be written (the study is named relative to it).
MergedResults mergeResults(const std::vector<std::filesystem::path>& parts,
                           const std::filesystem::path& folder);

}  // namespace markerlab
