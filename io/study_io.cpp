#include "study_io.h"

#include <algorithm>
#include <exception>
#include <map>
#include <set>
#include <type_traits>
#include <utility>
#include <variant>

#include "atomic_file.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "csv_take.h"
#include "file_error.h"
#include "file_kind.h"
#include "json_util.h"
#include "layout_io.h"
#include "scan_io.h"
#include "take_io.h"
#include "text_util.h"
#include "weights_csv.h"

namespace markerlab {

namespace fs = std::filesystem;
using json_util::Json;

namespace {

fs::path resolve(const fs::path& studyPath, const std::string& relative) {
  const fs::path p(relative);
  return p.is_absolute() ? p : studyPath.parent_path() / p;
}

enum class NamedFile { Take, Neutral, Shape, Weights };

// The takes, scans and truth tables an actor's entry names, as readActor reads them, in its
// order (and only those: truth of a take the actor does not analyse is not read); a lenient
// walk: whatever the entry gets wrong is left for readActor to report. visit(kind, relative).
template <typename Visit>
void forEachReadAhead(const Json& a, Visit visit) {
  if (!a.is_object()) return;
  std::vector<std::string> takeNames;
  if (a.contains("takes") && a["takes"].is_array())
    for (const Json& t : a["takes"]) {
      visit(NamedFile::Take, t);
      if (t.is_string()) takeNames.push_back(t.get<std::string>());
    }
  if (a.contains("basis") && a["basis"].is_object() && a["basis"].contains("take"))
    visit(NamedFile::Take, a["basis"]["take"]);
  if (a.contains("scans") && a["scans"].is_object()) {
    const Json& scans = a["scans"];
    if (scans.contains("neutral")) visit(NamedFile::Neutral, scans["neutral"]);
    if (scans.contains("shapes") && scans["shapes"].is_object())
      for (const Json& shape : scans["shapes"]) visit(NamedFile::Shape, shape);
  }
  if (a.contains("truth") && a["truth"].is_object())
    for (auto it = a["truth"].begin(); it != a["truth"].end(); ++it)
      if (std::find(takeNames.begin(), takeNames.end(), it.key()) != takeNames.end())
        visit(NamedFile::Weights, it.value());
}

// The takes, scans and truth tables a study names, read ahead of the study itself: each
// distinct file once (actors often share their scans), on several threads. readActor then
// walks the study exactly as it would without the cache and takes each file's result from
// it, so every check runs in the same order and the first fault in study order is reported,
// with its own message, whatever the thread count and whichever read finished first.
class FileCache {
 public:
  // Reads every file `study` names (a lenient walk: whatever the study gets wrong is left for
  // readActor to report) on up to `threads` threads.
  FileCache(const Json& study, const fs::path& studyPath, int threads, const Progress* progress) {
    if (study.is_object() && study.contains("actors") && study["actors"].is_array())
      for (const Json& actor : study["actors"]) collect(actor, studyPath);
    if (progress) progress->report("reading " + std::to_string(files_.size()) + " files", 0.0);
    parallelFor(0, static_cast<int>(files_.size()), threads, [&](int i) {
      if (progress) progress->throwIfCancelled();
      File& file = files_[static_cast<std::size_t>(i)];
      std::error_code ec;
      if (!fs::exists(file.path, ec)) return;  // readReferenced says so, naming the study
      try {
        switch (file.kind) {
          case Kind::Take:
            file.content = readTake(file.path);
            break;
          case Kind::Scan: {
            ScanMesh scan = readScan(file.path);
            // Only a neutral's triangles are kept (by the actor); a shape's go at once
            // rather than wait, with the shape, for the last actor that names it.
            if (!file.neutral) scan.triangles.resize(0, 3);
            file.content = std::move(scan);
            break;
          }
          case Kind::Weights:
            file.content = readWeightsCsv(file.path);
            break;
        }
      } catch (...) {
        file.error = std::current_exception();
      }
    });
  }

