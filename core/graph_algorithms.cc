// Connected components (union–find), breadth-first spanning forests and the
// numbering of free vertices (see graph_algorithms.h).
#include "liegraph/core/graph_algorithms.h"

#include <numeric>
#include <utility>

namespace liegraph {
namespace {

bool Usable(const EdgeMask& usable, int edge) {
  return usable.empty() || usable[edge] != 0;
}

}  // namespace

DisjointSets::DisjointSets(int count) : parent_(count), size_(count, 1) {
  std::iota(parent_.begin(), parent_.end(), 0);
}

int DisjointSets::Find(int x) {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

void DisjointSets::Unite(int a, int b) {
  a = Find(a);
  b = Find(b);
  if (a == b) return;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
}

EdgeMask KeepConnected(const GraphTopology& topology, EdgeMask wanted,
                       const EdgeMask& usable) {
  const int m = topology.num_edges();
  wanted.resize(m, 0);
  DisjointSets sets(topology.num_vertices());
  for (int e = 0; e < m; ++e)
    if (wanted[e]) sets.Unite(topology.ends(e).from, topology.ends(e).to);
  for (int e = 0; e < m; ++e) {
    const EdgeEnds& ends = topology.ends(e);
    if (wanted[e] || !Usable(usable, e) ||
        sets.Find(ends.from) == sets.Find(ends.to))
      continue;
    sets.Unite(ends.from, ends.to);
    wanted[e] = 1;
  }
  return wanted;
}

int ConnectedComponents(const GraphTopology& topology,
                        std::vector<int>* component) {
  const int n = topology.num_vertices();
  DisjointSets sets(n);
  for (const EdgeEnds& ends : topology.all_ends())
    sets.Unite(ends.from, ends.to);
  std::vector<int> number_of_root(n, -1);
  std::vector<int> result(n);
  int count = 0;
  for (int v = 0; v < n; ++v) {
    const int root = sets.Find(v);
    if (number_of_root[root] < 0) number_of_root[root] = count++;
    result[v] = number_of_root[root];
  }
  if (component != nullptr) *component = std::move(result);
  return count;
}

SpanningForest BreadthFirstForest(const GraphTopology& topology,
                                  const std::vector<int>& roots,
                                  const EdgeMask& usable) {
  const int n = topology.num_vertices();
  const int m = topology.num_edges();
  // Undirected adjacency in compressed rows (edge indices).
  std::vector<int> offset(n + 1, 0);
  for (int e = 0; e < m; ++e) {
    if (!Usable(usable, e)) continue;
    ++offset[topology.ends(e).from + 1];
    ++offset[topology.ends(e).to + 1];
  }
  for (int v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<int> incident(offset[n]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int e = 0; e < m; ++e) {
    if (!Usable(usable, e)) continue;
    incident[fill[topology.ends(e).from]++] = e;
    incident[fill[topology.ends(e).to]++] = e;
  }

  SpanningForest forest;
  forest.parent_edge.assign(n, -1);
  std::vector<char> reached(n, 0);
  std::vector<int> queue;
  queue.reserve(n);
  for (const int root : roots) {
    if (reached[root]) continue;
    reached[root] = 1;
    queue.push_back(root);
  }
  forest.order.reserve(n);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    for (int k = offset[v]; k < offset[v + 1]; ++k) {
      const int e = incident[k];
      const EdgeEnds& ends = topology.ends(e);
      const int w = ends.from == v ? ends.to : ends.from;
      if (reached[w]) continue;
      reached[w] = 1;
      forest.parent_edge[w] = e;
      forest.order.push_back(w);
      queue.push_back(w);
    }
  }
  for (int v = 0; v < n; ++v) {
    if (reached[v]) continue;
    if (forest.unreached++ == 0) forest.first_unreached = v;
  }
  return forest;
}

FreeVertices NumberFreeVertices(int num_vertices,
                                const std::vector<int>& held) {
  FreeVertices free;
  free.position.assign(num_vertices, 0);
  for (const int v : held) free.position[v] = -1;
  for (int v = 0; v < num_vertices; ++v) {
    if (free.position[v] < 0) continue;
    free.position[v] = free.count();
    free.vertices.push_back(v);
  }
  return free;
}

std::vector<std::pair<int, int>> FreeCouplings(const GraphTopology& topology,
                                               const FreeVertices& free,
                                               const EdgeMask& usable) {
  std::vector<std::pair<int, int>> couplings;
  couplings.reserve(topology.num_edges());
  for (int e = 0; e < topology.num_edges(); ++e) {
    if (!Usable(usable, e)) continue;
    const int i = free.position[topology.ends(e).from];
    const int j = free.position[topology.ends(e).to];
    if (i >= 0 && j >= 0) couplings.emplace_back(i, j);
  }
  return couplings;
}

}  // namespace liegraph
