#include "arguments.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/util/error.h"
#include "io/file_error.h"

namespace markerlab::cli {

void usageError(const std::string& what) {
  throw InputError(what + " (see markerlab-cli --help)");
}

std::optional<std::string> takeOption(std::vector<std::string>& args, const std::string& name) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] != name) continue;
    if (i + 1 >= args.size()) usageError(name + " needs a value");
    std::string value = args[i + 1];
    args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
    return value;
  }
  return std::nullopt;
}

std::vector<std::string> takeRepeatedOption(std::vector<std::string>& args,
                                            const std::string& name) {
  std::vector<std::string> values;
  while (auto v = takeOption(args, name)) values.push_back(*v);
  return values;
}

bool takeFlag(std::vector<std::string>& args, const std::string& name) {
  auto it = std::find(args.begin(), args.end(), name);
  if (it == args.end()) return false;
  args.erase(it);
  return true;
}

std::vector<std::string> takeOptions(std::vector<std::string>& args, const std::string& name) {
  std::vector<std::string> values;
  for (std::size_t i = 0; i < args.size();) {
    if (args[i] != name) {
      ++i;
      continue;
    }
    if (i + 1 >= args.size() || args[i + 1].starts_with("--")) usageError(name + " needs a value");
    values.push_back(args[i + 1]);
    args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
  }
  return values;
}

std::optional<std::string> takeSingleOption(std::vector<std::string>& args,
                                            const std::string& name, const std::string& alias) {
  std::vector<std::string> values = takeOptions(args, name);
  if (!alias.empty())
    for (std::string& v : takeOptions(args, alias)) values.push_back(std::move(v));
  if (values.size() > 1) usageError(name + " is given more than once");
  if (values.empty()) return std::nullopt;
  return values.front();
}

std::string onlyArgument(const std::vector<std::string>& args, const std::string& command,
                         const std::string& what) {
  for (const std::string& a : args)
    if (a.starts_with("--")) usageError("unknown option '" + a + "' for " + command);
  if (args.empty()) usageError(command + " needs a " + what);
  if (args.size() > 1) usageError("unexpected argument '" + args[1] + "'");
  return args.front();
}

void refuseToOverwrite(const std::filesystem::path& out, bool force) {
  if (!force && std::filesystem::exists(out))
    throw FileError(out, "", "exists already; choose another name or pass --force");
}

long long parseInteger(const std::string& name, const std::string& text, long long min,
                       long long max) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    usageError(name + " expects a whole number, got '" + text + "'");
  if (v < min || v > max)
    usageError(name + " must be in " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
               text);
  return v;
}

double parseNumber(const std::string& name, const std::string& text, double min, double max) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    usageError(name + " expects a number, got '" + text + "'");
  if (v < min || v > max) {
    std::ostringstream s;
    s << name << " must be in " << min << ".." << max << ", got " << text;
    usageError(s.str());
  }
  return v;
}

}  // namespace markerlab::cli
