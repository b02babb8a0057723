// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 5 of DESIGN.md: patches. Faces joined across edges that are not seams form a patch;
// a seam with the same patch on both sides is a slit (a dart), along which the patch is cut
// open. Every patch must be a topological disc once its slits are opened: one that is not (an
// annulus around a limb, a handle) gets the shortest extra cut, under the appearance weight,
// that makes it one.
#pragma once

#include <plushseg/errors.h>
#include <plushseg/internal/graph_search.h>
#include <plushseg/internal/mesh_checks.h>
#include <plushseg/internal/union_find.h>
#include <plushseg/patch_view.h>

#include <CGAL/boost/graph/iterator.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>
#include <numeric>
#include <vector>

namespace plushseg {

/// Writes into `face_patch` (a writable face map of std::size_t) the patch of every face:
/// the connected components of faces across non-seam edges, numbered 0, 1, ... in the order of
/// their lowest face index. Returns the number of patches.
template <class TriangleMesh, class EdgeSeamMap, class FacePatchMap>
std::size_t label_patches(const TriangleMesh& mesh, EdgeSeamMap seams, FacePatchMap face_patch) {
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  internal::require_indexable(mesh, "label_patches");
  const auto fim = CGAL::get_initialized_face_index_map(mesh);
  constexpr std::size_t unset = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> patch(num_faces(mesh), unset);
  std::vector<face_descriptor> stack;
  std::size_t count = 0;
  for (face_descriptor f : faces(mesh)) {
    if (patch[get(fim, f)] != unset) continue;
    patch[get(fim, f)] = count;
    stack.assign(1, f);
    while (!stack.empty()) {
      const face_descriptor g = stack.back();
      stack.pop_back();
      for (auto h : CGAL::halfedges_around_face(halfedge(g, mesh), mesh)) {
        if (get(seams, edge(h, mesh))) continue;
        const auto o = opposite(h, mesh);
        if (is_border(o, mesh)) continue;
        const face_descriptor n = face(o, mesh);
        if (patch[get(fim, n)] != unset) continue;
        patch[get(fim, n)] = count;
        stack.push_back(n);
      }
    }
    ++count;
  }
  for (face_descriptor f : faces(mesh)) put(face_patch, f, patch[get(fim, f)]);
  return count;
}

/// The faces of every patch, patch by patch, in face order.
template <class FacePatchMap>
std::vector<std::vector<Face_index>> faces_by_patch(const Surface_mesh& mesh,
                                                    FacePatchMap face_patch, std::size_t count) {
  std::vector<std::vector<Face_index>> out(count);
  for (Face_index f : mesh.faces()) out[get(face_patch, f)].push_back(f);
  return out;
}

/// Makes `e` a seam (or not), keeping `seam_vertices` in step.
inline void set_seam(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                     Edge_index e, bool on) {
  if (mesh.is_border(e)) return;  // a border is a cut already; Seam_mesh forbids marking it
  seams[e] = on;
  for (int k = 0; k < 2; ++k) {
    const Vertex_index v = mesh.vertex(e, k);
    if (on) {
      seam_vertices[v] = true;
      continue;
    }
    bool any = false;
    for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
      any = any || seams[mesh.edge(h)];
    seam_vertices[v] = any;
  }
}

struct Sliver_merge_options {
  /// A patch thinner than this many mean edge lengths (thickness 2A/L, A its area, L its
  /// perimeter: the width of a strip) is a sliver.
  double thickness_edges = 3;
  /// So is a patch under this share of the surface's area.
  double min_area_fraction = 0.002;
};

/// The candidate seams S are shortest paths between many pairs of points, and paths that run
/// side by side, an edge or two apart, leave slivers between them: no piece a maker would cut,
/// and each a test and a merge later. Each sliver is merged into the neighbour with which it
/// shares the longest seam (its removable part; hard seams stay), until none is left that can
/// be. Returns the seam edges removed. `seam_vertices` is kept in step.
template <class HardSeamMap>
std::size_t merge_sliver_patches(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                 HardSeamMap hard, const Sliver_merge_options& options = {}) {
  double edge_sum = 0;
  for (Edge_index e : mesh.edges())
    edge_sum += std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  const double mean_edge = mesh.number_of_edges() > 0 ? edge_sum / static_cast<double>(mesh.number_of_edges()) : 0;
  auto length = [&](Edge_index e) {
    return std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  };
  std::size_t removed = 0;
  for (;;) {
    std::vector<std::size_t> patch(mesh.number_of_faces());
    const std::size_t count = label_patches(mesh, seams, CGAL::make_property_map(patch));
    std::vector<double> area(count, 0.0), perimeter(count, 0.0);
    double total = 0;
    for (Face_index f : mesh.faces()) {
      const Halfedge_index h = mesh.halfedge(f);
      const double a = std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                                    mesh.point(mesh.target(mesh.next(h)))));
      area[patch[f]] += a;
      total += a;
    }
    // Per patch, the removable seam it shares with each neighbour.
    std::vector<std::map<std::size_t, double>> shared(count);
    for (Edge_index e : mesh.edges()) {
      if (mesh.is_border(e)) {
        const Halfedge_index h = mesh.halfedge(e);
        perimeter[patch[mesh.face(mesh.is_border(h) ? mesh.opposite(h) : h)]] += length(e);
        continue;
      }
      if (!seams[e]) continue;
      const Halfedge_index h = mesh.halfedge(e);
      const std::size_t a = patch[mesh.face(h)], b = patch[mesh.face(mesh.opposite(h))];
      if (a == b) continue;
      perimeter[a] += length(e);
      perimeter[b] += length(e);
      if (get(hard, e)) continue;
      shared[a][b] += length(e);
      shared[b][a] += length(e);
    }
    std::vector<std::size_t> slivers;
    for (std::size_t p = 0; p < count; ++p)
      if (!shared[p].empty() && (area[p] < options.min_area_fraction * total ||
                                 (perimeter[p] > 0 && 2 * area[p] / perimeter[p] < options.thickness_edges * mean_edge)))
        slivers.push_back(p);
    std::stable_sort(slivers.begin(), slivers.end(), [&](std::size_t x, std::size_t y) { return area[x] < area[y]; });
    std::vector<char> touched(count, 0);
    std::vector<std::pair<std::size_t, std::size_t>> merges;
    for (std::size_t p : slivers) {
      if (touched[p]) continue;
      std::size_t best = count;
      for (const auto& [q, l] : shared[p])
        if (!touched[q] && (best == count || l > shared[p][best])) best = q;
      if (best == count) continue;
      touched[p] = touched[best] = 1;
      merges.emplace_back(std::min(p, best), std::max(p, best));
    }
    if (merges.empty()) return removed;
    std::sort(merges.begin(), merges.end());
    for (Edge_index e : mesh.edges()) {
      if (!seams[e] || mesh.is_border(e) || get(hard, e)) continue;
      const Halfedge_index h = mesh.halfedge(e);
      const std::size_t a = patch[mesh.face(h)], b = patch[mesh.face(mesh.opposite(h))];
      if (std::binary_search(merges.begin(), merges.end(), std::pair(std::min(a, b), std::max(a, b)))) {
        set_seam(mesh, seams, seam_vertices, e, false);
        ++removed;
      }
    }
  }
}

