// SPDX-License-Identifier: GPL-3.0-or-later
//
// One patch of a mesh, cut open along its seams: what the developability testers and the
// flattenings work on. The view does not copy the mesh: it indexes the patch's faces and the
// wedges of its vertices (a vertex on a dart or a cut has one wedge per side), as
// CGAL::Seam_mesh sees them, and lists its boundary loops.
#pragma once

#include <plushseg/errors.h>
#include <plushseg/types.h>

#include <CGAL/boost/graph/Seam_mesh.h>
#include <CGAL/boost/graph/iterator.h>

#include <array>
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace plushseg {

using Seam_edge_map = Surface_mesh::Property_map<Edge_index, bool>;
using Seam_vertex_map = Surface_mesh::Property_map<Vertex_index, bool>;
using Seam_mesh = CGAL::Seam_mesh<Surface_mesh, Seam_edge_map, Seam_vertex_map>;

/// Sets `seam_vertices[v]` to whether any seam edge touches v (CGAL::Seam_mesh needs both maps
/// to agree). Call after editing `seams`.
inline void update_seam_vertices(const Surface_mesh& mesh, Seam_edge_map seams,
                                 Seam_vertex_map seam_vertices) {
  for (Vertex_index v : mesh.vertices()) seam_vertices[v] = false;
  for (Edge_index e : mesh.edges())
    if (seams[e]) {
      seam_vertices[mesh.vertex(e, 0)] = true;
      seam_vertices[mesh.vertex(e, 1)] = true;
    }
}

/// A patch cut open along its seams.
///
/// Faces are numbered 0..F-1 in the order given; corner k of face i is the target of
/// `halfedges(i)[k]` and belongs to wedge `wedges(i)[k]`. Boundary loops list, for each
/// boundary edge, the patch-side halfedge, in order with the patch on the left (the order of a
/// counter-clockwise polygon when the faces are flattened counter-clockwise).
class Patch_view {
 public:
  struct Interior_edge {
    Edge_index edge;
    int wedge_a, wedge_b;  ///< the wedges at its ends
    int face_a, face_b;    ///< the two patch faces it joins (local indices)
  };

  /// \pre `faces` is a union of components of the mesh cut along `seams` (e.g. one patch of
  ///      label_patches()); `seam_vertices` agrees with `seams` (update_seam_vertices()).
  ///      Both are readable property maps of bool (Seam_edge_map and Seam_vertex_map, or any
  ///      other, e.g. a view with some seams removed).
  /// \throw Invalid_argument if a face of the patch shares a non-seam edge with a face
  ///        outside it.
  template <class FaceRange, class EdgeSeamMap, class VertexSeamMap>
  Patch_view(const Surface_mesh& mesh, EdgeSeamMap seams, VertexSeamMap seam_vertices,
             const FaceRange& faces)
      : mesh_(&mesh) {
    (void)seam_vertices;  // the wedges follow from `seams`, with which it agrees
    for (Face_index f : faces) faces_.push_back(f);
    by_face_.reserve(faces_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i) by_face_.emplace_back(faces_[i], static_cast<int>(i));
    std::sort(by_face_.begin(), by_face_.end());
    // Local face indices through a per-thread scratch table over the mesh's faces (reset
    // again on the way out): the view costs O(patch), not O(mesh), and needs no search.
    thread_local std::vector<int> local_of;
    if (local_of.size() < mesh.number_of_faces()) local_of.assign(mesh.number_of_faces(), -1);
    struct Reset {
      std::vector<int>& table;
      const std::vector<Face_index>& faces;
      ~Reset() {
        for (Face_index f : faces) table[f] = -1;
      }
    } reset{local_of, faces_};
    for (std::size_t i = 0; i < faces_.size(); ++i) local_of[faces_[i]] = static_cast<int>(i);
    halfedges_.resize(faces_.size());
    wedges_.resize(faces_.size());
    boundary_.resize(faces_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i) {
      Halfedge_index h = mesh.halfedge(faces_[i]);
      if (mesh.next(mesh.next(mesh.next(h))) != h)
        throw Topology_error("Patch_view: the patch has a face that is not a triangle");
      for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
        halfedges_[i][k] = h;
        boundary_[i][k] = get(seams, mesh.edge(h)) || mesh.is_border(mesh.opposite(h));
      }
    }
    // One reading per edge: both sides of an edge take the flag read for the lower halfedge.
    // The seams may change while the view is built (a test run ahead on another thread reads
    // them as they are being cut, and is discarded then); two readings that disagree would
    // leave an edge a boundary from one side only, around which the loops below never close.
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const Halfedge_index h = halfedges_[i][k], o = mesh.opposite(h);
        if (mesh.is_border(o) || o < h) continue;
        const int j = local_of[mesh.face(o)];
        if (j >= 0) boundary_[j][corner_of(j, o)] = boundary_[i][k];
      }
    // Wedges: the corners at a vertex joined across the interior edges around it (what
    // CGAL::Seam_mesh calls a vertex, found here without walking around every vertex).
    // Corner k of face i is 3i + k; wedges are numbered in the order of their first corner.
    std::vector<int> parent(3 * faces_.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&parent](int c) {
      while (parent[c] != c) c = parent[c] = parent[parent[c]];
      return c;
    };
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        if (boundary_[i][k]) continue;
        const Halfedge_index o = mesh.opposite(halfedges_[i][k]);
        const int j = local_of[mesh.face(o)];
        if (j < 0) throw Invalid_argument("Patch_view: a non-seam edge leaves the patch");
        // The target of h is the source of o, i.e. the target of o's predecessor in face j.
        const int a = find(static_cast<int>(3 * i) + k), b = find(3 * j + (corner_of(j, o) + 2) % 3);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    std::vector<int> wedge_of_root(3 * faces_.size(), -1);
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        int& wedge = wedge_of_root[find(static_cast<int>(3 * i) + k)];
        if (wedge < 0) {
          wedge = static_cast<int>(wedge_vertex_.size());
          wedge_vertex_.push_back(mesh.target(halfedges_[i][k]));
        }
        wedges_[i][k] = wedge;
      }
    // Junctions on the boundary: vertices where the seams (and the mesh border) do not just
    // pass through, i.e. where their valence is not 2.
    junction_.resize(faces_.size());
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        junction_[i][k] = 0;
        if (!boundary_[i][k]) continue;
        const Vertex_index v = mesh.source(halfedges_[i][k]);
        int valence = 0;
        for (Halfedge_index g : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
          valence += get(seams, mesh.edge(g)) || mesh.is_border(mesh.edge(g));
        junction_[i][k] = valence != 2;
      }
    // Boundary halfedges and interior edges.
    std::size_t boundary_count = 0;
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const Halfedge_index h = halfedges_[i][k];
        if (boundary_[i][k]) {
          ++boundary_count;
          continue;
        }
        const Halfedge_index o = mesh.opposite(h);
        const int other = local_of[mesh.face(o)];
        if (h < o)
          interior_.push_back({mesh.edge(h), wedge_at_source(static_cast<int>(i), k),
                               wedges_[i][k], static_cast<int>(i), other});
      }
    edge_count_ = (3 * faces_.size() + boundary_count) / 2;
    // Loops: from a boundary halfedge, the next one leaves its target within the same wedge.
    std::vector<std::array<char, 3>> visited(faces_.size(), {0, 0, 0});
    for (std::size_t i = 0; i < faces_.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        if (!boundary_[i][k] || visited[i][k]) continue;
        std::vector<Halfedge_index> loop;
        int fi = static_cast<int>(i), fk = k;
        do {
          visited[fi][fk] = 1;
          const Halfedge_index h = halfedges_[fi][fk];
          loop.push_back(h);
          Halfedge_index g = mesh.next(h);
          int gi = fi, gk = (fk + 1) % 3;
          for (std::size_t turns = 0; !boundary_[gi][gk]; ++turns) {
            if (turns > 3 * faces_.size()) throw Topology_error("Patch_view: a boundary loop does not close");
            g = mesh.next(mesh.opposite(g));
            gi = local_of[mesh.face(g)];
            gk = corner_of(gi, g);
          }
          fi = gi;
          fk = gk;
        } while (!(fi == static_cast<int>(i) && fk == k) && loop.size() <= 3 * faces_.size());
        loops_.push_back(std::move(loop));
      }
  }

  const Surface_mesh& mesh() const { return *mesh_; }
  std::size_t number_of_faces() const { return faces_.size(); }
  std::size_t number_of_wedges() const { return wedge_vertex_.size(); }
  std::size_t number_of_edges() const { return edge_count_; }
  const std::vector<Face_index>& faces() const { return faces_; }
  const std::array<Halfedge_index, 3>& halfedges(std::size_t face) const { return halfedges_[face]; }
  const std::array<int, 3>& wedges(std::size_t face) const { return wedges_[face]; }
  Vertex_index vertex(std::size_t wedge) const { return wedge_vertex_[wedge]; }
  const Point_3& point(std::size_t wedge) const { return mesh_->point(wedge_vertex_[wedge]); }
  const std::vector<Interior_edge>& interior_edges() const { return interior_; }
  const std::vector<std::vector<Halfedge_index>>& boundary_loops() const { return loops_; }
  /// Local index of a mesh face, or -1 if it is not in the patch.
  int local_face(Face_index f) const {
    const auto it = std::lower_bound(by_face_.begin(), by_face_.end(), std::make_pair(f, -1));
    return it != by_face_.end() && it->first == f ? it->second : -1;
  }
  /// Wedge of the corner at the source of the k-th halfedge of face i.
  int wedge_at_source(int face, int k) const { return wedges_[face][(k + 2) % 3]; }
  /// Wedge at the target of a patch halfedge (a halfedge of one of the patch's faces).
  int wedge_at_target(Halfedge_index h) const {
    const int i = local_face(mesh_->face(h));
    return wedges_[i][corner_of(i, h)];
  }
  int wedge_at_source(Halfedge_index h) const { return wedge_at_target(mesh_->prev(h)); }

  /// Whether the k-th halfedge of face `face` lies on the patch boundary (a seam or the mesh
  /// border).
  bool is_boundary(std::size_t face, int k) const { return boundary_[face][k] != 0; }
  /// The same for a halfedge of one of the patch's faces.
  bool is_boundary(Halfedge_index h) const {
    const int i = local_face(mesh_->face(h));
    return boundary_[i][corner_of(i, h)] != 0;
  }

  /// The boundary cut at junctions: runs of consecutive boundary halfedges, each the side of
  /// one seam segment (a loop through no junction is one run).
  std::vector<std::vector<Halfedge_index>> boundary_runs() const {
    std::vector<std::vector<Halfedge_index>> runs;
    for (const auto& loop : loops_) {
      std::size_t first = 0;
      while (first < loop.size() && !starts_at_junction(loop[first])) ++first;
      if (first == loop.size()) {
        runs.push_back(loop);
        continue;
      }
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Halfedge_index h = loop[(first + i) % loop.size()];
        if (i == 0 || starts_at_junction(h)) runs.emplace_back();
        runs.back().push_back(h);
      }
    }
    return runs;
  }
  /// Whether a boundary halfedge of the patch starts at a junction of the seams.
  bool starts_at_junction(Halfedge_index h) const {
    const int i = local_face(mesh_->face(h));
    return junction_[i][corner_of(i, h)] != 0;
  }

  long euler_characteristic() const {
    return static_cast<long>(wedge_vertex_.size()) - static_cast<long>(edge_count_) +
           static_cast<long>(faces_.size());
  }
  /// A topological disc: one boundary loop and Euler characteristic 1.
  bool is_disc() const { return loops_.size() == 1 && euler_characteristic() == 1; }
  /// Genus of the patch (from χ = 2 − 2g − b).
  long genus() const {
    return (2 - euler_characteristic() - static_cast<long>(loops_.size())) / 2;
  }

 private:
  // Which of face i's halfedges h is.
  int corner_of(int i, Halfedge_index h) const {
    return halfedges_[i][0] == h ? 0 : (halfedges_[i][1] == h ? 1 : 2);
  }

  const Surface_mesh* mesh_;
  std::vector<Face_index> faces_;
  std::vector<std::pair<Face_index, int>> by_face_;  // sorted, for local_face()
  std::vector<std::array<Halfedge_index, 3>> halfedges_;
  std::vector<std::array<int, 3>> wedges_;
  std::vector<std::array<char, 3>> boundary_;
  std::vector<std::array<char, 3>> junction_;  // boundary halfedge starts at a junction
  std::vector<Vertex_index> wedge_vertex_;
  std::vector<Interior_edge> interior_;
  std::vector<std::vector<Halfedge_index>> loops_;
  std::size_t edge_count_ = 0;
};

}  // namespace plushseg
