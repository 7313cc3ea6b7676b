#pragma once
// Study files (*.study.json, formats.md): an actor's layout, scans, basis and takes, with every
// path relative to the study file.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/util/progress.h"
#include "core/study/study.h"

namespace markerlab {

// Loads everything the study names and validates it (layout, basis frames inside the basis
// take, scans matching basis shapes and the neutral's vertex count, layout markers in every
// take). Faults are FileErrors naming the file (the study or the file it points to) and the
// culprit. The takes, scans and truth tables are read on up to `threads` threads (<= 0: all
// hardware threads), each distinct file once however many actors name it; the study, and the
// fault reported (the first in study order), are the same whatever the thread count.
//
// `actors` (names; empty: all) restricts the study to those actors, in the study's order, and
// reads only their files: one task of a cluster job analyses one actor of a large study
// without loading the others. A name the study does not have is a FileError naming the
// actor, the study file and the actors it has.
Study readStudy(const std::filesystem::path& path, const Progress* progress = nullptr,
                int threads = 0, const std::vector<std::string>& actors = {});

// The names of the study's actors in its order, from the study file alone (no layout, take
// or scan is read): what `merge` orders its parts by. With `only` (names; empty: all), those
// of them, in the study's order; a name the study does not have is readStudy's FileError.
std::vector<std::string> readStudyActorNames(const std::filesystem::path& path,
                                             const std::vector<std::string>& only = {});

// The files the study names (layouts, takes, basis takes, scans, the truth of analysed takes),
// each once, in the study's order: the name as the study writes it and the path it resolves
// to. Read from the study file alone; a missing file is listed (hashing it says so).
std::vector<std::pair<std::string, std::filesystem::path>> studyNamedFiles(
    const std::filesystem::path& path);

// Writes a study that lives in memory (the built-in demo) as files under `folder`:
// folder/<study name>.study.json, and per actor <actor>/layout.json, <actor>/scans/*.obj,
// the takes as CSV and the truth as weights CSV. Returns the path of the study file.
std::filesystem::path writeStudyFiles(const Study& study, const std::filesystem::path& folder,
                                      const std::string& name = "demo");

}  // namespace markerlab
