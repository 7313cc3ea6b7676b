#include "arguments.h"

#include <algorithm>

#include "core/util/error.h"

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

}  // namespace markerlab::cli
