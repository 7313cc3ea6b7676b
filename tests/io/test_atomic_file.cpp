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

// Written piece by piece, the file holds the pieces in order; a writer that fails half way
// leaves the target as it was and no temporary file (a take C3D cannot hold, a full disk).
TEST_F(AtomicFile, PiecesInOrderAndAFailedWriterLeavesTheTarget) {
  const fs::path target = dir_ / "take.trc";
  writeFileAtomically(target, [](std::ostream& out) {
    for (int piece = 0; piece < 3; ++piece) out << "piece " << piece << "\n";
  });
  EXPECT_EQ(slurp(target), "piece 0\npiece 1\npiece 2\n");
  EXPECT_THROW(writeFileAtomically(target,
                                   [&target](std::ostream& out) {
                                     out << "half of a new take";
                                     throw FileError(target, "", "cannot write it");
                                   }),
               FileError);
  EXPECT_EQ(slurp(target), "piece 0\npiece 1\npiece 2\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}
