// liegraph_generate: writes a synthetic pose graph (noisy measurements,
// odometry initial guess) and/or its ground truth as g2o files. A thin
// command-line front end over liegraph::Generate (generate.h).
//
//   liegraph_generate --shape=sphere --rings=50 --per_ring=50 --seed=7
//       --output=sphere.g2o --ground_truth=sphere_truth.g2o
//
// Exit status (tools/command_line.h): 0 written; 2 bad flags (one line on
// stderr, no file touched); 3 a file could not be written.
#include <gflags/gflags.h>

#include <iostream>
#include <string>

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
DEFINE_uint64(seed, 1, "random seed (same seed, same bytes)");
DEFINE_double(rotation_sigma, 0.01, "rotation noise per axis, rad");
DEFINE_double(translation_sigma, 0.05, "translation noise per axis, m");
DEFINE_double(outlier_ratio, 0.0,
              "fraction of loop closures replaced by random poses");
DEFINE_string(output, "",
              "g2o file for the noisy graph (- for standard output)");
DEFINE_string(ground_truth, "",
              "g2o file for the true poses and exact edges (- for standard "
              "output)");

namespace liegraph {
namespace {

Status OptionsFromFlags(GenerateOptions* options) {
  if (FLAGS_output.empty() && FLAGS_ground_truth.empty())
    return InvalidArgumentError(
        "nothing to write: give --output and/or --ground_truth");
  if (FLAGS_output == FLAGS_ground_truth)
    return InvalidArgumentError(
        "--output and --ground_truth must be different files");
  ParseName(FLAGS_shape, &options->shape);  // checked by its validator
  options->poses = FLAGS_poses;
  options->rings = FLAGS_rings;
  options->per_ring = FLAGS_per_ring;
  options->seed = FLAGS_seed;
  options->rotation_sigma = FLAGS_rotation_sigma;
  options->translation_sigma = FLAGS_translation_sigma;
  options->outlier_ratio = FLAGS_outlier_ratio;
  return Status::Ok();
}

int Run() {
  GenerateOptions options;
  GeneratedGraph generated;
  Status status = OptionsFromFlags(&options);
  if (status.ok()) status = Generate(options, &generated);
  if (status.ok() && !FLAGS_output.empty())
    status = WriteG2o(generated.graph, FLAGS_output);
  if (status.ok() && !FLAGS_ground_truth.empty())
    status = WriteG2o(generated.ground_truth, FLAGS_ground_truth);
  if (!status.ok()) return ReportFailure(status);
  int outliers = 0;
  for (const bool outlier : generated.edge_is_outlier) outliers += outlier;
  const bool to_stdout =
      FLAGS_output == kStandardStream || FLAGS_ground_truth == kStandardStream;
  (to_stdout ? std::cerr : std::cout)
      << NameOf(options.shape) << ": " << generated.graph.num_vertices()
      << " poses, " << generated.graph.num_edges() << " edges (" << outliers
      << " outliers)\n";
  return kExitSuccess;
}

}  // namespace
}  // namespace liegraph

int main(int argc, char** argv) {
  liegraph::ParseCommandLine(
      "writes a synthetic 3D pose graph and its ground truth as g2o files\n"
      "  liegraph_generate --shape=sphere --output=graph.g2o "
      "--ground_truth=truth.g2o",
      __FILE__, &argc, &argv);
  return liegraph::Run();
}
