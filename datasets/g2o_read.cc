// Reading g2o pose graphs, 3-D and planar: ParseAnyG2o, ReadAnyG2o and the
// one-dimension ParseG2o/ReadG2o (rules in g2o.h).
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "liegraph/core/graph_algorithms.h"
#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/internal/line_reader.h"
#include "liegraph/datasets/internal/text_fields.h"
#include "liegraph/datasets/internal/upper_triangle.h"

namespace liegraph {
namespace {

constexpr std::string_view kVertexTag = "VERTEX_SE3:QUAT";
constexpr std::string_view kEdgeTag = "EDGE_SE3:QUAT";
constexpr std::string_view kVertex2Tag = "VERTEX_SE2";
constexpr std::string_view kEdge2Tag = "EDGE_SE2";
constexpr std::string_view kFixTag = "FIX";
constexpr int kVertexValues = 8;   // id + pose
constexpr int kEdgeValues = 30;    // i j + pose + 21 information entries
constexpr int kVertex2Values = 4;  // id x y θ
constexpr int kEdge2Values = 11;   // i j x y θ + 6 information entries
constexpr double kNormWarning = 1e-6;
constexpr double kMinimumNorm = 1e-12;
constexpr int kMaxWarningsPerKind = 10;

const char* const kPoseFieldNames[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
const char* const kPose2FieldNames[3] = {"x", "y", "theta"};

std::string ShortNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                    std::chars_format::general, 9);
  return std::string(buffer, result.ptr);
}

// The name of information entry k of the upper triangle of an n×n
// matrix, e.g. "I(0,3)".
std::string InformationFieldName(int k, int n) {
  int row = 0;
  while (k >= n - row) {
    k -= n - row;
    ++row;
  }
  return "I(" + std::to_string(row) + "," + std::to_string(row + k) + ")";
}

// max|c|·sqrt(Σ(c/max|c|)²): no overflow for huge finite coordinates.
double QuaternionNorm(const Eigen::Quaterniond& q) {
  const double largest = q.coeffs().cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return 0.0;
  return largest * (q.coeffs() / largest).norm();
}

class G2oParser {
 public:
  explicit G2oParser(const std::string& name)
      : name_(name), builder_(name), builder2_(name) {}

  Status ParseLine(std::string_view text, int line) {
    SplitFields(text, &fields_);
    const std::vector<std::string_view>& fields = fields_;
    if (fields.empty()) return Status::Ok();
    const std::string_view tag = fields[0];
    if (tag == kVertexTag || tag == kEdgeTag || tag == kVertex2Tag ||
        tag == kEdge2Tag) {
      const Status status = CheckDimension(tag, line);
      if (!status.ok()) return status;
    }
    if (tag == kVertexTag) return ParseVertex(fields, line);
    if (tag == kEdgeTag) return ParseEdge(fields, line);
    if (tag == kVertex2Tag) return ParseVertex2(fields, line);
    if (tag == kEdge2Tag) return ParseEdge2(fields, line);
    if (tag == kFixTag) return ParseFix(fields, line);
    CountUnknownTag(tag, line);
    return Status::Ok();
  }

  // Resolves references and checks the whole graph; fills *graph only on
  // success. *report gets the warnings in either case.
  Status Finish(AnyPoseGraph* graph, G2oReadReport* report) {
    AnyPoseGraph parsed;
    Status status;
    if (dimension_ == 0) {
      status = InvalidInputError(
          name_ + ": no vertices or edges (" + std::string(kVertexTag) + " / " +
          std::string(kEdgeTag) + " or " + std::string(kVertex2Tag) + " / " +
          std::string(kEdge2Tag) + " lines)");
    } else if (dimension_ == 3) {
      status = CheckGraph(&builder_, kVertexTag, kEdgeTag, &parsed.graph3d);
    } else {
      status = CheckGraph(&builder2_, kVertex2Tag, kEdge2Tag, &parsed.graph2d);
    }
    parsed.dimension = dimension_;
    FinishWarnings();
    report->warnings = std::move(warnings_);
    report->information_not_positive_definite = not_positive_definite_;
    report->components = components_;
    report->implied_vertices = implied_vertices_;
    if (status.ok()) *graph = std::move(parsed);
    return status;
  }

