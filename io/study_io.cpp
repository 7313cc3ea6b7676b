#include "study_io.h"

#include <set>

#include "atomic_file.h"
#include "core/error.h"
#include "csv_take.h"
#include "file_error.h"
#include "json_util.h"
#include "layout_io.h"
#include "scan_io.h"
#include "take_io.h"
#include "weights_csv.h"

namespace markerlab {

namespace fs = std::filesystem;
using json_util::Json;

namespace {

fs::path resolve(const fs::path& studyPath, const std::string& relative) {
  const fs::path p(relative);
  return p.is_absolute() ? p : studyPath.parent_path() / p;
}

// Reads a file the study points to; a fault in it keeps its own file name, and the study's
// field that named it is added so the researcher sees both.
template <typename Read>
auto readReferenced(const fs::path& study, const std::string& place, const fs::path& file,
                    Read read) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw FileError(study, place, "names " + file.string() + ", which does not exist");
  return read(file);
}

Actor readActor(const Json& a, const fs::path& path, const std::string& place,
                const Progress* progress) {
  Actor actor;
  actor.name = json_util::stringField(a, "name", path, place);
  const std::string where = place + " ('" + actor.name + "')";
  if (progress) progress->report("loading actor " + actor.name, 0.0);
  actor.layout =
      readReferenced(path, where + ".layout",
                     resolve(path, json_util::stringField(a, "layout", path, place)), readLayout);

  const Json& takes = json_util::field(a, "takes", path, place);
  if (!takes.is_array() || takes.empty())
    throw FileError(path, where + ".takes", "expected a non-empty array of take paths");
  std::vector<std::string> takeNames;
  for (std::size_t t = 0; t < takes.size(); ++t) {
    if (!takes[t].is_string())
      throw FileError(path, where + ".takes[" + std::to_string(t) + "]", "expected a path string");
    takeNames.push_back(takes[t].get<std::string>());
    if (progress) progress->throwIfCancelled();
    actor.takes.push_back(readReferenced(path, where + ".takes[" + std::to_string(t) + "]",
                                         resolve(path, takeNames.back()), readTake));
  }

  const bool hasScans = a.contains("scans") && !a["scans"].is_null();
  const bool hasBasis = a.contains("basis") && !a["basis"].is_null();
  if (hasScans != hasBasis)
    throw FileError(path, where,
                    std::string("has ") +
                        (hasScans ? "scans but no basis" : "a basis but no scans") +
                        " (a plain capture has neither)");
  if (hasBasis) {
    const Json& b = a["basis"];
    const std::string bp = where + ".basis";
    BasisFrames basis;
    const std::string basisTake = json_util::stringField(b, "take", path, bp);
    const long long neutral = json_util::integerField(b, "neutral_frame", path, bp);
    basis.neutralFrame = static_cast<int>(std::clamp<long long>(neutral, -1, 1LL << 30));
    const Json& frames = json_util::field(b, "frames", path, bp);
    if (!frames.is_object() || frames.empty())
      throw FileError(path, bp + ".frames", "expected an object of shape: frame");
    for (auto it = frames.begin(); it != frames.end(); ++it) {
      if (!it.value().is_number_integer())
        throw FileError(path, bp + ".frames." + it.key(),
                        "expected a frame number, found " + json_util::describeType(it.value()));
      basis.shapeFrames.emplace_back(it.key(), static_cast<int>(std::clamp<long long>(
                                                   it.value().get<long long>(), -1, 1LL << 30)));
    }
    actor.basis = basis;
    // The basis take is often one of the takes; reading it once more is cheap and keeps the
    // two independent.
    actor.basisTake = readReferenced(path, bp + ".take", resolve(path, basisTake), readTake);
  }
  if (hasScans) {
    const Json& s = a["scans"];
    const std::string sp = where + ".scans";
    Scans scans;
    const fs::path neutral = resolve(path, json_util::stringField(s, "neutral", path, sp));
    ScanMesh mesh = readReferenced(path, sp + ".neutral", neutral, readScan);
    scans.neutralSource = neutral.string();
    scans.neutral = std::move(mesh.vertices);
    scans.triangles = std::move(mesh.triangles);
    const Json& shapes = json_util::field(s, "shapes", path, sp);
    if (!shapes.is_object())
      throw FileError(path, sp + ".shapes", "expected an object of shape: path");
    // Shapes in the order of basis.frames, so that weight columns follow the study's order.
    std::vector<std::string> order;
    for (const auto& [name, frame] : actor.basis->shapeFrames)
      if (shapes.contains(name)) order.push_back(name);
    for (auto it = shapes.begin(); it != shapes.end(); ++it)
      if (std::find(order.begin(), order.end(), it.key()) == order.end()) order.push_back(it.key());
    for (const auto& name : order) {
      if (progress) progress->throwIfCancelled();
      const Json& file = shapes[name];
      if (!file.is_string())
        throw FileError(path, sp + ".shapes." + name, "expected a path string");
      ScanMesh shape = readReferenced(path, sp + ".shapes." + name,
                                      resolve(path, file.get<std::string>()), readScan);
      scans.shapeNames.push_back(name);
      scans.shapes.push_back(std::move(shape.vertices));
    }
    actor.scans = std::move(scans);
  }

  actor.truth.resize(actor.takes.size());
  if (a.contains("truth") && !a["truth"].is_null()) {
    const Json& truth = a["truth"];
    if (!truth.is_object())
      throw FileError(path, where + ".truth", "expected an object take: weights");
    for (auto it = truth.begin(); it != truth.end(); ++it) {
      if (!it.value().is_string())
        throw FileError(path, where + ".truth." + it.key(), "expected a path string");
      auto t = std::find(takeNames.begin(), takeNames.end(), it.key());
      if (t == takeNames.end())
        continue;  // truth of a take that is not analysed (e.g. the basis take)
      actor.truth[t - takeNames.begin()] =
          readReferenced(path, where + ".truth." + it.key(),
                         resolve(path, it.value().get<std::string>()), readWeightsCsv);
    }
  }

  try {
    validateActor(actor);
  } catch (const InputError& e) {
    throw FileError(path, "", e.what());
  }
  return actor;
}

}  // namespace

