#pragma once
// `markerlab-cli evaluate`'s output: every scored layout per actor, as `compared` entries of
// results.json (formats.md, "Selections"), in DIR/evaluation.json.
#include <filesystem>
#include <string>
#include <vector>

#include "core/study/layout_score.h"

namespace markerlab {

struct ScoredLayout {
  std::string layout;  // the layout file, as given
  LayoutScore score;
};

struct ActorEvaluation {
  const ActorAnalysis* actor = nullptr;  // names of face markers and shapes
  std::vector<ScoredLayout> compared;
};

std::string evaluationToJson(const std::vector<ActorEvaluation>& actors, const std::string& tool,
                             const std::string& study);

// Writes DIR/evaluation.json through a temporary file; an existing one only with `overwrite`.
void writeEvaluation(const std::filesystem::path& folder, const std::vector<ActorEvaluation>& actors,
                     const std::string& tool, const std::string& study, bool overwrite);

}  // namespace markerlab
