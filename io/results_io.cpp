#include "results_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "core/study/consensus.h"
#include "csv_writer.h"
#include "core/util/error.h"
#include "file_error.h"
#include "file_kind.h"
#include "json_util.h"
#include "selection_json.h"

namespace markerlab {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json number(double v) { return detail::jsonNumber(v); }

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

// What a sweep entry and the best set share: k, the face markers by name, and the error.
Json setJson(const ActorAnalysis& a, const SweepPoint& s) {
  Json j;
  j["k"] = s.k;
  Json names = Json::array();
  for (int m : s.faceMarkers) names.push_back(a.faceMarkerNames[m]);
  j["markers"] = std::move(names);
  // A plain capture has no weights: its error is a distance, under its own name.
  j[a.metric == ErrorMetric::WeightMse ? "mse" : "reconstruction_mm"] = number(s.error);
  return j;
}

Json selectedJson(const ActorAnalysis& a, const SelectedSet& s) {
  return detail::selectedSetJson(a, s);
}

Json selectionsJson(const ActorAnalysis& a) {
  const bool weights = a.metric == ErrorMetric::WeightMse;
  Json j = Json::object();
  for (const auto& [selector, sets] : a.selections) {
    Json list = Json::array();
    for (const SelectedSet& s : sets) list.push_back(selectedJson(a, s));
    j[selector] = std::move(list);
  }
  if (!a.randomBand.empty()) {
    Json list = Json::array();
    const std::string e = weights ? "mse" : "error";
    for (const RandomBandPoint& p : a.randomBand)
      list.push_back({{"count", p.count},
                      {"draws", p.draws},
                      {e + "_median", number(p.median)},
                      {e + "_p10", number(p.p10)},
                      {e + "_p90", number(p.p90)}});
    j["random"] = std::move(list);
    // The band is estimated on a subsample of the frames; say which.
    j["random_frame_stride"] = a.randomFrameStride;
  }
  if (a.selection("greedy")) j["greedy_screen_frame_stride"] = a.screenFrameStride;
  if (a.folds >= 2) j["folds"] = a.folds;
  return j;
}

Json recommendationJson(const ActorAnalysis& a, const Recommendation& r) {
  Json j;
  j["selector"] = r.selector;
  Json set = selectedJson(a, r.set);
  for (auto it = set.begin(); it != set.end(); ++it)
    if (it.key() != "shape_rmse") j[it.key()] = it.value();
  j["rule"] = r.rule;
  if (r.rule == "rmse" || r.rule == "threshold") j["threshold"] = r.threshold;
  if (!r.thresholdMet) j["threshold_met"] = false;
  if (r.set.shapeRmse.size()) j["shape_rmse"] = set["shape_rmse"];
  return j;
}

// The study-level view of the consensus selector: per count the one set, and every actor's
// error with it (each actor's own sets carry the same numbers under "consensus").
Json consensusJson(const StudyAnalysis& analysis) {
  if (analysis.actors.empty()) return nullptr;
  const std::vector<SelectedSet>* first = analysis.actors.front().selection("consensus");
  if (!first) return nullptr;
  Json byCount = Json::array();
  for (std::size_t c = 0; c < first->size(); ++c) {
    Json e;
    e["count"] = (*first)[c].faceMarkers.size();
    Json names = Json::array();
    for (int m : (*first)[c].faceMarkers)
      names.push_back(analysis.actors.front().faceMarkerNames[m]);
    e["markers"] = std::move(names);
    Json mse = Json::object(), heldOut = Json::object();
    for (const ActorAnalysis& a : analysis.actors) {
      const std::vector<SelectedSet>* sets = a.selection("consensus");
      if (!sets || c >= sets->size()) continue;
      mse[a.name] = number((*sets)[c].error);
      if ((*sets)[c].errorHeldout) heldOut[a.name] = number(*(*sets)[c].errorHeldout);
    }
    e["mse"] = std::move(mse);
    if (!heldOut.empty()) e["mse_heldout"] = std::move(heldOut);
    byCount.push_back(std::move(e));
  }
  Json j;
  j["markers_by_count"] = std::move(byCount);
  bool met = true;
  if (const std::optional<int> best = consensusBest(analysis, analysis.parameters, &met)) {
    j["best"] = {{"count", (*first)[*best].faceMarkers.size()},
                 {"rule", toString(analysis.parameters.bestRule.kind)}};
    if (!met) j["best"]["threshold_met"] = false;
  }
  return j;
}

}  // namespace

