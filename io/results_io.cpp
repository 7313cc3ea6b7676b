#include "results_io.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "file_error.h"

namespace markerlab {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// JSON has no NaN: a value that does not exist is null.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string shortest(double v) {
  if (!std::isfinite(v)) return "";
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, end);
}

Json takeJson(const TakeSummary& t, const std::vector<std::string>& layoutNames) {
  Json j;
  j["source"] = t.source;
  j["frames"] = t.frames;
  j["rate_hz"] = number(t.rateHz);
  j["frames_skipped"] = t.framesSkipped;
  j["head_residual_rms_mm"] = number(t.headResidualRmsMm);
  j["head_residual_max_mm"] = number(t.headResidualMaxMm);
  if (t.truthRmse) j["truth_rmse"] = number(*t.truthRmse);
  Json gaps = Json::object();
  for (std::size_t m = 0; m < t.gaps.size() && m < layoutNames.size(); ++m)
    if (t.gaps[m].invalidFrames > 0)
      gaps[layoutNames[m]] = {{"invalid_frames", t.gaps[m].invalidFrames},
                              {"runs", t.gaps[m].runs},
                              {"longest_run", t.gaps[m].longestRun}};
  j["gaps"] = std::move(gaps);
  j["ignored_markers"] = t.ignoredMarkers;
  return j;
}

}  // namespace

std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool) {
  const AnalysisParameters& p = analysis.parameters;
  Json j;
  j["format"] = "markerlab-results";
  j["version"] = 1;
  j["tool"] = tool;
  Json& par = j["parameters"];
  par["restarts"] = p.pfa.restarts;
  par["variance"] = p.variance;
  par["seed"] = p.pfa.seed;
  par["solver"] = toString(p.solver);
  par["k_min"] = p.pfa.kMin;
  par["k_max"] = p.pfa.kMax;  // 0: up to the number of face features
  par["max_gap"] = p.maxGapFrames;
  par["basis_window"] = p.basisWindow.fixed ? Json(p.basisWindow.fixedHalfWidth) : Json("hold");
  par["hold_tolerance_mm"] = p.basisWindow.holdToleranceMm;
  par["absolute_rows"] = p.pfa.absoluteRows;
  par["best_rule"] = toString(p.bestRule.kind);
  if (p.bestRule.kind == BestSetRuleKind::Threshold)
    par["best_threshold"] = p.bestRule.threshold;
  else
    par["knee_error_weight"] = p.bestRule.errorWeight;
  j["actors"] = Json::array();
  for (const ActorAnalysis& a : analysis.actors) {
    Json o;
    o["name"] = a.name;
    o["face_markers"] = a.faceMarkerNames.size();
    o["head_markers"] = a.headMarkerNames.size();
    o["metric"] = a.metric == ErrorMetric::WeightMse ? "weight_mse" : "reconstruction_mm";
    o["frames_used"] = a.framesUsed;
    o["frames_incomplete"] = a.framesIncomplete;
    o["samples_filled"] = a.samplesFilled;
    o["q"] = a.q;
    o["explained_variance"] = number(a.explainedVariance);
    if (a.truthRmse) o["truth_rmse"] = number(*a.truthRmse);
    // Gap reports need layout names: face and head names in layout order are rebuilt here.
    std::vector<std::string> layoutNames(a.faceMarkerNames.size() + a.headMarkerNames.size());
    {
      std::vector<bool> isFace(layoutNames.size(), false);
      for (std::size_t i = 0; i < a.faceMarkerLayoutIndex.size(); ++i) {
        layoutNames[a.faceMarkerLayoutIndex[i]] = a.faceMarkerNames[i];
        isFace[a.faceMarkerLayoutIndex[i]] = true;
      }
      std::size_t h = 0;
      for (std::size_t i = 0; i < layoutNames.size(); ++i)
        if (!isFace[i] && h < a.headMarkerNames.size()) layoutNames[i] = a.headMarkerNames[h++];
    }
    o["takes"] = Json::array();
    for (const auto& t : a.takes) o["takes"].push_back(takeJson(t, layoutNames));
    if (a.basisTake) o["basis_take"] = takeJson(*a.basisTake, layoutNames);
    if (a.basis) {
      // Which frames each basis shape was averaged over: lets a researcher check the holds.
      Json holds = Json::object();
      holds["neutral"] = {a.basis->neutralHold.first, a.basis->neutralHold.last};
      for (std::size_t s = 0; s < a.basis->shapeNames.size(); ++s)
        holds[a.basis->shapeNames[s]] = {a.basis->shapeHolds[s].first, a.basis->shapeHolds[s].last};
      o["basis_holds"] = std::move(holds);
    }
    o["sweep_complete"] = a.sweepComplete;
    o["sweep"] = Json::array();
    for (const SweepPoint& s : a.sweep) {
      Json e;
      e["k"] = s.k;
      Json names = Json::array();
      for (int m : s.faceMarkers) names.push_back(a.faceMarkerNames[m]);
      e["markers"] = std::move(names);
      // A plain capture has no weights: its error is a distance, under its own name.
      if (a.metric == ErrorMetric::WeightMse) e["mse"] = number(s.error);
      else e["reconstruction_mm"] = number(s.error);
      Json freq = Json::object();
      for (std::size_t m = 0; m < s.frequency.size(); ++m)
        freq[a.faceMarkerNames[m]] = s.frequency[m];
      e["frequencies"] = std::move(freq);
      e["stable_restart"] = s.stableRestart;
      if (s.kMeansNotConverged) e["kmeans_not_converged"] = s.kMeansNotConverged;
      o["sweep"].push_back(std::move(e));
    }
    if (a.best >= 0) {
      const SweepPoint& b = a.sweep[a.best];
      Json best;
      best["k"] = b.k;
      Json names = Json::array();
      for (int m : b.faceMarkers) names.push_back(a.faceMarkerNames[m]);
      best["markers"] = std::move(names);
      if (a.metric == ErrorMetric::WeightMse) best["mse"] = number(b.error);
      else best["reconstruction_mm"] = number(b.error);
      best["rule"] = a.bestRule;
      if (!a.bestThresholdMet) best["threshold_met"] = false;
      o["best"] = std::move(best);
    }
    j["actors"].push_back(std::move(o));
  }
  return j.dump(2) + "\n";
}

std::string curveToCsv(const StudyAnalysis& analysis) {
  // formats.md's columns, then the plain-capture metric; the one that does not apply is empty.
  std::string out = "actor,k,markers,mse,reconstruction_mm\n";
  for (const ActorAnalysis& a : analysis.actors)
    for (const SweepPoint& s : a.sweep) {
      const std::string error = shortest(s.error);
      const bool weights = a.metric == ErrorMetric::WeightMse;
      out += a.name + "," + std::to_string(s.k) + "," + std::to_string(s.faceMarkers.size()) + "," +
             (weights ? error : "") + "," + (weights ? "" : error) + "\n";
    }
  return out;
}

void writeResults(const fs::path& folder, const StudyAnalysis& analysis, const std::string& tool,
                  bool overwrite) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) throw FileError(folder, "", "cannot create the output folder");
  const fs::path results = folder / "results.json";
  if (!overwrite && fs::exists(results))
    throw FileError(results, "", "exists already; choose another folder or pass --force");
  // Everything is serialised before anything is written, so a fault leaves no partial pair.
  const std::string json = resultsToJson(analysis, tool);
  const std::string csv = curveToCsv(analysis);
  writeFileAtomically(folder / "curve.csv", csv);
  writeFileAtomically(results, json);
}

}  // namespace markerlab
