#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/file_error.h"
#include "temp_folder.h"

using namespace markerlab;
namespace fs = std::filesystem;

static std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class AtomicFile : public test::TempFolderTest {};

TEST_F(AtomicFile, ReplacesContentAndLeavesNoTemporaryFile) {
  const fs::path target = dir_ / "results.json";
  writeFileAtomically(target, "first");
  writeFileAtomically(target, "second, longer");
  EXPECT_EQ(slurp(target), "second, longer");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFile, MissingFolderIsAnErrorNamingThePath) {
  const fs::path target = dir_ / "markerlab_no_such_folder" / "x.json";
  try {
    writeFileAtomically(target, "x");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("markerlab_no_such_folder"), std::string::npos);
  }
}