std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool,
                          const std::string& study, const std::string& studySha256,
                          const std::string& studyFilesSha256) {
  const AnalysisParameters& p = analysis.parameters;
  Json j;
  j["format"] = "markerlab-results";
  j["version"] = 1;
  j["tool"] = tool;
  if (!study.empty()) j["study"] = study;
  if (!studySha256.empty()) j["study_sha256"] = studySha256;
  if (!studyFilesSha256.empty()) j["study_files_sha256"] = studyFilesSha256;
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
  if (!p.pfa.stopWhenComplete) par["stop_when_complete"] = false;
  par["best_rule"] = toString(p.bestRule.kind);
  if (p.bestRule.kind == BestSetRuleKind::Threshold)
    par["best_threshold"] = p.bestRule.threshold;
  else if (p.bestRule.kind == BestSetRuleKind::Rmse)
    par["best_rmse"] = p.bestRule.rmse;
  else
    par["knee_error_weight"] = p.bestRule.errorWeight;
  Json selectors = Json::array({"pfa"});
  if (p.greedy) selectors.push_back("greedy");
  if (p.randomDraws > 0) selectors.push_back("random");
  if (p.consensus) selectors.push_back("consensus");
  par["selectors"] = std::move(selectors);
  par["random_draws"] = p.randomDraws;
  par["screen_frames"] = p.screenFrames;
  par["random_frames"] = p.randomFrames;
  par["folds"] = p.folds;
  j["actors"] = Json::array();
  for (const ActorAnalysis& a : analysis.actors) {
    Json o;
    o["name"] = a.name;
    o["face_markers"] = a.faceMarkerNames.size();
    o["head_markers"] = a.headMarkerNames.size();
    o["face_marker_names"] = a.faceMarkerNames;
    o["head_marker_names"] = a.headMarkerNames;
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
      Json e = setJson(a, s);
      Json freq = Json::object();
      for (std::size_t m = 0; m < s.frequency.size(); ++m)
        freq[a.faceMarkerNames[m]] = s.frequency[m];
      e["frequencies"] = std::move(freq);
      e["stable_restart"] = s.stableRestart;
      if (s.kMeansNotConverged) e["kmeans_not_converged"] = s.kMeansNotConverged;
      o["sweep"].push_back(std::move(e));
    }
    if (!a.selections.empty()) o["selections"] = selectionsJson(a);
    if (!a.compared.empty()) {
      Json compared = Json::array();
      for (const ComparedLayout& c : a.compared) {
        Json e;
        e["layout"] = c.source;
        const Json set = selectedJson(a, c.set);
        for (auto it = set.begin(); it != set.end(); ++it) e[it.key()] = it.value();
        if (c.randomDraws > 0) {
          e["random_percentile"] = number(c.randomPercentile);
          e["random_draws"] = c.randomDraws;
        }
        compared.push_back(std::move(e));
      }
      o["compared"] = std::move(compared);
    }
    // PFA's own best is "best" until a recommendation over all selectors takes that name.
    if (a.recommended) o["best"] = recommendationJson(a, *a.recommended);
    if (a.best >= 0) {
      Json best = setJson(a, a.sweep[a.best]);
      best["rule"] = a.bestRule;
      if (!a.bestThresholdMet) best["threshold_met"] = false;
      o[a.recommended ? "pfa_best" : "best"] = std::move(best);
    }
    j["actors"].push_back(std::move(o));
  }
  if (const Json c = consensusJson(analysis); !c.is_null()) j["consensus"] = c;
  return j.dump(2) + "\n";
}

