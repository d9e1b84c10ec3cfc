// liegraph_generate: writes a synthetic pose graph (noisy measurements,
// odometry initial guess) and/or its ground truth as g2o files, or adds
// wrong loop closures to an existing graph. A thin command-line front end
// over liegraph::Generate (generate.h), AddOutliers and ScaleInformation
// (outliers.h).
//
//   liegraph_generate --shape=sphere --rings=50 --per_ring=50 --seed=7
//       --output=sphere.g2o --ground_truth=sphere_truth.g2o
//   liegraph_generate --input=garage.g2o --add_outliers=100 --seed=3
//       --output=garage_outliers.g2o --ground_truth=garage_truth.g2o
//   liegraph_generate --shape=manhattan --output=manhattan.g2o   (planar)
//   liegraph_generate --input=sphere2500.g2o --reference=solved.g2o
//       --add_outliers=100 --outlier_policy=random_grouped
//       --outlier_offset_translation=5 --outlier_offset_rotation=0.52
//       --information_scale=0.01 --output=aliased.g2o
//
// The ground truth holds the true poses and only the true edges, which is
// how liegraph_solve --ground_truth tells outliers from inliers.
//
// Exit status (tools/command_line.h): 0 written; 2 bad flags (one line on
// stderr, no file touched); 3 a file could not be written.
#include <gflags/gflags.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <utility>

#include "liegraph/core/pose_graph_builder.h"
#include "liegraph/datasets/g2o.h"
#include "liegraph/datasets/generate.h"
#include "liegraph/tools/command_line.h"

DEFINE_string(shape, "sphere",
              liegraph::ChoicesHelp<liegraph::GeneratorShape>("trajectory"));
DEFINE_validator(shape, &liegraph::IsNameOf<liegraph::GeneratorShape>);
DEFINE_int32(poses, 0, "number of poses (0: the shape's default)");
DEFINE_int32(rings, 0,
             "sphere/torus: rings; corridor: passes (0: from --poses)");
DEFINE_int32(per_ring, 0,
             "sphere/torus: poses per ring; corridor: poses per pass");
DEFINE_int32(dimension, 0,
             "2 (planar: manhattan, city, corridor) or 3; 0: the shape's own "
             "(2 for manhattan and city, 3 for the others)");
static bool IsDimension(const char* flag, int value) {
  if (value == 0 || value == 2 || value == 3) return true;
  return liegraph::internal::RejectFlag(flag, "--" + std::string(flag) +
                                                  " must be 0, 2 or 3 (got " +
                                                  std::to_string(value) + ")");
}
DEFINE_validator(dimension, &IsDimension);
DEFINE_uint64(seed, 1, "random seed (same seed, same bytes)");
DEFINE_double(rotation_sigma, 0.01, "rotation noise per axis, rad");
DEFINE_double(translation_sigma, 0.05, "translation noise per axis, m");
DEFINE_double(outlier_ratio, 0.0,
              "fraction of loop closures replaced by random poses");
DEFINE_string(input, "",
              "g2o file to add outliers to (with --add_outliers) instead of "
              "generating a graph; - for standard input");
DEFINE_int32(add_outliers, 0,
             "wrong loop closures to add, to --input or to the generated graph "
             "(--outlier_policy; a typical edge's information)");
DEFINE_string(outlier_policy, "random",
              liegraph::ChoicesHelp<liegraph::OutlierPolicy>(
                  "--add_outliers' closures (outliers.h): random vertex pairs "
                  "and poses; local (ids at most --outlier_neighborhood "
                  "apart); grouped: --outlier_group_size consecutive closures "
                  "that agree with each other, offset by "
                  "--outlier_offset_translation/_rotation"));
DEFINE_validator(outlier_policy, &liegraph::IsNameOf<liegraph::OutlierPolicy>);
DEFINE_int32(outlier_group_size, 10, "grouped policies: closures per group");
DEFINE_int32(outlier_neighborhood, 20,
             "local policies: the largest id distance of a wrong closure");
DEFINE_double(outlier_offset_translation, 3.0,
              "local and grouped policies: the wrong offset's translation, m");
DEFINE_double(outlier_offset_rotation, 0.35,
              "local and grouped policies: the wrong offset's rotation, rad");
DEFINE_string(reference, "",
              "with --input: a g2o file of the same vertices whose poses the "
              "local and grouped closures are offset from (e.g. the clean "
              "solve; default: the input's own poses)");
DEFINE_double(information_scale, 1.0,
              "multiply every edge's information by this (> 0) in --output "
              "and --output_inliers: noise misstated by its square root");
DEFINE_string(output, "",
              "g2o file for the noisy graph (- for standard output)");
DEFINE_string(output_inliers, "",
              "g2o file for the noisy graph without its outliers (the "
              "outlier-free solve robust solves are compared with)");
