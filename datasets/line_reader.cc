// LineReader: blocks (1 MiB), lines found with memchr, a line that crosses
// a block boundary assembled (up to the cap) in a string of its own.
#include "liegraph/datasets/internal/line_reader.h"

#include <cstring>
#include <limits>

namespace liegraph {
namespace {

// Whether `bytes` look like text: no NUL, no control characters but tab,
// line feed, vertical tab, form feed and carriage return, and valid UTF-8
// (a sequence cut by the end of the block is allowed).
bool LooksLikeText(const char* bytes, size_t size) {
  size_t k = 0;
  while (k < size) {
    const unsigned char c = static_cast<unsigned char>(bytes[k]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' &&
          c != '\r')
        return false;
      if (c == 0x7f) return false;
      ++k;
      continue;
    }
    // The length of the sequence from its lead byte (RFC 3629).
    size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;  // range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) low = 0xa0;
      if (c == 0xed) high = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) low = 0x90;
      if (c == 0xf4) high = 0x8f;
    } else {
      return false;
    }
    for (size_t j = 1; j < length; ++j) {
      if (k + j >= size) return true;  // cut by the end of the block
      const unsigned char next = static_cast<unsigned char>(bytes[k + j]);
      const unsigned char lo = j == 1 ? low : 0x80;
      const unsigned char hi = j == 1 ? high : 0xbf;
      if (next < lo || next > hi) return false;
    }
    k += length;
  }
  return true;
}

}  // namespace

LineReader::LineReader(std::istream& in, std::string name,
                       size_t max_line_bytes, size_t block_bytes)
    : in_(in),
      name_(std::move(name)),
      max_line_bytes_(max_line_bytes),
      block_bytes_(block_bytes) {}

bool LineReader::Fail(Status status) {
  status_ = std::move(status);
  done_ = true;
  return false;
}

bool LineReader::Fill() {
  if (buffer_.empty()) buffer_.resize(block_bytes_);
  in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  begin_ = 0;
  end_ = static_cast<size_t>(in_.gcount());
  bytes_read_ += end_;
  if (in_.bad())
    return Fail(InvalidInputError(name_ + ": cannot read: input error"));
  if (first_block_ && end_ > 0) {
    first_block_ = false;
    if (!LooksLikeText(buffer_.data(), end_))
      return Fail(InvalidInputError(name_ + ": not a text file"));
  }
  return end_ > 0;
}

bool LineReader::Next(std::string_view* line) {
  if (done_) return false;
  if (line_number_ == std::numeric_limits<int>::max())
    return Fail(InvalidInputError(name_ + ": too many lines"));
  pending_.clear();
  bool in_pending = false;
  for (;;) {
    if (begin_ == end_ && !Fill()) {
      if (!status_.ok()) return false;
      done_ = true;  // the end: a last line without '\n', or none
      if (!in_pending) return false;
      ++line_number_;
      *line = pending_;
      return true;
    }
    const char* start = buffer_.data() + begin_;
    const size_t available = end_ - begin_;
    const void* newline = std::memchr(start, '\n', available);
    const size_t length =
        newline == nullptr
            ? available
            : static_cast<size_t>(static_cast<const char*>(newline) - start);
    if (pending_.size() + length > max_line_bytes_) {
      ++line_number_;
      return Fail(InvalidInputError(
          name_ + ":" + std::to_string(line_number_) + ": line longer than " +
          std::to_string(max_line_bytes_) + " bytes"));
    }
    if (newline != nullptr && !in_pending) {  // the common case: no copy
      begin_ += length + 1;
      ++line_number_;
      *line = std::string_view(start, length);
      return true;
    }
    pending_.append(start, length);
    in_pending = true;
    begin_ += length;
    if (newline != nullptr) {
      ++begin_;
      ++line_number_;
      *line = pending_;
      return true;
    }
  }
}

}  // namespace liegraph