namespace {

std::string curveTable(const StudyAnalysis& analysis,
                       const std::function<std::string(double)>& format) {
  // formats.md's columns, then the plain-capture metric; the one that does not apply is empty.
  // Then the selector of the row and its held-out error (formats.md, "Selections").
  std::string out = "actor,k,markers,mse,reconstruction_mm,selector,mse_heldout\n";
  for (const ActorAnalysis& a : analysis.actors) {
    const bool weights = a.metric == ErrorMetric::WeightMse;
    auto row = [&](const std::string& k, std::size_t markers, double error,
                   const std::string& selector, std::optional<double> heldOut) {
      const std::string e = format(error);
      out += csvField(a.name) + "," + k + "," + std::to_string(markers) + "," + (weights ? e : "") + "," +
             (weights ? "" : e) + "," + selector + "," + (heldOut ? format(*heldOut) : "") +
             "\n";
    };
    const std::vector<SelectedSet>* pfa = a.selection("pfa");
    for (const SweepPoint& s : a.sweep) {
      std::optional<double> heldOut;
      if (pfa)
        for (const SelectedSet& p : *pfa)
          if (p.k == s.k) heldOut = p.errorHeldout;
      row(std::to_string(s.k), s.faceMarkers.size(), s.error, "pfa", heldOut);
    }
    for (const auto& [selector, sets] : a.selections)
      if (selector != "pfa")
        for (const SelectedSet& s : sets)
          row("", s.faceMarkers.size(), s.error, selector, s.errorHeldout);
    for (const RandomBandPoint& p : a.randomBand) {
      const std::size_t n = static_cast<std::size_t>(p.count);
      row("", n, p.median, "random_median", std::nullopt);
      row("", n, p.p10, "random_p10", std::nullopt);
      row("", n, p.p90, "random_p90", std::nullopt);
    }
    // A compared layout's row names its file after the colon (quoted where it needs it).
    for (const ComparedLayout& c : a.compared)
      row("", c.set.faceMarkers.size(), c.set.error, csvField("compared:" + c.source),
          c.set.errorHeldout);
  }
  return out;
}

}  // namespace

std::string curveToCsv(const StudyAnalysis& analysis) { return curveTable(analysis, shortest); }

std::string curveToCsvToRead(const StudyAnalysis& analysis) {
  // An error that does not exist stays an empty field, as in curve.csv.
  return curveTable(analysis, [](double v) { return std::isfinite(v) ? csvNumber(v) : ""; });
}

std::string studyNameIn(const fs::path& folder, const std::string& study) {
  if (study.empty() || study == kBuiltinDemoStudy) return study;
  std::error_code ec;
  const fs::path absolute = fs::absolute(study, ec).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(folder, ec).lexically_normal());
  return relative.empty() ? absolute.string() : relative.generic_string();
}

void writeResultsFiles(const fs::path& folder, const std::string& resultsJson,
                       const std::string& curveCsv, bool overwrite) {
  const fs::path results = outputFileIn(folder, "results.json", overwrite);
  writeFileAtomically(folder / "curve.csv", curveCsv);
  writeFileAtomically(results, resultsJson);
}

void writeResults(const fs::path& folder, const StudyAnalysis& analysis, const std::string& tool,
                  bool overwrite, const std::string& study, const std::string& studySha256,
                  const std::string& studyFilesSha256) {
  // Everything is serialised before anything is written, so a fault leaves no partial pair.
  const std::string json =
      resultsToJson(analysis, tool, studyNameIn(folder, study), studySha256, studyFilesSha256);
  writeResultsFiles(folder, json, curveToCsv(analysis), overwrite);
}

namespace {

double numberOrNull(const Json& object, const std::string& key, const fs::path& path,
                    const std::string& place) {
  const Json& j = json_util::field(object, key, path, place);
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j.is_number())
    throw FileError(path, place + "." + key,
                    "expected a number or null, found " + json_util::describeType(j));
  return j.get<double>();
}

std::vector<std::string> nameList(const Json& j, const fs::path& path, const std::string& place) {
  if (!j.is_array()) throw FileError(path, place, "expected an array of marker names");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string())
      throw FileError(path, place + "[" + std::to_string(i) + "]",
                      "expected a marker name, found " + json_util::describeType(j[i]));
    names.push_back(j[i].get<std::string>());
  }
  return names;
}

