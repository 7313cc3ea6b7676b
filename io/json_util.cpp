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
  // nlohmann reports a byte offset; a person wants line and column.
  auto lineAndColumn = [&](std::size_t end) {
    std::size_t line = 1, column = 1;
    end = std::min(end, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n')
        ++line, column = 1;
      else
        ++column;
    }
    return "line " + std::to_string(line) + " column " + std::to_string(column);
  };
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
    throw FileError(path, lineAndColumn(e.byte == 0 ? 0 : e.byte - 1), "malformed JSON: " + what);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond double's range ("1E400"): nlohmann names the number but not where it is.
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    std::string place;
    if (auto open = what.find('\''), close = what.rfind('\'');
        open != std::string::npos && close > open)
      if (auto at = text.find(what.substr(open + 1, close - open - 1)); at != std::string::npos)
        place = lineAndColumn(at);
    throw FileError(path, place, "malformed JSON: " + what + " (beyond the range of a number)");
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
