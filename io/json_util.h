#pragma once
// Reading JSON files with errors that name the file, the line and column, and the field.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace markerlab::json_util {

using Json = nlohmann::ordered_json;  // ordered: shape order and marker order as written

// Parses the file; a syntax error becomes FileError "line L column C: ...".
Json readJsonFile(const std::filesystem::path& path);

// Checks "format" and "version" of a MarkerLab file.
void requireFormat(const Json& j, const std::filesystem::path& path, const std::string& format);

// Typed access to a field; a missing or mistyped field is a FileError naming `place.key` and
// what was expected.
const Json& field(const Json& object, const std::string& key, const std::filesystem::path& path,
                  const std::string& place);
std::string stringField(const Json& object, const std::string& key,
                        const std::filesystem::path& path, const std::string& place);
long long integerField(const Json& object, const std::string& key,
                       const std::filesystem::path& path, const std::string& place);
std::string describeType(const Json& j);

}  // namespace markerlab::json_util
