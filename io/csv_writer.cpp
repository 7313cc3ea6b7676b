#include "io/csv_writer.h"

#include <charconv>

namespace markerlab {

std::string csvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string csvNumber(double value) {
  char buffer[32];  // "-1.23457e-308" and the like fit many times over
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 6);
  return std::string(buffer, end);
}

std::string csvRow(std::initializer_list<std::string_view> fields) {
  std::string row;
  bool first = true;
  for (std::string_view field : fields) {
    if (!first) row += ',';
    first = false;
    row += csvField(field);
  }
  row += '\n';
  return row;
}

}  // namespace markerlab