namespace internal {

// The patch's wedges as a graph, with an arc for each interior edge (id = edge index).
template <class EdgeWeightMap>
Adjacency wedge_graph(const Patch_view& patch, EdgeWeightMap weights) {
  Adjacency graph(patch.number_of_wedges());
  for (const auto& e : patch.interior_edges()) {
    const double w = get(weights, e.edge);
    const int id = static_cast<int>(static_cast<std::size_t>(e.edge));
    graph[e.wedge_a].push_back({e.wedge_b, w, id});
    graph[e.wedge_b].push_back({e.wedge_a, w, id});
  }
  return graph;
}

inline void add_interior_arcs(const std::vector<int>& arcs, std::vector<Edge_index>& cut) {
  for (int id : arcs)
    if (id >= 0) cut.push_back(Edge_index(static_cast<Surface_mesh::size_type>(id)));
}

}  // namespace internal

/// One step toward making `patch` a disc: the interior edges to cut. A closed patch gets a
/// slit between two far-apart wedges; a patch with several boundary loops gets the shortest
/// path (under `weights`) joining one of them to another; a patch with one boundary and a
/// handle gets the generators of a tree–cotree decomposition (Eppstein 2003) of the patch with
/// its boundary contracted to a point: the shortest-path tree from the boundary and the cotree
/// maximising loop length (Erickson & Whittlesey 2005: the remaining loops are the shortest
/// system). Empty for a disc.
template <class EdgeWeightMap>
std::vector<Edge_index> disc_cut(const Patch_view& patch, EdgeWeightMap weights) {
  std::vector<Edge_index> cut;
  if (patch.is_disc() || patch.number_of_faces() == 0) return cut;
  const auto& loops = patch.boundary_loops();
  if (loops.empty()) {
    // Double sweep for two far-apart wedges, then the path between them.
    const internal::Adjacency graph = internal::wedge_graph(patch, weights);
    auto farthest = [](const internal::Search_tree& t) {
      int best = 0;
      for (int v = 0; v < static_cast<int>(t.distance.size()); ++v)
        if (t.reached(v) && t.distance[v] > t.distance[best]) best = v;
      return best;
    };
    const int a = farthest(internal::shortest_paths(graph, {0}));
    const internal::Search_tree from_a = internal::shortest_paths(graph, {a});
    internal::add_interior_arcs(internal::tree_path(from_a, farthest(from_a)), cut);
    return cut;
  }
  if (loops.size() > 1) {
    std::vector<int> loop_of(patch.number_of_wedges(), -1);
    for (std::size_t l = 0; l < loops.size(); ++l)
      for (Halfedge_index h : loops[l]) loop_of[patch.wedge_at_source(h)] = static_cast<int>(l);
    std::vector<int> sources;
    for (Halfedge_index h : loops[0]) sources.push_back(patch.wedge_at_source(h));
    const internal::Adjacency graph = internal::wedge_graph(patch, weights);
    int reached = -1;
    const internal::Search_tree t = internal::shortest_paths(
        graph, sources, [&](int v) { return loop_of[v] <= 0; },
        [&](int v) {
          if (loop_of[v] > 0) reached = v;
          return reached >= 0;
        });
    if (reached < 0) throw Topology_error("disc_cut: the patch's boundary loops are not connected");
    internal::add_interior_arcs(internal::tree_path(t, reached), cut);
    return cut;
  }
  // One boundary loop, genus > 0: tree–cotree with the boundary contracted to the root. The
  // primal tree is the shortest-path tree from every boundary wedge over interior edges, the
  // cotree spans the faces over the other interior edges; the 2g edges left out close the
  // generators, each a boundary-to-boundary path. (A tree that also ran along the boundary,
  // with a virtual face capping the hole, gave generators that could cut the patch in two,
  // because the cap may touch the cut disc in more than one place: found by fuzzing.)
  const internal::Adjacency graph = internal::wedge_graph(patch, weights);
  std::vector<int> boundary_wedges;
  for (Halfedge_index h : loops[0]) boundary_wedges.push_back(patch.wedge_at_source(h));
  const internal::Search_tree tree = internal::shortest_paths(graph, boundary_wedges);
  for (int v = 0; v < static_cast<int>(patch.number_of_wedges()); ++v)
    if (!tree.reached(v)) throw Topology_error("disc_cut: a wedge of the patch is not joined to its boundary");
  std::vector<char> in_tree(patch.mesh().number_of_edges(), 0);
  for (int v = 0; v < static_cast<int>(patch.number_of_wedges()); ++v)
    if (tree.parent_arc[v] >= 0) in_tree[static_cast<std::size_t>(tree.parent_arc[v])] = 1;
  struct Dual_edge {
    double loop_length;
    int face_a, face_b, wedge_a, wedge_b;
    Edge_index edge;
  };
  std::vector<Dual_edge> dual;
  for (const auto& e : patch.interior_edges()) {
    if (in_tree[static_cast<std::size_t>(e.edge)]) continue;
    dual.push_back({tree.distance[e.wedge_a] + get(weights, e.edge) + tree.distance[e.wedge_b], e.face_a,
                    e.face_b, e.wedge_a, e.wedge_b, e.edge});
  }
  std::stable_sort(dual.begin(), dual.end(), [](const Dual_edge& x, const Dual_edge& y) {
    return x.loop_length > y.loop_length;
  });
  internal::Union_find cotree(patch.number_of_faces());
  for (const Dual_edge& d : dual) {
    if (cotree.unite(static_cast<std::size_t>(d.face_a), static_cast<std::size_t>(d.face_b))) continue;
    // Left out of both trees: with its two tree paths, a generator.
    cut.push_back(d.edge);
    internal::add_interior_arcs(internal::tree_path(tree, d.wedge_a), cut);
    internal::add_interior_arcs(internal::tree_path(tree, d.wedge_b), cut);
  }
  std::sort(cut.begin(), cut.end());
  cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
  return cut;
}

