// SPDX-License-Identifier: GPL-3.0-or-later
//
// Dijkstra on the mesh's vertices with caller-given allowed edges and vertices: the cheapest
// replacement for a seam path between two fixed ends (seam straightening, smoothed local seams).
#pragma once

#include <plushseg/types.h>

#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

namespace plushseg {

namespace internal {

// What cheapest_path() keeps between calls, so that many short searches on a large mesh do not
// each clear arrays of its size: only the vertices a search reached are reset after it.
struct Path_workspace {
  std::vector<double> distance;
  std::vector<Halfedge_index> reached_by;
  std::vector<std::size_t> reached;
};

// The cheapest path from s to t by `cost` over edges with edge_allowed(e), passing only
// through vertices with vertex_allowed(v) (s and t need not be); empty if there is none.
template <class EdgeAllowed, class VertexAllowed, class EdgeCost>
std::vector<Halfedge_index> cheapest_path(const Surface_mesh& mesh, Vertex_index s, Vertex_index t,
                                          const EdgeAllowed& edge_allowed, const VertexAllowed& vertex_allowed,
                                          const EdgeCost& cost, Path_workspace& work) {
  constexpr double unreached = std::numeric_limits<double>::infinity();
  if (work.distance.size() != mesh.number_of_vertices()) {
    work.distance.assign(mesh.number_of_vertices(), unreached);
    work.reached_by.assign(mesh.number_of_vertices(), Halfedge_index());
    work.reached.clear();
  }
  auto& distance = work.distance;
  auto& reached_by = work.reached_by;
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[s] = 0;
  work.reached.push_back(s);
  queue.push({0.0, static_cast<std::size_t>(s)});
  while (!queue.empty()) {
    const auto [d, vi] = queue.top();
    queue.pop();
    const Vertex_index v(static_cast<Surface_mesh::size_type>(vi));
    if (d > distance[v]) continue;
    if (v == t) break;
    if (v != s && !vertex_allowed(v)) continue;  // may end here but not pass through
    for (Halfedge_index h : CGAL::halfedges_around_source(v, mesh)) {
      const Edge_index e = mesh.edge(h);
      const Vertex_index w = mesh.target(h);
      if (!edge_allowed(e) || (w != t && !vertex_allowed(w))) continue;
      const double nd = d + cost(e);
      if (nd < distance[w]) {
        if (distance[w] == unreached) work.reached.push_back(w);
        distance[w] = nd;
        reached_by[w] = h;
        queue.push({nd, static_cast<std::size_t>(w)});
      }
    }
  }
  std::vector<Halfedge_index> path;
  if (std::isfinite(distance[t]))
    for (Vertex_index v = t; v != s; v = mesh.source(reached_by[v])) path.push_back(reached_by[v]);
  std::reverse(path.begin(), path.end());
  for (std::size_t v : work.reached) distance[v] = unreached;
  work.reached.clear();
  return path;
}

template <class EdgeAllowed, class VertexAllowed, class EdgeCost>
std::vector<Halfedge_index> cheapest_path(const Surface_mesh& mesh, Vertex_index s, Vertex_index t,
                                          const EdgeAllowed& edge_allowed, const VertexAllowed& vertex_allowed,
                                          const EdgeCost& cost) {
  Path_workspace work;
  return cheapest_path(mesh, s, t, edge_allowed, vertex_allowed, cost, work);
}

// Per face index: whether the face lies within `rings` vertex rings of `vertices`.
inline std::vector<char> faces_near(const Surface_mesh& mesh, std::vector<Vertex_index> ring, std::size_t rings) {
  std::vector<char> near(mesh.number_of_faces(), 0);
  std::vector<char> seen(mesh.number_of_vertices(), 0);
  for (Vertex_index v : ring) seen[v] = 1;
  for (std::size_t r = 0; r < rings; ++r) {
    std::vector<Vertex_index> next;
    for (Vertex_index v : ring)
      for (Face_index f : CGAL::faces_around_target(mesh.halfedge(v), mesh)) {
        if (f == Surface_mesh::null_face() || near[f]) continue;
        near[f] = 1;
        for (Vertex_index w : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
          if (!seen[w]) {
            seen[w] = 1;
            next.push_back(w);
          }
      }
    ring = std::move(next);
  }
  return near;
}

}  // namespace internal

}  // namespace plushseg