  // What reading `path` gave, or the part of it that `select` picks: a copy while another
  // place of the study still needs the file, else the result itself; the reader's exception
  // as it threw it. A file not read ahead (a layout) is read now.
  template <typename T, typename Select>
  auto take(const fs::path& path, T (*read)(const fs::path&), Select select)
      -> std::remove_cvref_t<decltype(select(std::declval<T&>()))> {
    T* content = nullptr;
    File* file = nullptr;
    if constexpr (std::is_same_v<T, Take> || std::is_same_v<T, ScanMesh> ||
                  std::is_same_v<T, WeightTable>) {
      if (const auto it = index_.find({kindOf<T>(), path.string()}); it != index_.end()) {
        file = &files_[it->second];
        if (file->error) std::rethrow_exception(file->error);
        content = std::get_if<T>(&file->content);
      }
    }
    if (!content) {
      T fresh = read(path);
      return std::move(select(fresh));
    }
    if (--file->uses > 0) return select(*content);
    auto last = std::move(select(*content));
    file->content = std::monostate{};  // a later request (none is expected) reads again
    return last;
  }
  template <typename T>
  T take(const fs::path& path, T (*read)(const fs::path&)) {
    return take(path, read, [](T& whole) -> T& { return whole; });
  }

 private:
  enum class Kind { Take, Scan, Weights };
  struct File {
    Kind kind;
    fs::path path;
    int uses = 0;          // places of the study that name it
    bool neutral = false;  // a scan named as some actor's neutral
    std::variant<std::monostate, Take, ScanMesh, WeightTable> content;
    std::exception_ptr error;
  };

  template <typename T>
  static Kind kindOf() {
    if constexpr (std::is_same_v<T, Take>)
      return Kind::Take;
    else if constexpr (std::is_same_v<T, ScanMesh>)
      return Kind::Scan;
    else
      return Kind::Weights;
  }

  void add(Kind kind, const fs::path& studyPath, const Json& relative, bool neutral = false) {
    if (!relative.is_string()) return;
    const fs::path path = resolve(studyPath, relative.get<std::string>());
    const auto [it, added] = index_.emplace(std::pair{kind, path.string()}, files_.size());
    if (added) files_.push_back({kind, path, 0, false, {}, nullptr});
    ++files_[it->second].uses;
    files_[it->second].neutral |= neutral;
  }

  void collect(const Json& a, const fs::path& studyPath) {
    forEachReadAhead(a, [&](NamedFile kind, const Json& relative) {
      add(kind == NamedFile::Take      ? Kind::Take
          : kind == NamedFile::Weights ? Kind::Weights
                                       : Kind::Scan,
          studyPath, relative, kind == NamedFile::Neutral);
    });
  }

  std::vector<File> files_;  // in study order
  std::map<std::pair<Kind, std::string>, std::size_t> index_;
};

// Reads a file the study points to (through the cache, and `select...` picks the part
// wanted); a fault in it keeps its own file name, and the study's field that named it is
// added so the researcher sees both.
template <typename T, typename... Select>
auto readReferenced(const fs::path& study, const std::string& place, const fs::path& file,
                    FileCache& files, T (*read)(const fs::path&), Select... select) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw FileError(study, place, "names " + file.string() + ", which does not exist");
  return files.take(file, read, select...);
}

Actor readActor(const Json& a, const fs::path& path, const std::string& place, FileCache& files,
                const Progress* progress) {
  Actor actor;
  actor.name = json_util::stringField(a, "name", path, place);
  const std::string where = place + " ('" + actor.name + "')";
  if (progress) progress->report("loading actor " + actor.name, 0.0);
  actor.layout = readReferenced(path, where + ".layout",
                                resolve(path, json_util::stringField(a, "layout", path, place)),
                                files, readLayout);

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
                                         resolve(path, takeNames.back()), files, readTake));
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
    // The basis take is often one of the takes: the file is read once, and each gets its own
    // copy, which keeps the two independent.
    actor.basisTake = readReferenced(path, bp + ".take", resolve(path, basisTake), files, readTake);
  }
  if (hasScans) {
    const Json& s = a["scans"];
    const std::string sp = where + ".scans";
    Scans scans;
    const fs::path neutral = resolve(path, json_util::stringField(s, "neutral", path, sp));
    ScanMesh mesh = readReferenced(path, sp + ".neutral", neutral, files, readScan);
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
      // Only the vertices: the neutral's triangles are the actor's (validateActor checks
      // the counts), so the shapes' are not copied.
      VertexMatrix shape = readReferenced(
          path, sp + ".shapes." + name, resolve(path, file.get<std::string>()), files, readScan,
          [](ScanMesh& scan) -> VertexMatrix& { return scan.vertices; });
      scans.shapeNames.push_back(name);
      scans.shapes.push_back(std::move(shape));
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
                         resolve(path, it.value().get<std::string>()), files, readWeightsCsv);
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

