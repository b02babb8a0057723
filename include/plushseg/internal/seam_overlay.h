// SPDX-License-Identifier: GPL-3.0-or-later
//
// Seam maps seen with a change applied, without editing them: what a stage reads while it
// tests a cut, a merge or a moved seam (possibly on several threads at once).
#pragma once

#include <plushseg/patch_view.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <utility>
#include <vector>

namespace plushseg::internal {

// A view of a seam map with some seams removed (and, optionally, others added), for testing a
// change without editing the map (so that candidates can be evaluated in parallel).
template <class SeamMap = Seam_edge_map>
struct Seam_edge_overlay {
  using key_type = Edge_index;
  using value_type = bool;
  using reference = bool;
  using category = boost::readable_property_map_tag;
  SeamMap base;
  const std::vector<Edge_index>* removed;          // sorted
  const std::vector<Edge_index>* added = nullptr;  // sorted; none when null
  friend bool get(const Seam_edge_overlay& m, Edge_index e) {
    if (m.added && std::binary_search(m.added->begin(), m.added->end(), e)) return true;
    return get(m.base, e) && !std::binary_search(m.removed->begin(), m.removed->end(), e);
  }
};
struct Seam_vertex_overlay {
  using key_type = Vertex_index;
  using value_type = bool;
  using reference = bool;
  using category = boost::readable_property_map_tag;
  Seam_vertex_map base;
  const std::vector<std::pair<Vertex_index, bool>>* changed;  // sorted by vertex
  friend bool get(const Seam_vertex_overlay& m, Vertex_index v) {
    const auto it = std::lower_bound(m.changed->begin(), m.changed->end(), std::make_pair(v, false));
    if (it != m.changed->end() && it->first == v) return it->second;
    return m.base[v];
  }
};

// Vertices on a seam of an edge map, found from the edges around them.
template <class SeamMap>
struct Seam_vertices_of {
  using key_type = Vertex_index;
  using value_type = bool;
  using reference = bool;
  using category = boost::readable_property_map_tag;
  const Surface_mesh* mesh;
  SeamMap seams;
  friend bool get(const Seam_vertices_of& m, Vertex_index v) {
    for (Halfedge_index h : CGAL::halfedges_around_target(m.mesh->halfedge(v), *m.mesh))
      if (get(m.seams, m.mesh->edge(h))) return true;
    return false;
  }
};

}  // namespace plushseg::internal
