// Field splitting and strict number parsing/formatting for the text formats.
#include "liegraph/datasets/internal/text_fields.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace liegraph {
namespace {

bool IsSeparator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Drops one leading '+' when a digit or '.' follows (from_chars rejects it).
std::string_view StripPlus(std::string_view field) {
  if (field.size() >= 2 && field[0] == '+' && field[1] != '+' &&
      field[1] != '-')
    field.remove_prefix(1);
  return field;
}

}  // namespace

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  SplitFields(line, &fields);
  return fields;
}

void SplitFields(std::string_view line,
                 std::vector<std::string_view>* fields_out) {
  std::vector<std::string_view>& fields = *fields_out;
  fields.clear();
  const size_t comment = line.find('#');
  if (comment != std::string_view::npos) line = line.substr(0, comment);
  size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && IsSeparator(line[k])) ++k;
    const size_t begin = k;
    while (k < line.size() && !IsSeparator(line[k])) ++k;
    if (k > begin) fields.push_back(line.substr(begin, k - begin));
  }
}

bool ParseFiniteDouble(std::string_view field, double* value,
                       std::string* reason) {
  field = StripPlus(field);
  double parsed = 0.0;
  const char* end = field.data() + field.size();
  const std::from_chars_result result =
      std::from_chars(field.data(), end, parsed, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range) {
    *reason = "is out of range";
    return false;
  }
  if (result.ec != std::errc() || result.ptr != end) {
    *reason = "is not a number";
    return false;
  }
  if (!std::isfinite(parsed)) {
    *reason = "is not finite";
    return false;
  }
  *value = parsed;
  return true;
}

bool ParseInt64(std::string_view field, int64_t* value, std::string* reason) {
  field = StripPlus(field);
  int64_t parsed = 0;
  const char* end = field.data() + field.size();
  const std::from_chars_result result =
      std::from_chars(field.data(), end, parsed, 10);
  if (result.ec == std::errc::result_out_of_range) {
    *reason = "is out of range";
    return false;
  }
  if (result.ec != std::errc() || result.ptr != end) {
    *reason = "is not an integer";
    return false;
  }
  *value = parsed;
  return true;
}

std::string QuoteForMessage(std::string_view text) {
  constexpr size_t kMaxLength = 40;
  std::string quoted = "'";
  for (size_t k = 0; k < text.size() && k < kMaxLength; ++k) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    quoted += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > kMaxLength) quoted += "...";
  quoted += "'";
  return quoted;
}

void AppendDouble(double value, std::string* out) {
  char buffer[40];
  const std::to_chars_result result = std::to_chars(
      buffer, buffer + sizeof(buffer), value, std::chars_format::general, 17);
  out->append(buffer, result.ptr);
}

void AppendInt64(int64_t value, std::string* out) {
  char buffer[24];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

}  // namespace liegraph
