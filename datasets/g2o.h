// The g2o text format for 3-D pose graphs (VERTEX_SE3:QUAT, EDGE_SE3:QUAT,
// FIX) and planar ones (VERTEX_SE2, EDGE_SE2, FIX), and the TUM trajectory
// format: reading with errors as values that name the file and line, and
// atomic writing.
//
// Reading rules (ParseG2o / ReadG2o):
// - Fields are separated by runs of spaces and tabs; CRLF line ends, blank
//   lines, '#' comments (whole-line or trailing) and a missing final newline
//   are accepted. Ids are any 64-bit integers, in any order.
// - Input that is not text is refused at once: "file: not a text file" for
//   NUL bytes, control characters or bytes that are not UTF-8 in its first
//   MiB; a line longer than kMaxLineBytes (1 MiB) is "file:line: line longer
//   than 1048576 bytes". Reading needs memory for the graph and one block
//   (1 MiB), whatever the input.
// - VERTEX_SE3:QUAT id x y z qx qy qz qw
//   EDGE_SE3:QUAT i j x y z qx qy qz qw I11 I12 … I16 I22 … I66 (the upper
//   triangle of the 6×6 information over [t; vec(q)], row by row)
//   FIX id [id …]
//   VERTEX_SE2 id x y θ
//   EDGE_SE2 i j x y θ I11 I12 I13 I22 I23 I33 (the upper triangle of the
//   3×3 information over [x, y, θ])
// - A file holds one dimension, set by its first vertex or edge line; a
//   line of the other is "file:line: EDGE_SE2 in a 3-D file (line L is
//   VERTEX_SE3:QUAT): a file holds poses of one dimension". ReadAnyG2o
//   reads either; ReadG2o into a PoseGraph (PoseGraph2D) refuses a planar
//   (3-D) file with "file: a planar graph …".
// - Edge-only files (no vertex lines, as CSAIL, manhattan or the KITTI
//   sequences are distributed): the vertices are the ids the edges name,
//   in increasing order, at the identity; the graph's implied_vertices()
//   counts them and a warning says there is no initial guess.
// - Angles θ may be any finite number; they are stored in (−π, π].
// - Quaternions are normalised (with a "file:line:" warning when the norm
//   is off 1 by more than 1e-6) and stored with w ≥ 0.
// - Edges and FIX lines may come before the vertices they name: references
//   are resolved after the whole file is read. An edge or FIX naming a
//   vertex that never appears is an error at the edge's (FIX's) line.
// - Lines with other tags are skipped, with one warning per tag:
//   "file: N lines with unknown tag 'X' skipped (first at line L)".
// - Errors ("file:line: reason", or "file: reason") leave *graph untouched:
//   wrong field count, a field that is not a (finite, in-range) number or
//   integer id, a quaternion of norm < 1e-12, an information matrix whose
//   translation or rotation 3×3 block is not positive definite, a duplicate
//   vertex id, a self-loop, an unknown vertex, no edges, a
//   file that cannot be opened or read, a file with no vertex or edge
//   lines of either dimension. Syntax errors are reported at the
//   first bad line; unknown-vertex errors are found after the whole file
//   is read.
// - An information matrix whose 3×3 blocks are positive definite but whose
//   full 6×6 matrix is not is accepted: the edge is flagged
//   (Edge::information_positive_definite is false), counted in the report
//   and summarised in one warning.
// - The graph is made by PoseGraphBuilder (core/pose_graph_builder.h), whose
//   rules and messages the reader shares.
#ifndef LIEGRAPH_DATASETS_G2O_H_
#define LIEGRAPH_DATASETS_G2O_H_

#include <cstdint>
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "liegraph/core/pose_graph.h"
#include "liegraph/core/status.h"
#include "liegraph/datasets/atomic_file.h"