AnalysisParameters readParameters(const Json& j, const fs::path& path) {
  const std::string place = "parameters";
  const Json& par = json_util::field(j, "parameters", path, "");
  AnalysisParameters p;
  auto integer = [&](const std::string& key, long long min, long long max) {
    const long long v = json_util::integerField(par, key, path, place);
    if (v < min || v > max)
      throw FileError(
          path, place + "." + key,
          std::to_string(v) + " is outside " + std::to_string(min) + ".." + std::to_string(max));
    return v;
  };
  p.pfa.restarts = static_cast<int>(integer("restarts", 1, 100000000));
  p.variance = numberOrNull(par, "variance", path, place);
  if (!(p.variance > 0.0 && p.variance <= 1.0))
    throw FileError(path, place + ".variance", "expected a fraction in (0, 1]");
  p.pfa.seed =
      static_cast<std::uint64_t>(integer("seed", 0, std::numeric_limits<long long>::max()));
  try {
    p.solver = parseSolverMode(json_util::stringField(par, "solver", path, place));
    p.bestRule.kind = parseBestSetRule(json_util::stringField(par, "best_rule", path, place));
  } catch (const FileError&) {
    throw;
  } catch (const InputError& e) {
    throw FileError(path, place, e.what());
  }
  p.pfa.kMin = static_cast<int>(integer("k_min", 1, 10000000));
  p.pfa.kMax = static_cast<int>(integer("k_max", 0, 10000000));
  if (par.contains("max_gap")) p.maxGapFrames = static_cast<int>(integer("max_gap", 0, 100000000));
  if (par.contains("basis_window")) {
    const Json& w = par["basis_window"];
    if (w.is_string() && w.get<std::string>() == "hold") {
      p.basisWindow.fixed = false;
    } else if (w.is_number_integer() && w.get<long long>() >= 0) {
      p.basisWindow.fixed = true;
      p.basisWindow.fixedHalfWidth = static_cast<int>(w.get<long long>());
    } else {
      throw FileError(
          path, place + ".basis_window",
          "expected \"hold\" or a half width in frames, found " + json_util::describeType(w));
    }
  }
  if (par.contains("hold_tolerance_mm"))
    p.basisWindow.holdToleranceMm = numberOrNull(par, "hold_tolerance_mm", path, place);
  if (par.contains("absolute_rows")) {
    if (!par["absolute_rows"].is_boolean())
      throw FileError(path, place + ".absolute_rows", "expected true or false");
    p.pfa.absoluteRows = par["absolute_rows"].get<bool>();
  }
  if (par.contains("stop_when_complete"))
    p.pfa.stopWhenComplete =
        par["stop_when_complete"].is_boolean() && par["stop_when_complete"].get<bool>();
  if (par.contains("best_threshold"))
    p.bestRule.threshold = numberOrNull(par, "best_threshold", path, place);
  if (par.contains("knee_error_weight"))
    p.bestRule.errorWeight = numberOrNull(par, "knee_error_weight", path, place);
  if (par.contains("best_rmse")) p.bestRule.rmse = numberOrNull(par, "best_rmse", path, place);
  if (par.contains("selectors")) {
    const std::vector<std::string> selectors =
        nameList(par["selectors"], path, place + ".selectors");
    p.greedy = std::find(selectors.begin(), selectors.end(), "greedy") != selectors.end();
    if (std::find(selectors.begin(), selectors.end(), "random") == selectors.end())
      p.randomDraws = 0;
    p.consensus = std::find(selectors.begin(), selectors.end(), "consensus") != selectors.end();
  } else {
    // Written before the other selectors: PFA alone, in-sample.
    p.greedy = false;
    p.randomDraws = 0;
    p.folds = 1;
  }
  if (par.contains("random_draws") && p.randomDraws > 0)
    p.randomDraws = static_cast<int>(integer("random_draws", 0, 100000000));
  if (par.contains("screen_frames"))
    p.screenFrames = static_cast<int>(integer("screen_frames", 1, 1000000000));
  if (par.contains("random_frames"))
    p.randomFrames = static_cast<int>(integer("random_frames", 1, 1000000000));
  if (par.contains("folds")) p.folds = static_cast<int>(integer("folds", 1, 1000));
  return p;
}

