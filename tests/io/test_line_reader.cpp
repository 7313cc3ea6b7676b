// The text readers' lines (io/text_util LineReader), read a piece at a time: the lines an editor
// shows, numbered as it numbers them, whatever the size of the pieces, with "\r\n" and "\n"
// ends, a byte order mark, empty lines, a last line without an end and lines longer than a
// piece; the expected lines are written out by hand.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/file_error.h"
#include "io/text_util.h"
#include "temp_folder.h"

using namespace markerlab;

namespace {

class LineReaderTest : public test::TempFolderTest {
 protected:
  std::vector<std::string> linesOf(const std::string& text, std::size_t piece,
                                   bool* empty = nullptr) {
    text_util::LineReader reader(write("t.txt", text), "text", piece);
    if (empty) *empty = reader.fileEmpty();
    std::vector<std::string> lines;
    std::string_view line;
    while (reader.next(line)) {
      lines.emplace_back(line);
      EXPECT_EQ(reader.lineNumber(), lines.size());
    }
    EXPECT_EQ(reader.lineNumber(), lines.size());
    EXPECT_FALSE(reader.next(line));  // and stays at the end
    return lines;
  }
};

using Lines = std::vector<std::string>;

}  // namespace

TEST_F(LineReaderTest, LinesAsAnEditorShowsThemInPiecesOfAnySize) {
  const std::string longLine(37, 'x');
  const std::pair<std::string, Lines> cases[] = {
      {"a,b\nc,d\n", {"a,b", "c,d"}},
      {"a,b\r\nc,d", {"a,b", "c,d"}},
      {"\xEF\xBB\xBF" "frame,M_X\r\n0,1\r\n", {"frame,M_X", "0,1"}},
      {"a\n\n\nb\n", {"a", "", "", "b"}},
      {"\n", {""}},
      {"\r\n\r\n", {"", ""}},
      {"one", {"one"}},
      {"a\r", {"a"}},
      {longLine + "\r\n" + longLine + "y", {longLine, longLine + "y"}},
      {"\xEF\xBB\xBF", {}},
  };
  for (std::size_t piece : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{5},
                            std::size_t{1} << 20})
    for (const auto& [text, expected] : cases) {
      bool empty = true;
      EXPECT_EQ(linesOf(text, piece, &empty), expected) << piece << " '" << text << "'";
      EXPECT_FALSE(empty);
    }
}

TEST_F(LineReaderTest, AnEmptyFileHasNoLinesAndAMissingOneIsNamed) {
  bool empty = false;
  EXPECT_TRUE(linesOf("", 4, &empty).empty());
  EXPECT_TRUE(empty);
  try {
    text_util::LineReader reader(dir_ / "gone.trc", "TRC");
    FAIL() << "no error for a missing file";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.trc: no such file"), std::string::npos) << e.what();
  }
}
