// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9c of DESIGN.md, after seam_straightening.h: the teeth of the outlines. A seam is a
// chain of mesh edges, and where the triangulation does not run along it, it steps from edge
// to edge. The worst steps are teeth: a face of one piece with two of its edges on the seam to
// the same neighbour, sticking into it. Moving such a face across replaces its two seam edges
// by its third, so the seam gets shorter and straighter, and the two outlines lose a spike and
// a notch.
//
// Mostly no flattening is needed. The piece that loses the face keeps its layout on the rest
// (a part of a valid layout is valid), and the three corners of the face already lie on the
// outline of the piece that gains it, whose layout therefore places the face. The move is made
// when both pieces, so laid out, still pass the developability measure (every face within h,
// none flipped, no outline crossing itself), stay discs, and keep each side of each seam at its
// 3D length as the tester did; where only the lengths (or a face by less than h more) are off,
// the piece is relaxed with its seam sides pulled to their lengths, as the final flattening
// does, and measured again. Hard seams, darts and mesh borders stay. Every move shortens the
// seams, so the sweeps end.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/layout_reuse.h>
#include <plushseg/internal/seam_overlay.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>
#include <plushseg/patches.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace plushseg {

struct Outline_teeth_options {
  Developability_options test;
  /// Sweeps over all faces at most (a move can make a new tooth next to it).
  std::size_t max_sweeps = 10;
  /// Each side of each seam segment keeps its 2D length within this (relative) of its 3D
  /// length, or within what it had if that was more: Arap_tester::run_tolerance, so that the
  /// final flattening, where it cannot do better, keeps the layouts as they are.
  double max_run_error = 0.002;
  /// Where the layout as it is leaves a seam side off its length, the piece is relaxed from
  /// it with the sides pulled to their lengths (flatten_arap() with runs, at this stiffness,
  /// as the final flattening does), for at most `relax_iterations`; 0: no relaxation.
  double length_weight = 20;
  std::size_t relax_iterations = 30;
};

struct Outline_teeth_result {
  std::size_t teeth = 0;   ///< teeth found in the first sweep
  std::size_t moved = 0;   ///< faces moved across, in all sweeps
  std::size_t sweeps = 0;
  double seam_length_before = 0, seam_length_after = 0;  ///< 3D, all seam edges (darts too)
};

/// Moves every tooth of the pieces' outlines across to the neighbour it sticks into, where
/// both pieces then pass with their layouts as they are, or relaxed (see the file comment).
/// Updates `seams`, `seam_vertices` and `pieces` (their faces and layouts; the pieces keep
/// their number and end in sort_pieces() order).
/// \pre the pieces are exactly the patches of `seams`, each with a passing layout.
template <class HardSeamMap>
Outline_teeth_result move_outline_teeth(const Surface_mesh& mesh, Seam_edge_map seams,
                                        Seam_vertex_map seam_vertices, HardSeamMap hard,
                                        std::vector<Flattened_patch>& pieces,
                                        const Outline_teeth_options& options = {}) {
  Outline_teeth_result result;
  std::vector<int> piece_of(mesh.number_of_faces(), -1);
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (Face_index f : pieces[p].faces) piece_of[f.idx()] = static_cast<int>(p);
  auto length = [&](Edge_index e) {
    return std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  };
  auto seam_length = [&] {
    double total = 0;
    for (Edge_index e : mesh.edges())
      if (seams[e] && !mesh.is_border(e)) total += length(e);
    return total;
  };
  result.seam_length_before = seam_length();
  // The piece across h's edge, or -1 for a mesh border.
  auto across = [&](Halfedge_index h) {
    const Halfedge_index o = mesh.opposite(h);
    return mesh.is_border(o) ? -1 : piece_of[mesh.face(o).idx()];
  };
  internal::Layout_reuse_options reuse;
  reuse.test = options.test;
  reuse.max_run_error = options.max_run_error;
  reuse.length_weight = options.length_weight;
  reuse.relax_iterations = options.relax_iterations;
  auto laid_out = [&](const Patch_view& view, const Flattened_patch& from, Developability_result& test) {
    return internal::reuse_layout(mesh, seams, seam_vertices, view, from, reuse, test);
  };
  for (std::size_t sweep = 0; sweep < options.max_sweeps; ++sweep) {
    std::size_t moved = 0;
    for (Face_index f : mesh.faces()) {
      const int a = piece_of[f.idx()];
      if (a < 0 || pieces[a].faces.size() < 2) continue;
      // A tooth: two seam edges to one neighbour b, not hard, and the third edge inside a.
      std::array<Halfedge_index, 3> h;
      int k = 0;
      for (Halfedge_index g : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) h[k++] = g;
      int inner = -1, b = -1, on_seam = 0;
      bool tooth = true;
      for (k = 0; k < 3 && tooth; ++k) {
        const Edge_index e = mesh.edge(h[k]);
        const int q = across(h[k]);
        if (!seams[e]) {
          tooth = inner < 0 && q == a;
          inner = k;
          continue;
        }
        tooth = q >= 0 && q != a && !hard[e] && (b < 0 || q == b);
        b = q;
        ++on_seam;
      }
      if (!tooth || on_seam != 2 || inner < 0) continue;
      if (sweep == 0) ++result.teeth;
      std::vector<Edge_index> removed, added{mesh.edge(h[inner])};
      for (k = 0; k < 3; ++k)
        if (k != inner) removed.push_back(mesh.edge(h[k]));
      std::sort(removed.begin(), removed.end());
      const internal::Seam_edge_overlay<> moved_seams{seams, &removed, &added};
      const internal::Seam_vertices_of<internal::Seam_edge_overlay<>> moved_vertices{&mesh, moved_seams};
      std::vector<Face_index> gained = pieces[b].faces;
      gained.push_back(f);
      std::sort(gained.begin(), gained.end());
      const Patch_view gainer(mesh, moved_seams, moved_vertices, gained);
      Developability_result gainer_test;
      if (!laid_out(gainer, pieces[b], gainer_test)) continue;
      std::vector<Face_index> kept = pieces[a].faces;
      kept.erase(std::remove(kept.begin(), kept.end(), f), kept.end());
      const Patch_view loser(mesh, moved_seams, moved_vertices, kept);
      Developability_result loser_test;
      if (!laid_out(loser, pieces[a], loser_test)) continue;
      const double face_area = std::sqrt(CGAL::squared_area(mesh.point(mesh.target(h[0])),
                                                            mesh.point(mesh.target(h[1])),
                                                            mesh.point(mesh.target(h[2]))));
      const double area_a = pieces[a].area - face_area, area_b = pieces[b].area + face_area;
      pieces[b] = make_flattened_patch(gainer, std::move(gained), std::move(gainer_test), area_b);
      pieces[a] = make_flattened_patch(loser, std::move(kept), std::move(loser_test), area_a);
      for (Edge_index e : removed) set_seam(mesh, seams, seam_vertices, e, false);
      set_seam(mesh, seams, seam_vertices, added.front(), true);
      piece_of[f.idx()] = b;
      ++moved;
    }
    ++result.sweeps;
    result.moved += moved;
    if (moved == 0) break;
  }
  sort_pieces(pieces);
  result.seam_length_after = seam_length();
  return result;
}

}  // namespace plushseg
