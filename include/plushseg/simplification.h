// SPDX-License-Identifier: GPL-3.0-or-later
//
// Simplification for large inputs (`--target-faces`). The segmentation stages (structural
// seams, local seams, seam removal) run on a copy reduced by CGAL's edge-collapse
// simplification; the pieces they find are then carried back onto the original mesh, whose
// faces are the ones cut, flattened and printed.
//
// Carrying back (transfer_seams() in pipeline.h): every original face takes the piece of the
// copy's face nearest to its centroid, and each piece is then made one region
// (make_labels_connected()); seams inside a piece (darts, disc cuts) are traced as cheapest
// paths. Boundaries between labels of the input (materials, groups) are constrained edges of
// the simplification, so they are the same edges in both meshes.
#pragma once

#include <plushseg/config.h>
#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>
#include <plushseg/types.h>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace plushseg {

struct Simplification_options {
  /// Collapse edges until the copy has at most this many faces (about).
  std::size_t target_faces = 20000;
};

/// A copy of `prepared` with at most about `options.target_faces` faces (Lindstrom–Turk cost
/// and placement, no collapse that flips a face normal, input label boundaries and mesh
/// borders kept). It shares `prepared`'s normalisation, so working coordinates of one are
/// working coordinates of the other; its input maps are those of the vertices and faces that
/// survived. A mesh already small enough is copied as it is.
/// \throw Invalid_argument when target_faces is smaller than 4.
PLUSHSEG_DECL Prepared_mesh simplify_mesh(const Prepared_mesh& prepared,
                                          const Simplification_options& options = {});

/// For every point, the face of `mesh` nearest to it (an AABB tree's closest point).
/// \throw Invalid_argument when `mesh` has no faces.
PLUSHSEG_DECL std::vector<Face_index> nearest_faces(const Surface_mesh& mesh, const std::vector<Point_3>& points);

/// Makes each label of `face_label` (one per face of `mesh`) one edge-connected region, not
/// crossing `barrier` edges: every part but the largest of a label joins the label it shares
/// most non-barrier edges with. Parts that touch no other label keep their label (they are
/// whole components). Returns how many faces changed label.
template <class EdgeBarrierMap>
std::size_t make_labels_connected(const Surface_mesh& mesh, EdgeBarrierMap barrier,
                                  std::vector<std::size_t>& face_label) {
  if (face_label.size() != mesh.number_of_faces())
    throw Invalid_argument("make_labels_connected: one label per face is needed");
  std::size_t changed = 0;
  const std::size_t nf = mesh.number_of_faces();
  for (int round = 0; round < 32; ++round) {
    // Parts: faces connected across non-barrier edges with the same label.
    std::vector<std::size_t> part(nf, nf), part_size;
    std::vector<std::size_t> stack;
    for (std::size_t seed = 0; seed < nf; ++seed) {
      if (part[seed] != nf) continue;
      const std::size_t id = part_size.size();
      part_size.push_back(0);
      part[seed] = id;
      stack.assign(1, seed);
      while (!stack.empty()) {
        const Face_index f(static_cast<Surface_mesh::size_type>(stack.back()));
        stack.pop_back();
        ++part_size[id];
        for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
          const Halfedge_index o = mesh.opposite(h);
          if (mesh.is_border(o) || get(barrier, mesh.edge(h))) continue;
          const std::size_t g = mesh.face(o);
          if (part[g] == nf && face_label[g] == face_label[f]) {
            part[g] = id;
            stack.push_back(g);
          }
        }
      }
    }
    // The largest part of each label keeps it (ties: the first found).
    std::vector<std::size_t> label_of_part(part_size.size()), best_part;
    for (std::size_t f = 0; f < nf; ++f) label_of_part[part[f]] = face_label[f];
    for (std::size_t p = 0; p < part_size.size(); ++p) {
      const std::size_t l = label_of_part[p];
      if (l >= best_part.size()) best_part.resize(l + 1, part_size.size());
      if (best_part[l] == part_size.size() || part_size[p] > part_size[best_part[l]]) best_part[l] = p;
    }
    // Every other part joins the label it shares most edges with.
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> shared(part_size.size());
    for (Edge_index e : mesh.edges()) {
      if (mesh.is_border(e) || get(barrier, e)) continue;
      const Halfedge_index h = mesh.halfedge(e);
      const std::size_t a = part[mesh.face(h)], b = part[mesh.face(mesh.opposite(h))];
      if (a == b) continue;
      for (const auto& link : {std::pair(a, b), std::pair(b, a)}) {
        const std::size_t to = link.second;
        auto& list = shared[link.first];
        auto it = std::find_if(list.begin(), list.end(), [to](const auto& x) { return x.first == to; });
        if (it == list.end()) list.emplace_back(to, 1);
        else ++it->second;
      }
    }
    std::vector<std::size_t> new_label = label_of_part;
    bool any = false;
    for (std::size_t p = 0; p < part_size.size(); ++p) {
      if (best_part[label_of_part[p]] == p || shared[p].empty()) continue;
      const auto best = std::max_element(shared[p].begin(), shared[p].end(), [](const auto& x, const auto& y) {
        return x.second != y.second ? x.second < y.second : x.first > y.first;
      });
      new_label[p] = label_of_part[best->first];
      any = true;
    }
    if (!any) break;
    for (std::size_t f = 0; f < nf; ++f) {
      if (new_label[part[f]] != face_label[f]) ++changed;
      face_label[f] = new_label[part[f]];
    }
  }
  return changed;
}

}  // namespace plushseg

#ifndef PLUSHSEG_SEPARATE_COMPILATION
#include <plushseg/internal/simplification_impl.h>
#endif