std::vector<int> markersByName(const Json& e, const std::map<std::string, int>& faceIndex,
                               const fs::path& path, const std::string& place) {
  std::vector<int> out;
  for (const std::string& name :
       nameList(json_util::field(e, "markers", path, place), path, place + ".markers")) {
    auto it = faceIndex.find(name);
    if (it == faceIndex.end())
      throw FileError(path, place + ".markers",
                      "'" + name + "' is not one of the actor's face markers");
    out.push_back(it->second);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// One selector's set as selectedJson wrote it. `shapeNames` collects the shape order of the
// first shape_rmse (the basis order it was written in); later sets must name the same shapes.
SelectedSet readSelectedSet(const Json& e, const ActorAnalysis& a,
                            const std::map<std::string, int>& faceIndex,
                            std::vector<std::string>& shapeNames, const fs::path& path,
                            const std::string& place) {
  const bool weights = a.metric == ErrorMetric::WeightMse;
  SelectedSet s;
  if (e.contains("k")) s.k = static_cast<int>(json_util::integerField(e, "k", path, place));
  s.faceMarkers = markersByName(e, faceIndex, path, place);
  s.error = numberOrNull(e, weights ? "mse" : "error", path, place);
  const std::string heldOut = weights ? "mse_heldout" : "error_heldout";
  if (e.contains(heldOut)) s.errorHeldout = numberOrNull(e, heldOut, path, place);
  if (e.contains("shape_rmse")) {
    const Json& shapes = e["shape_rmse"];
    if (!shapes.is_object())
      throw FileError(path, place + ".shape_rmse", "expected an object of shape: RMSE");
    if (shapeNames.empty())
      for (auto it = shapes.begin(); it != shapes.end(); ++it) shapeNames.push_back(it.key());
    if (shapes.size() != shapeNames.size())
      throw FileError(path, place + ".shape_rmse",
                      "names " + std::to_string(shapes.size()) + " shapes, the other sets " +
                          std::to_string(shapeNames.size()));
    for (const std::string& name : shapeNames) {
      if (!shapes.contains(name))
        throw FileError(path, place + ".shape_rmse", "has no entry for shape '" + name + "'");
      s.shapeRmse.push_back(numberOrNull(shapes, name, path, place + ".shape_rmse"));
    }
  }
  return s;
}

void readSelections(const Json& o, ActorAnalysis& a, const std::map<std::string, int>& faceIndex,
                    const fs::path& path, const std::string& place) {
  const Json& sel = o["selections"];
  const std::string sp = place + ".selections";
  if (!sel.is_object()) throw FileError(path, sp, "expected an object of selectors");
  const bool weights = a.metric == ErrorMetric::WeightMse;
  for (auto it = sel.begin(); it != sel.end(); ++it) {
    const std::string& key = it.key();
    if (key == "random") {
      if (!it->is_array()) throw FileError(path, sp + ".random", "expected an array");
      const std::string e = weights ? "mse" : "error";
      for (std::size_t i = 0; i < it->size(); ++i) {
        const std::string rp = sp + ".random[" + std::to_string(i) + "]";
        const Json& r = (*it)[i];
        RandomBandPoint p;
        p.count = static_cast<int>(json_util::integerField(r, "count", path, rp));
        p.draws = static_cast<int>(json_util::integerField(r, "draws", path, rp));
        p.median = numberOrNull(r, e + "_median", path, rp);
        p.p10 = numberOrNull(r, e + "_p10", path, rp);
        p.p90 = numberOrNull(r, e + "_p90", path, rp);
        a.randomBand.push_back(p);
      }
    } else if (key == "random_frame_stride") {
      a.randomFrameStride = static_cast<int>(json_util::integerField(sel, key, path, sp));
    } else if (key == "greedy_screen_frame_stride") {
      a.screenFrameStride = static_cast<int>(json_util::integerField(sel, key, path, sp));
    } else if (key == "folds") {
      a.folds = static_cast<int>(json_util::integerField(sel, key, path, sp));
    } else {
      if (!it->is_array()) throw FileError(path, sp + "." + key, "expected an array of sets");
      std::vector<SelectedSet> sets;
      for (std::size_t i = 0; i < it->size(); ++i)
        sets.push_back(readSelectedSet((*it)[i], a, faceIndex, a.savedShapeNames, path,
                                       sp + "." + key + "[" + std::to_string(i) + "]"));
      a.selections.emplace_back(key, std::move(sets));
    }
  }
}

Recommendation readRecommendation(const Json& b, const ActorAnalysis& a,
                                  const std::map<std::string, int>& faceIndex,
                                  std::vector<std::string>& shapeNames, const fs::path& path,
                                  const std::string& place) {
  Recommendation r;
  r.selector = json_util::stringField(b, "selector", path, place);
  r.set = readSelectedSet(b, a, faceIndex, shapeNames, path, place);
  r.rule = json_util::stringField(b, "rule", path, place);
  if (b.contains("threshold")) r.threshold = numberOrNull(b, "threshold", path, place);
  if (b.contains("threshold_met"))
    r.thresholdMet = b["threshold_met"].is_boolean() && b["threshold_met"].get<bool>();
  if (r.selector == "pfa") {
    bool found = false;
    for (const SweepPoint& p : a.sweep) found = found || p.k == r.set.k;
    if (!found)
      throw FileError(path, place + ".k", "k = " + std::to_string(r.set.k) + " is not in the sweep");
  }
  return r;
}

ActorAnalysis readActorResults(const Json& o, const fs::path& path, const std::string& place) {
  ActorAnalysis a;
  a.name = json_util::stringField(o, "name", path, place);
  const std::string metric = json_util::stringField(o, "metric", path, place);
  if (metric == "weight_mse")
    a.metric = ErrorMetric::WeightMse;
  else if (metric == "reconstruction_mm")
    a.metric = ErrorMetric::ReconstructionMm;
  else
    throw FileError(path, place + ".metric",
                    "expected \"weight_mse\" or \"reconstruction_mm\", found \"" + metric + "\"");
  a.faceMarkerNames = nameList(json_util::field(o, "face_marker_names", path, place), path,
                               place + ".face_marker_names");
  a.headMarkerNames = nameList(json_util::field(o, "head_marker_names", path, place), path,
                               place + ".head_marker_names");
  a.framesUsed = static_cast<int>(json_util::integerField(o, "frames_used", path, place));
  if (o.contains("frames_incomplete"))
    a.framesIncomplete =
        static_cast<int>(json_util::integerField(o, "frames_incomplete", path, place));
  if (o.contains("samples_filled"))
    a.samplesFilled = static_cast<int>(json_util::integerField(o, "samples_filled", path, place));
  a.q = static_cast<int>(json_util::integerField(o, "q", path, place));
  a.explainedVariance = numberOrNull(o, "explained_variance", path, place);
  if (o.contains("sweep_complete")) {
    if (!o["sweep_complete"].is_boolean())
      throw FileError(path, place + ".sweep_complete", "expected true or false");
    a.sweepComplete = o["sweep_complete"].get<bool>();
  }
  std::map<std::string, int> faceIndex;
  for (std::size_t i = 0; i < a.faceMarkerNames.size(); ++i)
    if (!faceIndex.emplace(a.faceMarkerNames[i], static_cast<int>(i)).second)
      throw FileError(path, place + ".face_marker_names",
                      "marker '" + a.faceMarkerNames[i] + "' is listed twice");
  const std::string errorKey = a.metric == ErrorMetric::WeightMse ? "mse" : "reconstruction_mm";
  const Json& sweep = json_util::field(o, "sweep", path, place);
  if (!sweep.is_array()) throw FileError(path, place + ".sweep", "expected an array");
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const std::string sp = place + ".sweep[" + std::to_string(i) + "]";
    const Json& e = sweep[i];
    SweepPoint s;
    s.k = static_cast<int>(json_util::integerField(e, "k", path, sp));
    s.faceMarkers = markersByName(e, faceIndex, path, sp);
    s.error = numberOrNull(e, errorKey, path, sp);
    const Json& freq = json_util::field(e, "frequencies", path, sp);
    if (!freq.is_object()) throw FileError(path, sp + ".frequencies", "expected an object");
    s.frequency.assign(a.faceMarkerNames.size(), 0.0);
    for (auto it = freq.begin(); it != freq.end(); ++it) {
      auto m = faceIndex.find(it.key());
      if (m == faceIndex.end())
        throw FileError(path, sp + ".frequencies",
                        "'" + it.key() + "' is not one of the actor's face markers");
      if (!it.value().is_number() || it.value().get<double>() < 0.0 ||
          it.value().get<double>() > 1.0)
        throw FileError(path, sp + ".frequencies." + it.key(), "expected a fraction in 0..1");
      s.frequency[m->second] = it.value().get<double>();
    }
    s.stableRestart = static_cast<int>(json_util::integerField(e, "stable_restart", path, sp));
    if (e.contains("kmeans_not_converged"))
      s.kMeansNotConverged =
          static_cast<int>(json_util::integerField(e, "kmeans_not_converged", path, sp));
    a.sweep.push_back(std::move(s));
  }
  // PFA's own best: "pfa_best" where the best set over all selectors took "best".
  const char* bestKey = o.contains("pfa_best") ? "pfa_best" : "best";
  if (o.contains(bestKey) && (std::string(bestKey) == "pfa_best" || o[bestKey].contains("k"))) {
    const std::string bp = place + "." + bestKey;
    const Json& b = o[bestKey];
    const int k = static_cast<int>(json_util::integerField(b, "k", path, bp));
    for (std::size_t i = 0; i < a.sweep.size(); ++i)
      if (a.sweep[i].k == k) a.best = static_cast<int>(i);
    if (a.best < 0)
      throw FileError(path, bp + ".k", "k = " + std::to_string(k) + " is not in the sweep");
    a.bestRule = json_util::stringField(b, "rule", path, bp);
    if (b.contains("threshold_met"))
      a.bestThresholdMet = b["threshold_met"].is_boolean() && b["threshold_met"].get<bool>();
  }
  if (o.contains("selections")) readSelections(o, a, faceIndex, path, place);
  if (o.contains("compared")) {
    const Json& compared = o["compared"];
    if (!compared.is_array()) throw FileError(path, place + ".compared", "expected an array");
    for (std::size_t i = 0; i < compared.size(); ++i) {
      const std::string cp = place + ".compared[" + std::to_string(i) + "]";
      const Json& e = compared[i];
      ComparedLayout c;
      c.source = json_util::stringField(e, "layout", path, cp);
      c.set = readSelectedSet(e, a, faceIndex, a.savedShapeNames, path, cp);
      if (e.contains("random_percentile")) {
        c.randomPercentile = numberOrNull(e, "random_percentile", path, cp);
        c.randomDraws = e.contains("random_draws")
                            ? static_cast<int>(json_util::integerField(e, "random_draws", path, cp))
                            : 1;
      }
      a.compared.push_back(std::move(c));
    }
  }
  if (o.contains("best") && o["best"].contains("selector"))
    a.recommended =
        readRecommendation(o["best"], a, faceIndex, a.savedShapeNames, path, place + ".best");
  return a;
}

// Per-shape errors written in the saved basis order, in the order of `shapes`.
void reorderShapes(SelectedSet& s, const std::vector<std::string>& saved,
                   const std::vector<std::string>& shapes, const fs::path& path,
                   const std::string& place) {
  if (s.shapeRmse.empty() || saved == shapes) return;
  std::vector<double> out;
  for (const std::string& name : shapes) {
    auto it = std::find(saved.begin(), saved.end(), name);
    if (it == saved.end())
      throw FileError(path, place, "the results have no shape_rmse for the study's shape '" + name + "'");
    out.push_back(s.shapeRmse[static_cast<std::size_t>(it - saved.begin())]);
  }
  s.shapeRmse = std::move(out);
}

}  // namespace