DEFINE_string(ground_truth, "",
              "g2o file for the true poses and exact edges (- for standard "
              "output)");

namespace liegraph {
namespace {

// The outputs' checks, then (options not null) the generator's options.
Status OptionsFromFlags(GenerateOptions* options) {
  if (FLAGS_output.empty() && FLAGS_ground_truth.empty() &&
      FLAGS_output_inliers.empty())
    return InvalidArgumentError(
        "nothing to write: give --output and/or --ground_truth");
  const std::pair<const char*, const std::string*> outputs[] = {
      {"output", &FLAGS_output},
      {"ground_truth", &FLAGS_ground_truth},
      {"output_inliers", &FLAGS_output_inliers}};
  for (size_t a = 0; a < 3; ++a)
    for (size_t b = a + 1; b < 3; ++b)
      if (!outputs[a].second->empty() &&
          *outputs[a].second == *outputs[b].second)
        return InvalidArgumentError("--" + std::string(outputs[a].first) +
                                    " and --" + outputs[b].first +
                                    " must be different files");
  if (options == nullptr) return Status::Ok();
  ParseName(FLAGS_shape, &options->shape);  // checked by its validator
  options->poses = FLAGS_poses;
  options->rings = FLAGS_rings;
  options->per_ring = FLAGS_per_ring;
  options->dimension = FLAGS_dimension;
  options->seed = FLAGS_seed;
  options->rotation_sigma = FLAGS_rotation_sigma;
  options->translation_sigma = FLAGS_translation_sigma;
  options->outlier_ratio = FLAGS_outlier_ratio;
  return Status::Ok();
}

// The flags that describe a generated graph, which do not apply with
// --input.
Status CheckInputMode() {
  if (FLAGS_input.empty()) {
    if (!FLAGS_reference.empty())
      return InvalidArgumentError(
          "--reference applies with --input (a generated graph's outliers "
          "are offset from its ground truth)");
    return Status::Ok();
  }
  for (const char* flag :
       {"shape", "poses", "rings", "per_ring", "dimension", "rotation_sigma",
        "translation_sigma", "outlier_ratio"}) {
    if (!gflags::GetCommandLineFlagInfoOrDie(flag).is_default)
      return InvalidArgumentError("--" + std::string(flag) +
                                  " does not apply with --input");
  }
  if (FLAGS_output == FLAGS_input || FLAGS_ground_truth == FLAGS_input ||
      FLAGS_output_inliers == FLAGS_input)
    return InvalidArgumentError(
        "refusing to overwrite the input file with an output: " + FLAGS_input);
  return Status::Ok();
}

// The graph and its truth, in one dimension.
template <typename Group>
struct Graphs {
  BasicPoseGraph<Group> graph, truth;
  std::vector<bool> is_outlier;
};

OutlierOptions OutlierOptionsFromFlags() {
  OutlierOptions options;
  options.count = FLAGS_add_outliers;
  ParseName(FLAGS_outlier_policy, &options.policy);  // checked by its validator
  options.group_size = FLAGS_outlier_group_size;
  options.neighborhood = FLAGS_outlier_neighborhood;
  options.offset_translation = FLAGS_outlier_offset_translation;
  options.offset_rotation = FLAGS_outlier_offset_rotation;
  options.seed = FLAGS_seed;
  return options;
}

// --add_outliers (from `reference`, empty: the graph's poses), then
// --information_scale, on graphs->graph.
template <typename Group>
Status Corrupt(const std::vector<Group>& reference, Graphs<Group>* graphs) {
  if (FLAGS_add_outliers != 0) {
    BasicPoseGraph<Group> corrupted;
    std::vector<bool> added;
    const Status status = AddOutliers(graphs->graph, OutlierOptionsFromFlags(),
                                      reference, &corrupted, &added);
    if (!status.ok()) return status;
    for (size_t e = graphs->is_outlier.size(); e < added.size(); ++e)
      graphs->is_outlier.push_back(added[e]);
    graphs->graph = std::move(corrupted);
  }
  if (FLAGS_information_scale != 1.0) {
    BasicPoseGraph<Group> scaled;
    const Status status =
        ScaleInformation(graphs->graph, FLAGS_information_scale, &scaled);
    if (!status.ok()) return status;
    graphs->graph = std::move(scaled);
  }
  return Status::Ok();
}

Status Generated(const GenerateOptions& options, Graphs<SE3d>* out) {
  GeneratedGraph generated;
  const Status status = Generate(options, &generated);
  if (!status.ok()) return status;
  out->graph = std::move(generated.graph);
  out->truth = TrueGraph(generated);
  out->is_outlier = std::move(generated.edge_is_outlier);
  return Status::Ok();
}
Status Generated(const GenerateOptions& options, Graphs<SE2d>* out) {
  GeneratedGraph2D generated;
  const Status status = GeneratePlanar(options, &generated);
  if (!status.ok()) return status;
  out->graph = std::move(generated.graph);
  out->truth = TrueGraph(generated);
  out->is_outlier = std::move(generated.edge_is_outlier);
  return Status::Ok();
}

// Writes the outputs asked for and says what was written.
template <typename Group>
int WriteGraphs(const std::string& what, const Graphs<Group>& graphs) {
  Status status;
  if (!FLAGS_output.empty()) status = WriteG2o(graphs.graph, FLAGS_output);
  if (status.ok() && !FLAGS_output_inliers.empty()) {
    std::vector<char> keep(graphs.is_outlier.size());
    for (size_t e = 0; e < keep.size(); ++e) keep[e] = !graphs.is_outlier[e];
    status = WriteG2o(KeepEdges(graphs.graph, keep), FLAGS_output_inliers);
  }
  if (status.ok() && !FLAGS_ground_truth.empty())
    status = WriteG2o(graphs.truth, FLAGS_ground_truth);
  if (!status.ok()) return ReportFailure(status);
  const bool to_stdout =
      FLAGS_output == kStandardStream || FLAGS_ground_truth == kStandardStream;
  (to_stdout ? std::cerr : std::cout)
      << what << ": " << (Group::kDimension == 2 ? "planar, " : "")
      << graphs.graph.num_vertices() << " poses, " << graphs.graph.num_edges()
      << " edges ("
      << std::count(graphs.is_outlier.begin(), graphs.is_outlier.end(), true)
      << " outliers)\n";
  return kExitSuccess;
}

// Generates a graph in the options' dimension.
int GenerateAndWrite() {
  GenerateOptions options;
  Status status = OptionsFromFlags(&options);
  if (!status.ok()) return ReportFailure(status);
  const std::string what(NameOf(options.shape));
  if (GeneratedDimension(options) == 2) {
    Graphs<SE2d> graphs;
    status = Generated(options, &graphs);
    if (status.ok()) status = Corrupt(graphs.truth.poses(), &graphs);
    return status.ok() ? WriteGraphs(what, graphs) : ReportFailure(status);
  }
  Graphs<SE3d> graphs;
  status = Generated(options, &graphs);
  if (status.ok()) status = Corrupt(graphs.truth.poses(), &graphs);
  return status.ok() ? WriteGraphs(what, graphs) : ReportFailure(status);
}

// The poses of --reference, for the vertices of `input` (same ids).
template <typename Group>
Status ReferencePoses(const BasicPoseGraph<Group>& input,
                      std::vector<Group>* poses) {
  poses->clear();
  if (FLAGS_reference.empty()) return Status::Ok();
  BasicPoseGraph<Group> reference;
  Status status = ReadG2o(FLAGS_reference, &reference);
  if (!status.ok()) return status;
  for (const auto& vertex : input.vertices()) {
    const int v = reference.IndexOf(vertex.id);
    if (v < 0)
      return InvalidInputError(FLAGS_reference + ": no vertex " +
                               std::to_string(vertex.id) +
                               " (the input has it)");
    poses->push_back(reference.vertices()[v].pose);
  }
  return Status::Ok();
}

// Reads --input (either dimension) and adds the outliers.
template <typename Group>
int CorruptAndWrite(const std::string& what,
                    const BasicPoseGraph<Group>& input) {
  Graphs<Group> graphs;
  graphs.truth = input;
  graphs.graph = input;
  graphs.is_outlier.assign(input.num_edges(), false);
  std::vector<Group> reference;
  Status status = ReferencePoses(input, &reference);
  if (status.ok()) status = Corrupt(reference, &graphs);
  return status.ok() ? WriteGraphs(what, graphs) : ReportFailure(status);
}

int Run() {
  Status status = CheckInputMode();
  if (!status.ok()) return ReportFailure(status);
  if (FLAGS_input.empty()) return GenerateAndWrite();
  status = OptionsFromFlags(nullptr);
  AnyPoseGraph input;
  if (status.ok()) status = ReadAnyG2o(FLAGS_input, &input);
  if (!status.ok()) return ReportFailure(status);
  const std::string what =
      FLAGS_input == kStandardStream ? "<stdin>" : FLAGS_input;
  return input.dimension == 2 ? CorruptAndWrite(what, input.graph2d)
                              : CorruptAndWrite(what, input.graph3d);
}

}  // namespace
}  // namespace liegraph

int main(int argc, char** argv) {
  liegraph::ParseCommandLine(
      "writes a synthetic pose graph (3-D, or planar) and its ground truth as "
      "g2o files\n"
      "  liegraph_generate --shape=sphere --output=graph.g2o "
      "--ground_truth=truth.g2o",
      __FILE__, &argc, &argv);
  return liegraph::Run();
}
