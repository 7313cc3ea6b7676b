#include "results_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "core/util/error.h"
#include "file_error.h"
#include "file_kind.h"
#include "json_util.h"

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

}  // namespace

std::string resultsToJson(const StudyAnalysis& analysis, const std::string& tool,
                          const std::string& study) {
  const AnalysisParameters& p = analysis.parameters;
  Json j;
  j["format"] = "markerlab-results";
  j["version"] = 1;
  j["tool"] = tool;
  if (!study.empty()) j["study"] = study;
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
    if (a.best >= 0) {
      Json best = setJson(a, a.sweep[a.best]);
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
                  bool overwrite, const std::string& study) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) throw FileError(folder, "", "cannot create the output folder");
  const fs::path results = folder / "results.json";
  if (!overwrite && fs::exists(results))
    throw FileError(results, "", "exists already; choose another folder or pass --force");
  // Everything is serialised before anything is written, so a fault leaves no partial pair.
  // The study is named relative to the results folder where it can be, so that a folder
  // holding both can be moved or shared as a whole.
  std::string studyName = study;
  if (!study.empty() && study != kBuiltinDemoStudy) {
    const fs::path absolute = fs::absolute(study, ec).lexically_normal();
    const fs::path relative =
        absolute.lexically_relative(fs::absolute(folder, ec).lexically_normal());
    studyName = relative.empty() ? absolute.string() : relative.generic_string();
  }
  const std::string json = resultsToJson(analysis, tool, studyName);
  const std::string csv = curveToCsv(analysis);
  writeFileAtomically(folder / "curve.csv", csv);
  writeFileAtomically(results, json);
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
  if (par.contains("best_threshold"))
    p.bestRule.threshold = numberOrNull(par, "best_threshold", path, place);
  if (par.contains("knee_error_weight"))
    p.bestRule.errorWeight = numberOrNull(par, "knee_error_weight", path, place);
  return p;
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
    for (const std::string& name :
         nameList(json_util::field(e, "markers", path, sp), path, sp + ".markers")) {
      auto it = faceIndex.find(name);
      if (it == faceIndex.end())
        throw FileError(path, sp + ".markers",
                        "'" + name + "' is not one of the actor's face markers");
      s.faceMarkers.push_back(it->second);
    }
    std::sort(s.faceMarkers.begin(), s.faceMarkers.end());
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
  if (o.contains("best")) {
    const std::string bp = place + ".best";
    const Json& b = o["best"];
    const int k = static_cast<int>(json_util::integerField(b, "k", path, bp));
    for (std::size_t i = 0; i < a.sweep.size(); ++i)
      if (a.sweep[i].k == k) a.best = static_cast<int>(i);
    if (a.best < 0)
      throw FileError(path, bp + ".k", "k = " + std::to_string(k) + " is not in the sweep");
    a.bestRule = json_util::stringField(b, "rule", path, bp);
    if (b.contains("threshold_met"))
      a.bestThresholdMet = b["threshold_met"].is_boolean() && b["threshold_met"].get<bool>();
  }
  return a;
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
    out.actors.push_back(std::move(a));
  }
  return out;
}

}  // namespace markerlab