Study readStudy(const fs::path& path, const Progress* progress) {
  const Json j = json_util::readJsonFile(path);
  json_util::requireFormat(j, path, "markerlab-study");
  const Json& actors = json_util::field(j, "actors", path, "");
  if (!actors.is_array() || actors.empty())
    throw FileError(path, "actors", "expected a non-empty array of actors");
  Study study;
  study.source = path.string();
  std::set<std::string> names;
  for (std::size_t i = 0; i < actors.size(); ++i) {
    const std::string place = "actors[" + std::to_string(i) + "]";
    if (!actors[i].is_object()) throw FileError(path, place, "expected an object");
    study.actors.push_back(readActor(actors[i], path, place, progress));
    if (!names.insert(study.actors.back().name).second)
      throw FileError(path, place, "actor name '" + study.actors.back().name + "' appears twice");
  }
  return study;
}

fs::path writeStudyFiles(const Study& study, const fs::path& folder, const std::string& name) {
  fs::create_directories(folder);
  Json j;
  j["format"] = "markerlab-study";
  j["version"] = 1;
  j["actors"] = Json::array();
  for (const Actor& actor : study.actors) {
    const fs::path dir = folder / actor.name;
    fs::create_directories(dir / "scans");
    Json a;
    a["name"] = actor.name;
    writeLayout(dir / "layout.json", actor.layout);
    a["layout"] = actor.name + "/layout.json";
    auto takeFile = [&](const Take& take) {
      return fs::path(take.source).filename().replace_extension(".csv").string();
    };
    if (actor.scans) {
      writeObj(dir / "scans" / "neutral.obj", actor.scans->neutral, actor.scans->triangles);
      a["scans"]["neutral"] = actor.name + "/scans/neutral.obj";
      a["scans"]["shapes"] = Json::object();
      for (std::size_t s = 0; s < actor.scans->shapes.size(); ++s) {
        const std::string& shape = actor.scans->shapeNames[s];
        writeObj(dir / "scans" / (shape + ".obj"), actor.scans->shapes[s], actor.scans->triangles);
        a["scans"]["shapes"][shape] = actor.name + "/scans/" + shape + ".obj";
      }
    }
    if (actor.basis && actor.basisTake) {
      const std::string file = takeFile(*actor.basisTake);
      writeCsvTake(dir / file, *actor.basisTake);
      a["basis"]["take"] = actor.name + "/" + file;
      a["basis"]["neutral_frame"] = actor.basis->neutralFrame;
      a["basis"]["frames"] = Json::object();
      for (const auto& [shape, frame] : actor.basis->shapeFrames)
        a["basis"]["frames"][shape] = frame;
    }
    a["takes"] = Json::array();
    for (std::size_t t = 0; t < actor.takes.size(); ++t) {
      const std::string file = takeFile(actor.takes[t]);
      writeCsvTake(dir / file, actor.takes[t]);
      a["takes"].push_back(actor.name + "/" + file);
      if (t < actor.truth.size() && actor.truth[t]) {
        const std::string weights = fs::path(file).stem().string() + ".weights.csv";
        writeWeightsCsv(dir / weights, *actor.truth[t]);
        a["truth"][actor.name + "/" + file] = actor.name + "/" + weights;
      }
    }
    j["actors"].push_back(std::move(a));
  }
  const fs::path studyPath = folder / (name + ".study.json");
  writeFileAtomically(studyPath, j.dump(2) + "\n");
  return studyPath;
}

}  // namespace markerlab