 private:
  // A file holds one dimension: the first vertex or edge line sets it.
  Status CheckDimension(std::string_view tag, int line) {
    const int dimension = (tag == kVertexTag || tag == kEdgeTag) ? 3 : 2;
    if (dimension_ == 0) {
      dimension_ = dimension;
      dimension_tag_ = std::string(tag);
      dimension_line_ = line;
      return Status::Ok();
    }
    if (dimension == dimension_) return Status::Ok();
    return ErrorAt(line, std::string(tag) + " in a " +
                             (dimension_ == 3 ? "3-D" : "planar") +
                             " file (line " + std::to_string(dimension_line_) +
                             " is " + dimension_tag_ +
                             "): a file holds poses of one dimension");
  }

  std::string At(int line) const {
    return name_ + ":" + std::to_string(line) + ": ";
  }
  Status ErrorAt(int line, const std::string& reason) const {
    return InvalidInputError(At(line) + reason);
  }

  Status ParseId(std::string_view field, const char* what, int line,
                 int64_t* id) const {
    std::string reason;
    if (ParseInt64(field, id, &reason)) return Status::Ok();
    return ErrorAt(
        line, std::string(what) + " " + QuoteForMessage(field) + " " + reason);
  }

  // `name_of_field` is called only on error (names are built lazily).
  template <typename FieldName>
  Status ParseNumber(std::string_view field, const FieldName& name_of_field,
                     int line, double* value) const {
    std::string reason;
    if (ParseFiniteDouble(field, value, &reason)) return Status::Ok();
    return ErrorAt(line, "field " + std::string(name_of_field()) + " (" +
                             QuoteForMessage(field) + ") " + reason);
  }

  // Parses x y z qx qy qz qw from fields[first, first + 7).
  Status ParsePose(const std::vector<std::string_view>& fields, size_t first,
                   int line, SE3d* pose) {
    double values[7];
    for (int k = 0; k < 7; ++k) {
      Status status = ParseNumber(
          fields[first + k], [k] { return kPoseFieldNames[k]; }, line,
          &values[k]);
      if (!status.ok()) return status;
    }
    const Eigen::Quaterniond q(values[6], values[3], values[4], values[5]);
    const double norm = QuaternionNorm(q);
    if (norm < kMinimumNorm)
      return ErrorAt(
          line, "quaternion norm " + ShortNumber(norm) + " is below 1e-12");
    if (std::abs(norm - 1.0) > kNormWarning) {
      if (quaternion_warnings_ < kMaxWarningsPerKind)
        warnings_.push_back(At(line) + "quaternion norm " + ShortNumber(norm) +
                            " is not 1; normalised");
      ++quaternion_warnings_;
    }
    *pose = SE3d(q, Eigen::Vector3d(values[0], values[1], values[2]));
    return Status::Ok();
  }

  Status ParseVertex(const std::vector<std::string_view>& fields, int line) {
    if (fields.size() != kVertexValues + 1)
      return ErrorAt(line, std::string(kVertexTag) + " needs " +
                               std::to_string(kVertexValues) +
                               " values after the tag (id x y z qx qy qz "
                               "qw), found " +
                               std::to_string(fields.size() - 1));
    int64_t id = 0;
    SE3d pose;
    Status status = ParseId(fields[1], "vertex id", line, &id);
    if (status.ok()) status = ParsePose(fields, 2, line, &pose);
    if (status.ok()) status = builder_.AddVertex(id, pose, line);
    return status;
  }

