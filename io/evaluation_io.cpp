#include "io/evaluation_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/selection_json.h"

namespace markerlab {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json comparedJson(const ActorAnalysis& a, const ScoredLayout& s) {
  Json j;
  j["layout"] = s.layout;
  const Json set = detail::selectedSetJson(a, s.score.set);
  for (auto it = set.begin(); it != set.end(); ++it) j[it.key()] = it.value();
  if (s.score.randomDraws > 0) {
    j["random_percentile"] = detail::jsonNumber(s.score.randomPercentile);
    j["random_draws"] = s.score.randomDraws;
    j["random_frame_stride"] = s.score.randomFrameStride;
  }
  return j;
}

}  // namespace

std::string evaluationToJson(const std::vector<ActorEvaluation>& actors, const std::string& tool,
                             const std::string& study) {
  Json j;
  j["format"] = "markerlab-evaluation";
  j["version"] = 1;
  j["tool"] = tool;
  if (!study.empty()) j["study"] = study;
  j["actors"] = Json::array();
  for (const ActorEvaluation& e : actors) {
    Json a;
    a["name"] = e.actor->name;
    a["compared"] = Json::array();
    for (const ScoredLayout& s : e.compared) a["compared"].push_back(comparedJson(*e.actor, s));
    j["actors"].push_back(std::move(a));
  }
  return j.dump(2) + "\n";
}

void writeEvaluation(const fs::path& folder, const std::vector<ActorEvaluation>& actors,
                     const std::string& tool, const std::string& study, bool overwrite) {
  writeFileAtomically(outputFileIn(folder, "evaluation.json", overwrite),
                      evaluationToJson(actors, tool, study));
}

}  // namespace markerlab
