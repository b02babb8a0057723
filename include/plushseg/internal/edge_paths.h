// SPDX-License-Identifier: GPL-3.0-or-later
//
// Sets of mesh edges put in order as the paths they make: a centre seam's runs along the
// mirror plane (merge_mirror_pairs()), a dart from its tip (seam removal's scraps).
#pragma once

#include <plushseg/types.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <vector>

namespace plushseg {
namespace internal {

// The edges as one open path, in order from one end to the other (from `from`, where that is
// one of its ends); empty when they form none (a loop, a branch, parts apart).
inline std::vector<Edge_index> edges_as_open_path(const Surface_mesh& mesh, const std::vector<Edge_index>& edges,
                                                  Vertex_index from = Vertex_index()) {
  std::map<Vertex_index, std::vector<Edge_index>> at;
  for (Edge_index e : edges)
    for (int i : {0, 1}) at[mesh.vertex(e, i)].push_back(e);
  std::vector<Vertex_index> ends;
  for (const auto& [v, incident] : at) {
    if (incident.size() > 2) return {};
    if (incident.size() == 1) ends.push_back(v);
  }
  if (ends.size() != 2) return {};
  std::vector<Edge_index> path;
  Vertex_index v = from == ends.back() ? ends.back() : ends.front();
  Edge_index previous;
  for (;;) {
    const std::vector<Edge_index>& incident = at[v];
    const auto next = std::find_if(incident.begin(), incident.end(), [&](Edge_index e) { return e != previous; });
    if (next == incident.end()) break;
    path.push_back(*next);
    previous = *next;
    v = mesh.vertex(*next, 0) == v ? mesh.vertex(*next, 1) : mesh.vertex(*next, 0);
  }
  if (path.size() != edges.size()) return {};
  return path;
}

// The edges split into the open paths they make, each in order from one end (edges_as_open_path());
// a part that makes no open path (a loop, a branch) is left out.
inline std::vector<std::vector<Edge_index>> edges_as_open_paths(const Surface_mesh& mesh,
                                                                const std::vector<Edge_index>& edges) {
  std::map<Vertex_index, std::vector<std::size_t>> at;
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (int end : {0, 1}) at[mesh.vertex(edges[i], end)].push_back(i);
  std::vector<char> seen(edges.size(), 0);
  std::vector<std::vector<Edge_index>> paths;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (seen[start]) continue;
    std::vector<Edge_index> part;
    std::vector<std::size_t> stack{start};
    seen[start] = 1;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      part.push_back(edges[i]);
      for (int end : {0, 1})
        for (std::size_t j : at[mesh.vertex(edges[i], end)])
          if (!seen[j]) {
            seen[j] = 1;
            stack.push_back(j);
          }
    }
    std::vector<Edge_index> path = edges_as_open_path(mesh, part);
    if (!path.empty()) paths.push_back(std::move(path));
  }
  return paths;
}

}  // namespace internal
}  // namespace plushseg
