// Tokenising one line of a text format: whitespace-separated fields with '#'
// comments, and strict number parsing (the whole field must be a number;
// "1.0abc", "nan", "inf", hex and out-of-range values are rejected).
#ifndef LIEGRAPH_DATASETS_INTERNAL_TEXT_FIELDS_H_
#define LIEGRAPH_DATASETS_INTERNAL_TEXT_FIELDS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace liegraph {

// The fields of `line`, split at runs of spaces, tabs, CR, VT and FF; the
// text from the first '#' on is a comment and ignored. The second form
// reuses *fields' storage (one allocation per file, not per line).
std::vector<std::string_view> SplitFields(std::string_view line);
void SplitFields(std::string_view line, std::vector<std::string_view>* fields);

// Parses the whole of `field` as a finite double (an optional leading '+'
// is accepted). On failure returns false and sets *reason to e.g.
// "is not a number", "is not finite" or "is out of range".
bool ParseFiniteDouble(std::string_view field, double* value,
                       std::string* reason);

// Parses the whole of `field` as a decimal 64-bit integer.
bool ParseInt64(std::string_view field, int64_t* value, std::string* reason);

// `text` quoted for an error message: at most 40 characters, non-printable
// bytes shown as '?'.
std::string QuoteForMessage(std::string_view text);

// Formats a double with 17 significant digits (like %.17g, but independent
// of the C locale), so that parsing it back gives the same double.
void AppendDouble(double value, std::string* out);
void AppendInt64(int64_t value, std::string* out);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_TEXT_FIELDS_H_