  Status ParseEdge(const std::vector<std::string_view>& fields, int line) {
    if (fields.size() != kEdgeValues + 1)
      return ErrorAt(line, std::string(kEdgeTag) + " needs " +
                               std::to_string(kEdgeValues) +
                               " values after the tag (i j x y z qx qy qz qw "
                               "and 21 information entries), found " +
                               std::to_string(fields.size() - 1));
    int64_t from = 0, to = 0;
    SE3d measurement;
    Status status = ParseId(fields[1], "edge vertex id", line, &from);
    if (status.ok()) status = ParseId(fields[2], "edge vertex id", line, &to);
    if (status.ok()) status = ParsePose(fields, 3, line, &measurement);
    if (!status.ok()) return status;
    std::array<double, kUpperTriangleSize> upper{};
    for (int k = 0; k < kUpperTriangleSize; ++k) {
      status = ParseNumber(
          fields[10 + k], [k] { return InformationFieldName(k, 6); }, line,
          &upper[k]);
      if (!status.ok()) return status;
    }
    return builder_.AddEdge(from, to, measurement,
                            InformationFromUpperTriangle<6>(upper), line);
  }

  // Parses x y θ from fields[first, first + 3).
  Status ParsePose2(const std::vector<std::string_view>& fields, size_t first,
                    int line, SE2d* pose) const {
    double values[3];
    for (int k = 0; k < 3; ++k) {
      Status status = ParseNumber(
          fields[first + k], [k] { return kPose2FieldNames[k]; }, line,
          &values[k]);
      if (!status.ok()) return status;
    }
    *pose = SE2d(values[2], Eigen::Vector2d(values[0], values[1]));
    return Status::Ok();
  }

  Status ParseVertex2(const std::vector<std::string_view>& fields, int line) {
    if (fields.size() != kVertex2Values + 1)
      return ErrorAt(line, std::string(kVertex2Tag) + " needs " +
                               std::to_string(kVertex2Values) +
                               " values after the tag (id x y theta), found " +
                               std::to_string(fields.size() - 1));
    int64_t id = 0;
    SE2d pose;
    Status status = ParseId(fields[1], "vertex id", line, &id);
    if (status.ok()) status = ParsePose2(fields, 2, line, &pose);
    if (status.ok()) status = builder2_.AddVertex(id, pose, line);
    return status;
  }

  Status ParseEdge2(const std::vector<std::string_view>& fields, int line) {
    if (fields.size() != kEdge2Values + 1)
      return ErrorAt(line, std::string(kEdge2Tag) + " needs " +
                               std::to_string(kEdge2Values) +
                               " values after the tag (i j x y theta and 6 "
                               "information entries), found " +
                               std::to_string(fields.size() - 1));
    int64_t from = 0, to = 0;
    SE2d measurement;
    Status status = ParseId(fields[1], "edge vertex id", line, &from);
    if (status.ok()) status = ParseId(fields[2], "edge vertex id", line, &to);
    if (status.ok()) status = ParsePose2(fields, 3, line, &measurement);
    if (!status.ok()) return status;
    std::array<double, kUpperTriangleSizeOf<3>> upper{};
    for (int k = 0; k < kUpperTriangleSizeOf<3>; ++k) {
      status = ParseNumber(
          fields[6 + k], [k] { return InformationFieldName(k, 3); }, line,
          &upper[k]);
      if (!status.ok()) return status;
    }
    return builder2_.AddEdge(from, to, measurement,
                             InformationFromUpperTriangle<3>(upper), line);
  }

  Status ParseFix(const std::vector<std::string_view>& fields, int line) {
    if (fields.size() < 2)
      return ErrorAt(line, "FIX needs at least one vertex id");
    for (size_t k = 1; k < fields.size(); ++k) {
      int64_t id = 0;
      Status status = ParseId(fields[k], "FIX id", line, &id);
      if (!status.ok()) return status;
      fixes_.emplace_back(id, line);
    }
    return Status::Ok();
  }

  void CountUnknownTag(std::string_view tag, int line) {
    const std::string key(tag);
    const auto found = unknown_tag_position_.find(key);
    if (found != unknown_tag_position_.end()) {
      ++unknown_tags_[found->second].count;
      return;
    }
    unknown_tag_position_.emplace(key, unknown_tags_.size());
    unknown_tags_.push_back({key, 1, line});
  }

