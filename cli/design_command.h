#pragma once
#include <string>
#include <vector>

namespace markerlab::cli {

// markerlab-cli design STUDY.json --actor NAME --markers N -o OUT.layout.json [options]:
// a layout chosen on the actor's scans before the capture (docs/layout-design.md).
int designCommand(std::vector<std::string> args);
// markerlab-cli bench --design STUDY.json --actor NAME --markers N [design's options]: times
// one design per stage (candidates, choice, held-out error).
int designBenchCommand(std::vector<std::string> args);

}  // namespace markerlab::cli
