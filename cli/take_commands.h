#pragma once
// markerlab-cli export-take and layout-from: takes in, takes or layouts out.
#include <string>
#include <vector>

namespace markerlab::cli {

int exportTakeCommand(std::vector<std::string> args);
int layoutFromCommand(std::vector<std::string> args);

}  // namespace markerlab::cli
