#pragma once
// The command line's words taken apart, shared by the commands of markerlab-cli.
#include <filesystem>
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

// Removes every "--name value" and returns the values in order; a value that starts with "--"
// (the next option: the value was forgotten) is an error.
std::vector<std::string> takeOptions(std::vector<std::string>& args, const std::string& name);
// The one value of --name (or its alias, e.g. -o and --out); given twice is an error.
std::optional<std::string> takeSingleOption(std::vector<std::string>& args,
                                            const std::string& name,
                                            const std::string& alias = "");

// Numbers with the option's name in every complaint.
long long parseInteger(const std::string& name, const std::string& text, long long min,
                       long long max);
double parseNumber(const std::string& name, const std::string& text, double min, double max);

// The one positional argument left after the options (COMMAND needs a WHAT).
std::string onlyArgument(const std::vector<std::string>& args, const std::string& command,
                         const std::string& what = "TAKE");
// Throws FileError unless `force` or `out` does not exist.
void refuseToOverwrite(const std::filesystem::path& out, bool force);

}  // namespace markerlab::cli
