// Reading lines in bounded memory (LineReader) and what the g2o reader does
// with input that is not a g2o file at all: endless lines, binary files,
// lines across block boundaries, standard input.
#include "liegraph/datasets/internal/line_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <streambuf>
#include <string>
#include <vector>

#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/datasets/internal/graph_equality.h"
#include "test_util.h"

namespace liegraph {
namespace {

using ::testing::ElementsAre;
using testing_util::TempDir;

std::vector<std::string> AllLines(const std::string& text, size_t max_line,
                                  size_t block, Status* status) {
  std::istringstream in(text);
  LineReader reader(in, "t", max_line, block);
  std::vector<std::string> lines;
  std::string_view line;
  while (reader.Next(&line)) lines.emplace_back(line);
  *status = reader.status();
  return lines;
}

TEST(LineReaderTest, SplitsLinesWhateverTheBlockSize) {
  const std::string text = "one\ntwo three\r\n\nlast without newline";
  for (size_t block : {1, 2, 3, 5, 7, 64, 1 << 20}) {
    Status status;
    EXPECT_THAT(AllLines(text, 100, block, &status),
                ElementsAre("one", "two three\r", "", "last without newline"))
        << "block " << block;
    EXPECT_TRUE(status.ok());
  }
  Status status;
  EXPECT_THAT(AllLines("a\n", 100, 1, &status), ElementsAre("a"));
  EXPECT_TRUE(AllLines("", 100, 4, &status).empty());
  EXPECT_TRUE(status.ok());
}

TEST(LineReaderTest, CapsTheLengthOfALineAtItsLine) {
  for (size_t block : {3, 4, 64}) {
    Status status;
    // 10 bytes is the cap: accepted; 11 is over.
    EXPECT_THAT(AllLines("ok\n0123456789\n", 10, block, &status),
                ElementsAre("ok", "0123456789"));
    EXPECT_TRUE(status.ok());
    const std::vector<std::string> lines =
        AllLines("ok\nfine\n01234567890\nnever", 10, block, &status);
    EXPECT_THAT(lines, ElementsAre("ok", "fine"));
    EXPECT_EQ(status.message(), "t:3: line longer than 10 bytes");
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  }
}

TEST(LineReaderTest, RefusesWhatIsNotTextInTheFirstBlock) {
  const std::string bad[] = {
      std::string("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n\0", 33),
      "abc\x01\n",
      "# caf\xe9\n",  // Latin-1, not UTF-8
      "\xff\xfe"
      "V\0E\0",
      "\xc0\x80",      // overlong NUL
      "\xed\xa0\x80",  // a UTF-16 surrogate
      "\x7f"
      "ELF"};
  for (const std::string& text : bad) {
    Status status;
    EXPECT_TRUE(AllLines(text, 100, 64, &status).empty()) << text;
    EXPECT_EQ(status.message(), "t: not a text file") << text;
  }
  // UTF-8 comments, tabs, form feeds and CRLF are text; so is a sequence cut
  // by the end of the first block.
  Status status;
  EXPECT_THAT(AllLines("# café ✓ 𝛚\t\f\r\nx", 100, 64, &status),
              ElementsAre("# café ✓ 𝛚\t\f\r", "x"));
  EXPECT_TRUE(status.ok());
  EXPECT_THAT(AllLines("ab\xc3\xa9", 100, 3, &status),
              ElementsAre("ab\xc3\xa9"));
  EXPECT_TRUE(status.ok()) << status.message();
}

// An input that never ends and has no newline: 'a' for ever, counting what
// was read.
class EndlessLine : public std::streambuf {
 public:
  EndlessLine() : block_(1 << 16, 'a') {}
  size_t consumed() const { return consumed_; }

 protected:
  int_type underflow() override {
    consumed_ += block_.size();
    setg(block_.data(), block_.data(), block_.data() + block_.size());
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::string block_;
  size_t consumed_ = 0;
};

TEST(LineReaderTest, AnEndlessLineIsRefusedAfterTheCap) {
  EndlessLine endless;
  std::istream in(&endless);
  PoseGraph graph;
  const Status status = ParseG2o(in, "<stdin>", &graph);
  EXPECT_EQ(status.message(), "<stdin>:1: line longer than 1048576 bytes");
  // It stopped reading one block after the cap: memory stays bounded.
  EXPECT_LE(endless.consumed(), kMaxLineBytes + (size_t{3} << 20));
}

TEST(G2oReadHardeningTest, LinesAcrossBlockBoundariesReadExactly) {
  // A graph whose file is several MiB: lines cross the 1 MiB blocks.
  GenerateOptions options;
  options.shape = GeneratorShape::kTorus;
  options.poses = 8000;
  GeneratedGraph generated;
  ASSERT_TRUE(Generate(options, &generated).ok());
  const std::string text = FormatG2o(generated.graph);
  ASSERT_GT(text.size(), size_t{3} << 20);
  std::istringstream in(text);
  PoseGraph read;
  ASSERT_TRUE(ParseG2o(in, "torus.g2o", &read).ok());
  EXPECT_EQ(FirstDifference(read, generated.graph), "");
}

TEST(G2oReadHardeningTest, BinaryAndOverlongFilesGiveOneLine) {
  TempDir dir;
  testing_util::WriteText(dir.File("binary.g2o"),
                          std::string("\x7f"
                                      "ELF\x02\x01\x01\0\0\0",
                                      10));
  PoseGraph graph;
  EXPECT_EQ(ReadG2o(dir.File("binary.g2o"), &graph).message(),
            dir.File("binary.g2o") + ": not a text file");
  testing_util::WriteText(dir.File("long.g2o"),
                          testing_util::MinimalGraph() +
                              std::string(kMaxLineBytes + 1, ' ') + "\n");
  EXPECT_EQ(ReadG2o(dir.File("long.g2o"), &graph).message(),
            dir.File("long.g2o") + ":4: line longer than 1048576 bytes");
}

}  // namespace
}  // namespace liegraph