/// Cuts the patch made of `faces` (a union of components of the mesh cut along `seams`) with
/// disc_cut() until it is a disc, adding the cuts to `seams` (and `seam_vertices`).
/// Returns the number of edges that became seams; 0 for a disc.
/// \throw Topology_error if the patch cannot be made a disc.
template <class EdgeWeightMap>
std::size_t cut_to_disc(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                        EdgeWeightMap weights, const std::vector<Face_index>& faces) {
  std::size_t added = 0;
  for (std::size_t step = 0;; ++step) {
    const Patch_view view(mesh, seams, seam_vertices, faces);
    if (view.is_disc()) return added;
    const std::vector<Edge_index> cut = disc_cut(view, weights);
    if (cut.empty() || step > 4 * faces.size())
      throw Topology_error("a patch of " + std::to_string(faces.size()) + " faces cannot be cut into a disc");
    for (Edge_index e : cut) {
      if (!seams[e]) ++added;
      set_seam(mesh, seams, seam_vertices, e, true);
    }
  }
}

struct Disc_cut_result {
  std::size_t patches_cut = 0;  ///< patches that were not discs
  std::size_t cut_edges = 0;    ///< edges added to the seams
};

/// Cuts every patch of `face_patch` (label_patches()) that is not a disc until it is one,
/// adding the cut edges to `seams` (and `seam_vertices`). Patches keep their faces.
/// \throw Topology_error if a patch cannot be made a disc.
template <class EdgeWeightMap, class FacePatchMap>
Disc_cut_result cut_patches_to_discs(const Surface_mesh& mesh, Seam_edge_map seams,
                                     Seam_vertex_map seam_vertices, EdgeWeightMap weights,
                                     FacePatchMap face_patch, std::size_t patch_count) {
  Disc_cut_result result;
  for (const auto& faces : faces_by_patch(mesh, face_patch, patch_count)) {
    const std::size_t added = cut_to_disc(mesh, seams, seam_vertices, weights, faces);
    result.cut_edges += added;
    if (added > 0) ++result.patches_cut;
  }
  return result;
}

}  // namespace plushseg
