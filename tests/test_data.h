#pragma once
// Where the shared test data lives: $MARKERLAB_DATA, else ../shared/data beside the checkout.
// Tests that need it skip with a message on a machine without it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace markerlab::test {

inline std::optional<std::filesystem::path> dataDir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("MARKERLAB_DATA"); env && *env) {
    if (fs::is_directory(env)) return fs::path(env);
    return std::nullopt;
  }
  const fs::path beside = fs::path(MARKERLAB_SOURCE_DIR) / ".." / "shared" / "data";
  if (fs::is_directory(beside)) return fs::canonical(beside);
  return std::nullopt;
}

}  // namespace markerlab::test

// Skips the current test when the shared data is absent; defines `data` (a path) otherwise.
#define MARKERLAB_REQUIRE_DATA(data)                                         \
  const auto data##Opt = ::markerlab::test::dataDir();                       \
  if (!data##Opt)                                                            \
    GTEST_SKIP() << "shared test data not found (set MARKERLAB_DATA or put " \
                    "it at ../shared/data)";                                 \
  const std::filesystem::path data = *data##Opt
