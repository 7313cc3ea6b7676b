#pragma once
// Every file MarkerLab writes goes to a temporary file beside the target and is renamed into
// place, so a crash, a full disk or a cancel never leaves a half-written result behind.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace markerlab {

// Throws FileError when the folder cannot be written or the rename fails.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

// The same with the contents written piece by piece into the temporary file by `write` (a
// long take's text need not be held whole). An exception from `write` removes the temporary
// file and is passed on; the target is left as it was.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write);

// `head`, then the text of rows 0 .. rows - 1 that `row(r, text)` appends, written as above a
// few MiB at a time (a long take's text is never held whole).
void writeRowsAtomically(const std::filesystem::path& path, std::string head, long long rows,
                         const std::function<void(long long row, std::string& text)>& row);

// `folder / name`, the folder created if needed; throws FileError when it cannot be, or when
// the file exists and `overwrite` is false (nothing is replaced by surprise).
std::filesystem::path outputFileIn(const std::filesystem::path& folder, std::string_view name,
                                   bool overwrite);

}  // namespace markerlab
