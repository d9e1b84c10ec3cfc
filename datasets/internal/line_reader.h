// Lines of a text input, read in blocks: memory bounded by the block and
// the longest line allowed, whatever the input (an endless line, a binary
// file). The g2o readers' only way in.
#ifndef LIEGRAPH_DATASETS_INTERNAL_LINE_READER_H_
#define LIEGRAPH_DATASETS_INTERNAL_LINE_READER_H_

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "liegraph/core/status.h"

namespace liegraph {

// The longest line a reader accepts, in bytes (its '\n' not counted): far
// above any real g2o line (an EDGE_SE3:QUAT line is ~400 bytes).
inline constexpr size_t kMaxLineBytes = size_t{1} << 20;

class LineReader {
 public:
  // `name` names the input in messages ("<stdin>" for standard input).
  // Reads `block_bytes` at a time (1 MiB; smaller in tests).
  LineReader(std::istream& in, std::string name,
             size_t max_line_bytes = kMaxLineBytes,
             size_t block_bytes = size_t{1} << 20);

  // The next line, without its '\n' (a trailing '\r' is kept), valid until
  // the next call. False at the end of the input or on an error; then
  // status() says which.
  bool Next(std::string_view* line);
  // 1-based number of the line Next returned last.
  int line_number() const { return line_number_; }
  // Ok at the end of the input; otherwise invalid input: "name: not a text
  // file" (NUL or bytes that are not UTF-8 in the first block), "name:line:
  // line longer than N bytes", "name: cannot read: input error", "name:
  // too many lines".
  const Status& status() const { return status_; }
  // Bytes taken from the input so far (whole blocks: ahead of the lines
  // returned by up to one block).
  uint64_t bytes_read() const { return bytes_read_; }

 private:
  // Reads the next block into buffer_; false at the end or on an error.
  bool Fill();
  bool Fail(Status status);

  std::istream& in_;
  const std::string name_;
  const size_t max_line_bytes_;
  const size_t block_bytes_;
  std::vector<char> buffer_;
  size_t begin_ = 0;     // first unread byte of buffer_
  size_t end_ = 0;       // one past the last byte read into buffer_
  std::string pending_;  // a line that runs over the end of the buffer
  bool first_block_ = true;
  bool done_ = false;
  int line_number_ = 0;
  uint64_t bytes_read_ = 0;
  Status status_;
};

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_LINE_READER_H_