namespace {

// The study file parsed and checked to be a study with a non-empty array of actors.
Json readStudyJson(const fs::path& path) {
  // A layout or a results file opened as a study: say what it is rather than what is missing.
  refuseOtherKind(path, FileKind::Study);
  Json j = json_util::readJsonFile(path);
  json_util::requireFormat(j, path, "markerlab-study");
  const Json& actors = json_util::field(j, "actors", path, "");
  if (!actors.is_array() || actors.empty())
    throw FileError(path, "actors", "expected a non-empty array of actors");
  return j;
}

std::string actorName(const Json& actors, std::size_t i, const fs::path& path) {
  const std::string place = "actors[" + std::to_string(i) + "]";
  if (!actors[i].is_object()) throw FileError(path, place, "expected an object");
  return json_util::stringField(actors[i], "name", path, place);
}

// The indices of the actors named in `only` (empty: all), in the study's order.
std::vector<std::size_t> wantedActors(const Json& actors, const fs::path& path,
                                      const std::vector<std::string>& only) {
  std::vector<std::size_t> wanted;
  if (only.empty()) {
    for (std::size_t i = 0; i < actors.size(); ++i) wanted.push_back(i);
    return wanted;
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < actors.size(); ++i) names.push_back(actorName(actors, i, path));
  for (const std::string& name : only)
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw FileError(
          path, "actors",
          "has no actor '" + name + "' (its actors: " + text_util::joinNames(names) + ")");
  for (std::size_t i = 0; i < names.size(); ++i)
    if (std::find(only.begin(), only.end(), names[i]) != only.end()) wanted.push_back(i);
  return wanted;
}

}  // namespace

std::vector<std::pair<std::string, fs::path>> studyNamedFiles(const fs::path& path) {
  const Json j = readStudyJson(path);
  std::vector<std::pair<std::string, fs::path>> files;
  std::set<std::string> seen;
  auto visit = [&](const Json& relative) {
    if (!relative.is_string()) return;
    const std::string name = relative.get<std::string>();
    const fs::path resolved = resolve(path, name);
    if (seen.insert(resolved.lexically_normal().string()).second)
      files.emplace_back(name, resolved);
  };
  for (const Json& a : j["actors"]) {
    if (a.is_object() && a.contains("layout")) visit(a["layout"]);
    forEachReadAhead(a, [&](NamedFile, const Json& relative) { visit(relative); });
  }
  return files;
}

std::vector<std::string> readStudyActorNames(const fs::path& path,
                                             const std::vector<std::string>& only) {
  const Json j = readStudyJson(path);
  std::vector<std::string> names;
  for (std::size_t i : wantedActors(j["actors"], path, only))
    names.push_back(actorName(j["actors"], i, path));
  return names;
}

Study readStudy(const fs::path& path, const Progress* progress, int threads,
                const std::vector<std::string>& only) {
  const Json j = readStudyJson(path);
  const Json& actors = j["actors"];
  // Which entries of the study are read, by their index in it (so that faults keep naming
  // the study's own "actors[i]").
  const std::vector<std::size_t> wanted = wantedActors(actors, path, only);
  // The file cache reads what the wanted actors name, and nothing of the others.
  Json subset = j;
  subset["actors"] = Json::array();
  for (std::size_t i : wanted) subset["actors"].push_back(actors[i]);
  FileCache files(subset, path, threads, progress);
  Study study;
  study.source = path.string();
  std::set<std::string> names;
  for (std::size_t i : wanted) {
    const std::string place = "actors[" + std::to_string(i) + "]";
    if (!actors[i].is_object()) throw FileError(path, place, "expected an object");
    study.actors.push_back(readActor(actors[i], path, place, files, progress));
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
