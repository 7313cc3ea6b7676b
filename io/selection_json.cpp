#include "io/selection_json.h"

#include <cmath>

namespace markerlab::detail {

using Json = nlohmann::ordered_json;

Json jsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json selectedSetJson(const ActorAnalysis& a, const SelectedSet& s) {
  const bool weights = a.metric == ErrorMetric::WeightMse;
  Json j;
  j["count"] = s.faceMarkers.size();
  if (s.k > 0) j["k"] = s.k;
  Json names = Json::array();
  for (int m : s.faceMarkers) names.push_back(a.faceMarkerNames[m]);
  j["markers"] = std::move(names);
  j[weights ? "mse" : "error"] = jsonNumber(s.error);
  if (s.errorHeldout) j[weights ? "mse_heldout" : "error_heldout"] = jsonNumber(*s.errorHeldout);
  if (weights && a.basis && s.shapeRmse.size() == a.basis->shapeNames.size()) {
    Json shapes = Json::object();
    for (std::size_t i = 0; i < s.shapeRmse.size(); ++i)
      shapes[a.basis->shapeNames[i]] = jsonNumber(s.shapeRmse[i]);
    j["shape_rmse"] = std::move(shapes);
  }
  return j;
}

}  // namespace markerlab::detail