ResultsFile readResults(const fs::path& path) {
  refuseOtherKind(path, FileKind::Results);
  const Json j = json_util::readJsonFile(path);
  json_util::requireFormat(j, path, "markerlab-results");
  ResultsFile out;
  out.tool = json_util::stringField(j, "tool", path, "");
  if (j.contains("study")) {
    const std::string study = json_util::stringField(j, "study", path, "");
    if (study == kBuiltinDemoStudy || fs::path(study).is_absolute())
      out.study = study;
    else
      out.study = (path.parent_path() / study).lexically_normal().string();
  }
  if (j.contains("study_sha256"))
    out.studySha256 = json_util::stringField(j, "study_sha256", path, "");
  if (j.contains("study_files_sha256"))
    out.studyFilesSha256 = json_util::stringField(j, "study_files_sha256", path, "");
  out.analysis.parameters = readParameters(j, path);
  const Json& actors = json_util::field(j, "actors", path, "");
  if (!actors.is_array()) throw FileError(path, "actors", "expected an array");
  for (std::size_t i = 0; i < actors.size(); ++i)
    out.analysis.actors.push_back(
        readActorResults(actors[i], path, "actors[" + std::to_string(i) + "]"));
  return out;
}

StudyAnalysis resultsForStudy(const ResultsFile& results, const fs::path& resultsPath,
                              const Study& study, const Progress* progress) {
  StudyAnalysis out;
  out.parameters = results.analysis.parameters;
  for (const ActorAnalysis& saved : results.analysis.actors) {
    const std::string place = "actor '" + saved.name + "'";
    const Actor* actor = nullptr;
    for (const Actor& a : study.actors)
      if (a.name == saved.name) actor = &a;
    if (!actor) throw FileError(resultsPath, place, "the study has no actor of that name");
    ActorAnalysis a = prepareActor(*actor, out.parameters, progress);
    if (a.faceMarkerNames != saved.faceMarkerNames || a.headMarkerNames != saved.headMarkerNames)
      throw FileError(resultsPath, place,
                      "its markers differ from the study's layout (" +
                          std::to_string(a.faceMarkerNames.size()) +
                          " face markers in the study, " +
                          std::to_string(saved.faceMarkerNames.size()) +
                          " in the results): the results belong to another layout");
    if (a.metric != saved.metric)
      throw FileError(
          resultsPath, place,
          "the results were measured with another metric than the study's actor allows");
    a.framesUsed = saved.framesUsed;
    a.framesIncomplete = saved.framesIncomplete;
    a.samplesFilled = saved.samplesFilled;
    a.q = saved.q;
    a.explainedVariance = saved.explainedVariance;
    a.sweep = saved.sweep;
    a.sweepComplete = saved.sweepComplete;
    a.best = saved.best;
    a.bestRule = saved.bestRule;
    a.bestThresholdMet = saved.bestThresholdMet;
    a.selections = saved.selections;
    a.randomBand = saved.randomBand;
    a.randomFrameStride = saved.randomFrameStride;
    a.screenFrameStride = saved.screenFrameStride;
    a.folds = saved.folds;
    a.recommended = saved.recommended;
    a.compared = saved.compared;
    if (a.basis && !saved.savedShapeNames.empty()) {
      for (auto& [selector, sets] : a.selections)
        for (SelectedSet& s : sets)
          reorderShapes(s, saved.savedShapeNames, a.basis->shapeNames, resultsPath, place);
      for (ComparedLayout& c : a.compared)
        reorderShapes(c.set, saved.savedShapeNames, a.basis->shapeNames, resultsPath, place);
      if (a.recommended)
        reorderShapes(a.recommended->set, saved.savedShapeNames, a.basis->shapeNames, resultsPath,
                      place);
    }
    out.actors.push_back(std::move(a));
  }
  return out;
}

}  // namespace markerlab
