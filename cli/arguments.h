#pragma once
// The command line's words taken apart, shared by the commands of markerlab-cli.
#include <optional>
#include <string>
#include <vector>

namespace markerlab::cli {

// A fault in the command line: InputError (exit 1) pointing to --help.
[[noreturn]] void usageError(const std::string& what);

// Removes "--name value" from args and returns the value.
std::optional<std::string> takeOption(std::vector<std::string>& args, const std::string& name);

// Removes every "--name value" (a repeatable option) and returns the values in order.
std::vector<std::string> takeRepeatedOption(std::vector<std::string>& args,
                                            const std::string& name);

// Removes "--name" and says whether it was there.
bool takeFlag(std::vector<std::string>& args, const std::string& name);

}  // namespace markerlab::cli
