#pragma once
// One selected set as results.json and evaluation.json write it (formats.md, "Selections"):
// its count, PFA's k, the markers by name, the errors and the per-shape RMSE. Internal to io.
#include <nlohmann/json.hpp>

#include "core/study/analysis.h"

namespace markerlab::detail {

// JSON has no NaN: a value that does not exist is null.
nlohmann::ordered_json jsonNumber(double v);

nlohmann::ordered_json selectedSetJson(const ActorAnalysis& actor, const SelectedSet& set);

}  // namespace markerlab::detail
