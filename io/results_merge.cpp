#include "results_merge.h"

#include <algorithm>
#include <map>
#include <set>

#include "file_error.h"
#include "json_util.h"
#include "results_io.h"
#include "study_io.h"
#include "text_util.h"

namespace markerlab {

namespace fs = std::filesystem;
using json_util::Json;

namespace {

// The fields of a results.json that a merge knows how to join: all but `actors` must be the
// same in every part. A study-level field added later (computed over the actors of one run)
// would be wrong for the merged actors, so it is refused rather than copied.
const std::set<std::string> kStudyLevelFields = {"format",     "version",      "tool",
                                                 "study",      "study_sha256", "study_files_sha256",
                                                 "parameters", "actors"};

struct Part {
  fs::path file;
  Json json;            // as written: the actors are copied from here, whole
  ResultsFile results;  // as read: the curve is written from here
  fs::path study;       // canonical, for comparing
};

fs::path resultsFileOf(const fs::path& part) {
  std::error_code ec;
  return fs::is_directory(part, ec) ? part / "results.json" : part;
}

Part readPart(const fs::path& given) {
  Part p;
  p.file = resultsFileOf(given);
  p.results = readResults(p.file);  // every field checked, errors naming the file
  p.json = json_util::readJsonFile(p.file);
  for (auto it = p.json.begin(); it != p.json.end(); ++it)
    if (!kStudyLevelFields.count(it.key()))
      throw FileError(p.file, it.key(),
                      "a study-level field that merge cannot join from parts (it would hold "
                      "only this part's actors)");
  if (p.results.study.empty())
    throw FileError(p.file, "study", "is missing: merge orders the actors by their study file");
  if (p.results.study == kBuiltinDemoStudy)
    throw FileError(p.file, "study",
                    "is the built-in demo study: merge needs a study file (demo --out writes one)");
  std::error_code ec;
  p.study = fs::weakly_canonical(p.results.study, ec);
  if (ec) p.study = fs::absolute(p.results.study, ec).lexically_normal();
  return p;
}

// The part must be of the first part's study, tool and parameters.
void requireSameRun(const Part& p, const Part& first) {
  const std::string other = " in " + first.file.string();
  auto shown = [](const std::string& hash) { return hash.empty() ? "absent" : "'" + hash + "'"; };
  if (p.results.tool != first.results.tool)
    throw FileError(p.file, "tool",
                    "is '" + p.results.tool + "' but '" + first.results.tool + "'" + other +
                        ": the parts must come from the same version of the tool");
  if (p.study != first.study)
    throw FileError(p.file, "study",
                    "is " + p.study.string() + " but " + first.study.string() + other +
                        ": the parts must be of the same study");
  if (p.results.studySha256 != first.results.studySha256) {
    const bool oneAbsent = p.results.studySha256.empty() || first.results.studySha256.empty();
    throw FileError(p.file, "study_sha256",
                    "is " + shown(p.results.studySha256) + " but " +
                        shown(first.results.studySha256) + other +
                        (oneAbsent ? ": merge parts that markerlab-cli analyze wrote (it records "
                                     "the study's hash)"
                                   : ": the study file changed between the runs"));
  }
  if (p.results.studyFilesSha256 != first.results.studyFilesSha256) {
    throw FileError(p.file, "study_files_sha256",
                    "is " + shown(p.results.studyFilesSha256) + " but " +
                        shown(first.results.studyFilesSha256) + other +
                        ": a take, layout or scan the study names changed between the runs");
  }
  const Json& mine = p.json["parameters"];
  const Json& theirs = first.json["parameters"];
  if (mine == theirs) return;
  std::set<std::string> keys;
  for (auto it = mine.begin(); it != mine.end(); ++it) keys.insert(it.key());
  for (auto it = theirs.begin(); it != theirs.end(); ++it) keys.insert(it.key());
  for (const std::string& key : keys) {
    const std::string a = mine.contains(key) ? mine[key].dump() : "absent";
    const std::string b = theirs.contains(key) ? theirs[key].dump() : "absent";
    if (a != b)
      throw FileError(p.file, "parameters." + key,
                      "is " + a + " but " + b + other +
                          ": the parts must be analysed with the same parameters");
  }
  throw FileError(p.file, "parameters", "differ from those" + other + " (in their order)");
}

}  // namespace

MergedResults mergeResults(const std::vector<fs::path>& partPaths, const fs::path& folder) {
  if (partPaths.empty()) throw InputError("merge needs at least one part");
  std::vector<Part> parts;
  for (const fs::path& given : partPaths) {
    parts.push_back(readPart(given));
    if (parts.size() > 1) requireSameRun(parts.back(), parts.front());
  }
  const std::vector<std::string> studyActors = readStudyActorNames(parts.front().results.study);
  // Where each actor is: its part, and its place in that part.
  std::map<std::string, std::pair<std::size_t, std::size_t>> where;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto& actors = parts[p].results.analysis.actors;
    for (std::size_t a = 0; a < actors.size(); ++a) {
      const std::string& name = actors[a].name;
      if (std::find(studyActors.begin(), studyActors.end(), name) == studyActors.end())
        throw FileError(parts[p].file, "actors",
                        "actor '" + name + "' is not in the study " + parts[p].results.study +
                            " (its actors: " + text_util::joinNames(studyActors) + ")");
      const auto [it, added] = where.emplace(name, std::pair{p, a});
      if (!added)
        throw FileError(parts[p].file, "actors",
                        "actor '" + name + "' is also in " + parts[it->second.first].file.string() +
                            ": each actor must be in one part only");
    }
  }
  MergedResults out;
  out.study = parts.front().results.study;
  StudyAnalysis analysis;
  analysis.parameters = parts.front().results.analysis.parameters;
  Json actors = Json::array();
  for (const std::string& name : studyActors) {
    const auto it = where.find(name);
    if (it == where.end()) {
      out.missing.push_back(name);
      continue;
    }
    const auto [p, a] = it->second;
    actors.push_back(parts[p].json["actors"][a]);
    analysis.actors.push_back(parts[p].results.analysis.actors[a]);
    out.actors.push_back(name);
  }
  // The first part's study-level fields, in its order, with the study named from `folder`.
  Json merged = parts.front().json;
  merged["study"] = studyNameIn(folder, out.study);
  merged["actors"] = std::move(actors);
  out.resultsJson = merged.dump(2) + "\n";
  out.curveCsv = curveToCsv(analysis);
  return out;
}

}  // namespace markerlab
