#pragma once
// CSV for tables that people open in a spreadsheet (RFC 4180): a field that holds a comma,
// a double quote or a line break is wrapped in double quotes with its quotes doubled, so that
// an actor named "Ada, take 2" stays one cell. Rows end in "\n".
#include <initializer_list>
#include <string>
#include <string_view>

namespace markerlab {

// `text` as one field: as it is, or quoted when it must be.
std::string csvField(std::string_view text);

// `value` with at most 6 significant digits ("0.4", "0.333333", "1.23457e+08"), without the
// rounding noise of 17 digits; locale-independent. results.json keeps every bit.
std::string csvNumber(double value);

// The fields, each through csvField, joined by commas and ended by "\n".
std::string csvRow(std::initializer_list<std::string_view> fields);

}  // namespace markerlab