  // Edge-only files (no vertex lines) get their vertices from the edges,
  // at the identity.
  template <typename Group>
  Status CheckGraph(BasicPoseGraphBuilder<Group>* builder,
                    std::string_view vertex_tag, std::string_view edge_tag,
                    BasicPoseGraph<Group>* graph) {
    if (builder->num_edges() == 0)
      return InvalidInputError(name_ + ": no " + std::string(edge_tag) +
                               " edges");
    if (builder->num_vertices() == 0) builder->ImplyMissingVertices();
    for (const auto& [id, line] : fixes_) builder->Fix(id, line);
    const Status status = builder->Build(graph);
    if (!status.ok()) return status;
    implied_vertices_ = graph->implied_vertices();
    if (implied_vertices_ > 0)
      warnings_.push_back(name_ + ": no " + std::string(vertex_tag) +
                          " lines: " + std::to_string(implied_vertices_) +
                          " vertices implied by the edges (no initial guess)");
    for (const auto& edge : graph->edges()) {
      if (edge.information_positive_definite) continue;
      if (not_positive_definite_++ == 0)
        first_not_positive_definite_ = edge.line;
    }
    components_ = ConnectedComponents(graph->topology());
    return Status::Ok();
  }

  void FinishWarnings() {
    if (quaternion_warnings_ > kMaxWarningsPerKind)
      warnings_.push_back(
          name_ + ": " +
          std::to_string(quaternion_warnings_ - kMaxWarningsPerKind) +
          " more non-unit quaternions normalised (warnings omitted)");
    for (const UnknownTag& unknown : unknown_tags_)
      warnings_.push_back(name_ + ": " + std::to_string(unknown.count) +
                          (unknown.count == 1 ? " line" : " lines") +
                          " with unknown tag " + QuoteForMessage(unknown.tag) +
                          " skipped (first at line " +
                          std::to_string(unknown.first_line) + ")");
    if (not_positive_definite_ > 0)
      warnings_.push_back(
          name_ + ": " + std::to_string(not_positive_definite_) +
          (not_positive_definite_ == 1 ? " edge has" : " edges have") +
          (dimension_ == 3
               ? " a 6x6 information matrix that is not positive definite "
                 "although both 3x3 blocks are"
               : " a 3x3 information matrix that is not positive definite "
                 "although its translation block and angle entry are") +
          " (first at line " + std::to_string(first_not_positive_definite_) +
          ")");
    if (components_ > 1)
      warnings_.push_back(name_ + ": the graph has " +
                          std::to_string(components_) +
                          " connected components");
  }

  struct UnknownTag {
    std::string tag;
    int count = 0;
    int first_line = 0;
  };

  const std::string name_;
  PoseGraphBuilder builder_;
  PoseGraph2DBuilder builder2_;
  int dimension_ = 0;  // 0 until the first vertex or edge line
  std::string dimension_tag_;
  int dimension_line_ = 0;
  std::vector<std::pair<int64_t, int>> fixes_;  // (id, line)
  int implied_vertices_ = 0;
  std::vector<std::string_view> fields_;  // of the line being parsed
  std::vector<UnknownTag> unknown_tags_;  // in order of appearance
  std::unordered_map<std::string, size_t> unknown_tag_position_;
  std::vector<std::string> warnings_;
  int quaternion_warnings_ = 0;
  int not_positive_definite_ = 0;
  int first_not_positive_definite_ = 0;
  int components_ = 0;
};

}  // namespace

