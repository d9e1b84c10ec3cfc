// A flat JSON object written key by key, in insertion order (the tools'
// --summary_json). Non-finite numbers are written as null.
#ifndef LIEGRAPH_TOOLS_JSON_OBJECT_H_
#define LIEGRAPH_TOOLS_JSON_OBJECT_H_

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace liegraph {

class JsonObject {
 public:
  void Add(std::string_view key, std::string_view value) {
    Raw(key, Quoted(value));
  }
  void Add(std::string_view key, const char* value) {
    Add(key, std::string_view(value));
  }
  void Add(std::string_view key, double value) {
    Raw(key, Number(value, "%.17g"));
  }
  void Add(std::string_view key, int value) { Raw(key, std::to_string(value)); }
  void Add(std::string_view key, bool value) {
    Raw(key, value ? "true" : "false");
  }
  // An array of rows of numbers (10 significant digits), one row a line.
  void AddRows(std::string_view key,
               const std::vector<std::vector<double>>& rows) {
    std::string text = "[";
    for (size_t r = 0; r < rows.size(); ++r) {
      text += r ? ",\n    [" : "\n    [";
      for (size_t c = 0; c < rows[r].size(); ++c)
        text += (c ? ", " : "") + Number(rows[r][c], "%.10g");
      text += "]";
    }
    Raw(key, text + "]");
  }
  std::string str() const { return "{\n" + body_ + "\n}\n"; }

 private:
  static std::string Number(double value, const char* format) {
    if (!std::isfinite(value)) return "null";
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), format, value);
    return buffer;
  }
  static std::string Quoted(std::string_view s) {
    std::string out = "\"";
    for (const char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
        out += buffer;
      } else {
        out += c;
      }
    }
    return out + "\"";
  }
  void Raw(std::string_view key, const std::string& value) {
    body_ += (body_.empty() ? "  " : ",\n  ") + Quoted(key) + ": " + value;
  }
  std::string body_;
};

}  // namespace liegraph

#endif  // LIEGRAPH_TOOLS_JSON_OBJECT_H_
