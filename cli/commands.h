#pragma once
#include <string>
#include <vector>

namespace markerlab::cli {

int analyzeCommand(std::vector<std::string> args, bool demo);
int infoCommand(const std::vector<std::string>& args);
int benchCommand(std::vector<std::string> args);
// Scores layouts (--layout, repeatable) on every actor of a study, as analyze scores its sets.
int evaluateCommand(std::vector<std::string> args);
// Joins per-actor results.json files of one study into one (merge_command.cpp).
int mergeCommand(std::vector<std::string> args);

}  // namespace markerlab::cli