Status ParseAnyG2o(std::istream& in, const std::string& name,
                   AnyPoseGraph* graph, G2oReadReport* report,
                   const G2oReadOptions& options, uint64_t total_bytes) {
  G2oParser parser(name);
  LineReader lines(in, name);
  Status status;
  std::string_view text;
  uint64_t reported = 0;
  while (status.ok() && lines.Next(&text)) {
    if (lines.bytes_read() != reported) {  // a new block
      reported = lines.bytes_read();
      if (options.on_progress) options.on_progress(reported, total_bytes);
      if (IsCancelled(options.cancel))
        status = CancelledError(name + ": interrupted while reading");
    }
    if (status.ok()) status = parser.ParseLine(text, lines.line_number());
  }
  if (status.ok()) status = lines.status();
  AnyPoseGraph parsed;
  G2oReadReport found;
  const Status finished = parser.Finish(&parsed, &found);
  if (status.ok()) status = finished;
  if (report != nullptr) *report = std::move(found);
  if (status.ok()) *graph = std::move(parsed);
  return status;
}

Status ReadAnyG2o(const std::string& path, AnyPoseGraph* graph,
                  G2oReadReport* report, const G2oReadOptions& options) {
  if (path == kStandardStream)
    return ParseAnyG2o(std::cin, "<stdin>", graph, report, options);
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored))
    return InvalidInputError(
        path + ": cannot open: " +
        std::error_code(EISDIR, std::generic_category()).message());
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno != 0 ? errno : ENOENT;
    return InvalidInputError(
        path + ": cannot open: " +
        std::error_code(error, std::generic_category()).message());
  }
  std::error_code no_size;
  const uintmax_t size = std::filesystem::file_size(path, no_size);
  return ParseAnyG2o(in, path, graph, report, options,
                     no_size ? 0 : static_cast<uint64_t>(size));
}

namespace {

// The graph of the wanted dimension out of `any`, or the error that says
// the file holds the other one.
Status Take(AnyPoseGraph* any, const std::string& name, PoseGraph* graph) {
  if (any->dimension != 3)
    return InvalidInputError(
        name + ": a planar graph (" + std::string(kVertex2Tag) + "/" +
        std::string(kEdge2Tag) + "), not a 3-D one: read it as a PoseGraph2D");
  *graph = std::move(any->graph3d);
  return Status::Ok();
}
Status Take(AnyPoseGraph* any, const std::string& name, PoseGraph2D* graph) {
  if (any->dimension != 2)
    return InvalidInputError(
        name + ": a 3-D graph (" + std::string(kVertexTag) + "/" +
        std::string(kEdgeTag) + "), not a planar one: read it as a PoseGraph");
  *graph = std::move(any->graph2d);
  return Status::Ok();
}
std::string StreamName(const std::string& path) {
  return path == kStandardStream ? "<stdin>" : path;
}

}  // namespace

Status ParseG2o(std::istream& in, const std::string& name, PoseGraph* graph,
                G2oReadReport* report, const G2oReadOptions& options,
                uint64_t total_bytes) {
  AnyPoseGraph any;
  const Status status =
      ParseAnyG2o(in, name, &any, report, options, total_bytes);
  return status.ok() ? Take(&any, name, graph) : status;
}

Status ParseG2o(std::istream& in, const std::string& name, PoseGraph2D* graph,
                G2oReadReport* report, const G2oReadOptions& options,
                uint64_t total_bytes) {
  AnyPoseGraph any;
  const Status status =
      ParseAnyG2o(in, name, &any, report, options, total_bytes);
  return status.ok() ? Take(&any, name, graph) : status;
}

Status ReadG2o(const std::string& path, PoseGraph* graph, G2oReadReport* report,
               const G2oReadOptions& options) {
  AnyPoseGraph any;
  const Status status = ReadAnyG2o(path, &any, report, options);
  return status.ok() ? Take(&any, StreamName(path), graph) : status;
}

Status ReadG2o(const std::string& path, PoseGraph2D* graph,
               G2oReadReport* report, const G2oReadOptions& options) {
  AnyPoseGraph any;
  const Status status = ReadAnyG2o(path, &any, report, options);
  return status.ok() ? Take(&any, StreamName(path), graph) : status;
}

}  // namespace liegraph
