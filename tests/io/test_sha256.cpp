// The study's hash in results.json is SHA-256 as sha256sum prints it, checked against the
// standard's vectors and sha256sum's output at the lengths where the padding takes a second
// block (55/56 bytes) or the data fills whole blocks (64, 120).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "io/file_error.h"
#include "io/sha256.h"
#include "temp_folder.h"

using namespace markerlab;
namespace fs = std::filesystem;

TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, EveryPaddingCaseAsSha256sumGivesIt) {
  const std::pair<int, const char*> expected[] = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {65, "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0"},
      {119, "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"}};
  for (const auto& [length, hex] : expected)
    EXPECT_EQ(sha256Hex(std::string(length, 'a')), hex) << length << " bytes";
}

namespace {

// 3 MiB and 37 bytes: byte i is (7 i + 3) mod 251, so that no block repeats another.
std::string threeMegabytes() {
  std::string bytes(3 * 1024 * 1024 + 37, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 7 + 3) % 251);
  return bytes;
}

// What sha256sum printed for a file of those bytes.
constexpr const char* kThreeMegabytesSha256 =
    "86405be98049b2bad97408bfde600443403c7d743420312d0985ee4567cf6709";

}  // namespace

// Given in pieces of any size (none, fewer than a block, a block and a bit, a MiB and a bit),
// the hash is that of the bytes at once.
TEST(Sha256, InPiecesAsAtOnce) {
  const std::string bytes = threeMegabytes();
  EXPECT_EQ(sha256Hex(bytes), kThreeMegabytesSha256);
  for (std::size_t piece : {std::size_t{1}, std::size_t{63}, std::size_t{65}, std::size_t{1000},
                            (std::size_t{1} << 20) + 7}) {
    Sha256 hash;
    hash.update(nullptr, 0);
    for (std::size_t at = 0; at < bytes.size(); at += piece)
      hash.update(reinterpret_cast<const unsigned char*>(bytes.data()) + at,
                  std::min(piece, bytes.size() - at));
    EXPECT_EQ(hash.hex(), kThreeMegabytesSha256) << piece;
  }
  Sha256 nothing;
  EXPECT_EQ(nothing.hex(), sha256Hex(""));
}

class Sha256File : public test::TempFolderTest {};

// A file of several MiB is hashed through a buffer, a MiB at a time, as sha256sum hashes it.
TEST_F(Sha256File, OfAFileLargerThanTheBuffer) {
  EXPECT_EQ(fileSha256(write("big.study.json", threeMegabytes())), kThreeMegabytesSha256);
}

TEST_F(Sha256File, OfTheFileBytesAndAMissingFileNamed) {
  EXPECT_EQ(fileSha256(write("s.study.json", "abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  try {
    fileSha256(dir_ / "gone.study.json");
    FAIL() << "no error for a missing file";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.study.json: no such file"), std::string::npos)
        << e.what();
  }
}

// The hash of the files a study names: one line "NAME<TAB>HASH<LF>" per file, layout, takes,
// then scans, each file once (the neutral named again as a shape), so that a changed take
// changes it while a file the study does not name does not.
TEST_F(Sha256File, OfTheFilesAStudyNamesEachOnceInItsOrder) {
  const fs::path study = write("s.study.json", R"({"format": "markerlab-study", "version": 1,
    "actors": [{"name": "A", "layout": "a.layout.json", "takes": ["t.csv"],
                "scans": {"neutral": "n.obj", "shapes": {"smile": "n.obj"}}}]})");
  write("a.layout.json", "layout");
  write("t.csv", "take");
  write("n.obj", "scan");
  const std::string expected =
      sha256Hex("a.layout.json\t" + sha256Hex("layout") + "\nt.csv\t" + sha256Hex("take") +
                "\nn.obj\t" + sha256Hex("scan") + "\n");
  EXPECT_EQ(studyFilesSha256(study), expected);
  write("other.csv", "not named");
  EXPECT_EQ(studyFilesSha256(study), expected);
  write("t.csv", "take, edited");
  EXPECT_NE(studyFilesSha256(study), expected);
  fs::remove(dir_ / "n.obj");
  try {
    studyFilesSha256(study);
    FAIL() << "no error for a missing scan";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("n.obj: no such file"), std::string::npos) << e.what();
  }
}
