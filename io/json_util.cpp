#include "json_util.h"

#include "file_error.h"
#include "text_util.h"

namespace markerlab::json_util {

namespace fs = std::filesystem;

std::string describeType(const Json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number_integer() || j.is_number_unsigned()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  return "an object";
}

Json readJsonFile(const fs::path& path) {
  const std::string text = text_util::readTextFile(path, "JSON");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw FileError(path, "", "the file is empty (expected a JSON object)");
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann reports a byte offset; a person wants line and column.
    std::size_t line = 1, column = 1;
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n')
        ++line, column = 1;
      else
        ++column;
    }
    std::string what = e.what();
    if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
    throw FileError(path, "line " + std::to_string(line) + " column " + std::to_string(column),
                    "malformed JSON: " + what);
  }
}

void requireFormat(const Json& j, const fs::path& path, const std::string& format) {
  if (!j.is_object()) throw FileError(path, "", "expected a JSON object, found " + describeType(j));
  const std::string found = stringField(j, "format", path, "");
  if (found != format)
    throw FileError(path, "format", "expected \"" + format + "\", found \"" + found + "\"");
  const long long version = integerField(j, "version", path, "");
  if (version != 1)
    throw FileError(path, "version",
                    "version " + std::to_string(version) + " is not supported (expected 1)");
}

const Json& field(const Json& object, const std::string& key, const fs::path& path,
                  const std::string& place) {
  const std::string where = place.empty() ? key : place + "." + key;
  if (!object.is_object()) throw FileError(path, place, "expected an object");
  auto it = object.find(key);
  if (it == object.end()) throw FileError(path, where, "missing field");
  return *it;
}

std::string stringField(const Json& object, const std::string& key, const fs::path& path,
                        const std::string& place) {
  const Json& j = field(object, key, path, place);
  if (!j.is_string())
    throw FileError(path, place.empty() ? key : place + "." + key,
                    "expected a string, found " + describeType(j));
  return j.get<std::string>();
}

long long integerField(const Json& object, const std::string& key, const fs::path& path,
                       const std::string& place) {
  const Json& j = field(object, key, path, place);
  if (!j.is_number_integer() && !j.is_number_unsigned())
    throw FileError(path, place.empty() ? key : place + "." + key,
                    "expected an integer, found " + describeType(j));
  return j.get<long long>();
}

}  // namespace markerlab::json_util
