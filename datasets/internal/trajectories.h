// The true trajectories of the synthetic shapes: poses walked in order
// (odometry links k−1 → k) plus the loop closures j → k (j < k − 1) that a
// robot on that path would observe. Used by Generate (generate.h).
#ifndef LIEGRAPH_DATASETS_INTERNAL_TRAJECTORIES_H_
#define LIEGRAPH_DATASETS_INTERNAL_TRAJECTORIES_H_

#include <utility>
#include <vector>

#include "liegraph/datasets/internal/random.h"
#include "liegraph/manifold/se3.h"

namespace liegraph {

struct Trajectory {
  std::vector<SE3d> poses;  // T_world_k; x axis along the direction of travel
  // (j, k) with j < k − 1, sorted by k then j.
  std::vector<std::pair<int, int>> loop_closures;
};

// Rings of `per_ring` poses at the latitudes of a sphere, walked ring after
// ring (the last ring may be partial), each pose linked to the pose at the
// same longitude on the previous ring (like sphere2500). x along the ring,
// z along the outward normal; radius per_ring/2π, so steps are ≈ 1 m.
Trajectory SphereTrajectory(int poses, int per_ring);

// Rings of `per_ring` poses around the tube of a torus, walked ring after
// ring around the major circle, linked to the previous ring; when the rings
// are complete the last ring is also linked to the first.
Trajectory TorusTrajectory(int poses, int per_ring);

// A cubic lattice (1 m spacing) filled in a snake order, layer by layer;
// every lattice neighbour that is not the previous pose is a loop closure
// (like grid3D).
Trajectory GridTrajectory(int poses);

// A straight corridor of `per_pass` poses (1 m apart) walked back and forth,
// alternating between two lanes 0.5 m apart; each pose is linked to the pose
// at the same place on the previous pass.
Trajectory CorridorTrajectory(int poses, int per_pass);

// A random walk of 1 m steps with a smoothly varying heading inside a box of
// side ≈ 2.4·∛poses m; each pose is linked to at most two earlier poses
// (at least 10 steps back) within 1.5 m.
Trajectory RandomWalkTrajectory(int poses, Random* random);

// Planar shapes (every pose at z = 0, rotated about z only; the planar
// generator reads them as SE(2) poses). Both walk 1 m steps along the
// streets of a lattice of square blocks and close a loop where the walk
// comes back to a place it has been, at least 10 steps earlier (at most
// the two latest such visits), as a robot recognising a street corner.
//
// A Manhattan-like world (Olson's manhattan graph): a random walk along
// streets 8 m apart inside a square of side ≈ 1.3·√poses m, turning left,
// right or going on at each crossing.
Trajectory ManhattanTrajectory(int poses, Random* random);

// A city-block loop world (like city10000): 10 m blocks in a square
// arrangement, visited in a snake order; the walk goes once around each
// block, then along a shared street to the next one, and starts over
// (reversed) when all are done.
Trajectory CityTrajectory(int poses);

}  // namespace liegraph

#endif  // LIEGRAPH_DATASETS_INTERNAL_TRAJECTORIES_H_
