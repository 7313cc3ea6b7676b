#include "io/evaluation_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace markerlab {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json comparedJson(const ActorAnalysis& a, const ScoredLayout& s) {
  Json j;
  j["layout"] = s.layout;
  j["count"] = s.score.set.faceMarkers.size();
  Json names = Json::array();
  for (int m : s.score.set.faceMarkers) names.push_back(a.faceMarkerNames[m]);
  j["markers"] = std::move(names);
  j["mse"] = number(s.score.set.error);
  if (s.score.set.errorHeldout) j["mse_heldout"] = number(*s.score.set.errorHeldout);
  if (a.basis && s.score.set.shapeRmse.size() == a.basis->shapeNames.size()) {
    Json shapes = Json::object();
    for (std::size_t i = 0; i < s.score.set.shapeRmse.size(); ++i)
      shapes[a.basis->shapeNames[i]] = number(s.score.set.shapeRmse[i]);
    j["shape_rmse"] = std::move(shapes);
  }
  if (s.score.randomDraws > 0) {
    j["random_percentile"] = number(s.score.randomPercentile);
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
