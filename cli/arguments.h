#pragma once
// The command line's words: options taken out of the argument list one by one, numbers parsed
// with the option's name in every complaint. Faults are InputErrors (exit status 1).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace markerlab::cli {

// Throws InputError(what + " (see markerlab-cli --help)").
[[noreturn]] void usageError(const std::string& what);

// Removes every "NAME VALUE" from args and returns the values in order.
std::vector<std::string> takeOptions(std::vector<std::string>& args, const std::string& name);
// The one value of NAME (or its alias); given twice is an error.
std::optional<std::string> takeOption(std::vector<std::string>& args, const std::string& name,
                                      const std::string& alias = "");
// Removes every NAME; true when there was one.
bool takeFlag(std::vector<std::string>& args, const std::string& name);

long long parseInteger(const std::string& name, const std::string& text, long long min,
                       long long max);
double parseNumber(const std::string& name, const std::string& text, double min, double max);

// The one positional argument left, after the options (COMMAND needs a WHAT).
std::string onlyArgument(const std::vector<std::string>& args, const std::string& command,
                         const std::string& what = "TAKE");
// Throws FileError unless `force` or `out` does not exist.
void refuseToOverwrite(const std::filesystem::path& out, bool force);

}  // namespace markerlab::cli