namespace liegraph {

struct G2oReadReport {
  // One line each, "file:line: ..." or "file: N lines with unknown tag 'X'
  // skipped (first at line L)"; at most 10 per kind, then a summary.
  std::vector<std::string> warnings;
  int information_not_positive_definite = 0;  // number of flagged edges
  int components = 0;                         // connected components
  int implied_vertices = 0;  // made from the edges (edge-only files)
};

// What a g2o file holds: a 3-D graph or a planar one.
struct AnyPoseGraph {
  int dimension = 0;  // 3 or 2 once read
  PoseGraph graph3d;
  PoseGraph2D graph2d;
};

// For long reads: progress, and a way to stop.
struct G2oReadOptions {
  // Called after each block of input (1 MiB) with the bytes read so far and
  // the input's size (0 when unknown, as for standard input).
  std::function<void(uint64_t bytes_read, uint64_t total_bytes)> on_progress;
  // Checked after each block: once it reads true, reading stops with the
  // cancelled error "name: interrupted while reading".
  const CancelFlag* cancel = nullptr;
};

// Reads the file at `path` (named `path` in messages), or standard input
// for "-" (named "<stdin>"). On error *graph is unchanged; *report
// (optional) is always overwritten with what was found up to the error.
Status ReadG2o(const std::string& path, PoseGraph* graph,
               G2oReadReport* report = nullptr,
               const G2oReadOptions& options = {});

// Reads g2o text from `in`; `name` stands for the file in messages and
// becomes graph->source(). `total_bytes` (0: unknown) is only passed on to
// options.on_progress.
Status ParseG2o(std::istream& in, const std::string& name, PoseGraph* graph,
                G2oReadReport* report = nullptr,
                const G2oReadOptions& options = {}, uint64_t total_bytes = 0);
Status ReadG2o(const std::string& path, PoseGraph2D* graph,
               G2oReadReport* report = nullptr,
               const G2oReadOptions& options = {});
Status ParseG2o(std::istream& in, const std::string& name, PoseGraph2D* graph,
                G2oReadReport* report = nullptr,
                const G2oReadOptions& options = {}, uint64_t total_bytes = 0);

// Either dimension, as the file's first vertex or edge line says.
Status ReadAnyG2o(const std::string& path, AnyPoseGraph* graph,
                  G2oReadReport* report = nullptr,
                  const G2oReadOptions& options = {});
Status ParseAnyG2o(std::istream& in, const std::string& name,
                   AnyPoseGraph* graph, G2oReadReport* report = nullptr,
                   const G2oReadOptions& options = {},
                   uint64_t total_bytes = 0);

// The g2o text of `graph`: every VERTEX_SE3:QUAT in vertex order, one
// "FIX id" line per fixed vertex (ids ascending), then every EDGE_SE3:QUAT in
// edge order with the upper triangle of its information. Numbers have 17
// significant digits (%.17g, locale-independent), so parsing the text gives
// back exactly the same doubles.
std::string FormatG2o(const PoseGraph& graph);

// Writes FormatG2o(graph) atomically, or to standard output for "-" (see
// atomic_file.h). Errors: "path:
// cannot write: reason", an I/O error, or invalid input for a graph whose
// poses (moved by WithPoses) are not finite.
Status WriteG2o(const PoseGraph& graph, const std::string& path);

// The TUM trajectory text: "stamp tx ty tz qx qy qz qw" per vertex, stamp =
// vertex id, in ascending id order, 17 significant digits.
std::string FormatTum(const PoseGraph& graph);

// Writes FormatTum(graph) like WriteG2o.
Status WriteTum(const PoseGraph& graph, const std::string& path);

// The planar twins: VERTEX_SE2 / FIX / EDGE_SE2 lines in the same order and
// precision; TUM lines with z = 0 and the rotation about z as a quaternion.
std::string FormatG2o(const PoseGraph2D& graph);
Status WriteG2o(const PoseGraph2D& graph, const std::string& path);
std::string FormatTum(const PoseGraph2D& graph);
Status WriteTum(const PoseGraph2D& graph, const std::string& path);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_G2O_H_
