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
//
// The final flattening moves the teeth left at the very end (move_final_outline_teeth()), and
// more of them: the relaxation there goes on, re-weighted towards the faces beyond h, until
// the piece passes (Outline_teeth_options::reweight_rounds), and fans move too: the two or
// three faces of a piece round a seam vertex whose two seam edges lead to one neighbour and
// meet at a sharp angle (max_fan_faces, max_fan_angle). The neighbour takes the fan, and the
// seam runs along the fan's far edges instead of through the vertex; the fan's inner corners,
// on no outline of the neighbour, take their places from the losing piece's layout, fitted
// onto the neighbour's.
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
#include <map>
#include <utility>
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
  /// Fans of up to this many faces move too (see move_outline_teeth()); 1: only triangles.
  std::size_t max_fan_faces = 1;
  /// A fan moves only where its piece's angle at the seam vertex is below this (radians): the
  /// nearly straight ones gain little and cost as much.
  double max_fan_angle = CGAL_PI;
  /// No move leaves a piece that had at least this many faces and this 3D area with fewer or
  /// less: a scrap is not made by taking teeth off it (0: any).
  std::size_t keep_faces = 0;
  double keep_area = 0;
  /// The relaxation is tried only where the piece as laid out stays within this many times h.
  double relax_from = 2;
  /// Re-weighting rounds of the relaxation, which then goes on to a layout that passes the
  /// test (internal::Layout_reuse_options::reweight_rounds); 0: none.
  std::size_t reweight_rounds = 0;
};

struct Outline_teeth_result {
  std::size_t teeth = 0;   ///< teeth (and fans) found in the first sweep
  std::size_t moved = 0;   ///< teeth (and fans) moved across, in all sweeps
  std::size_t sweeps = 0;
  double seam_length_before = 0, seam_length_after = 0;  ///< 3D, all seam edges (darts too)
};

/// Moves every tooth of the pieces' outlines (and, with max_fan_faces > 1, every fan) across to
/// the neighbour it sticks into, where both pieces then pass with their layouts as they are,
/// or relaxed (see the file comment).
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
  reuse.relax_from = options.relax_from;
  reuse.reweight_rounds = options.reweight_rounds;
  auto laid_out = [&](const Patch_view& view, const Flattened_patch& from, const Flattened_patch* other,
                      Developability_result& test) {
    return internal::reuse_layout(mesh, seams, seam_vertices, view, from, reuse, test, other);
  };
  auto face_area = [&](Face_index f) {
    const Halfedge_index h = mesh.halfedge(f);
    return std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                        mesh.point(mesh.target(mesh.next(h)))));
  };
  // A move that failed fails again until piece a or b changes (the seams it meets are theirs):
  // each piece's number of changes, and each failed candidate's (face or vertex, a, b, both
  // numbers then).
  std::vector<std::size_t> changes(pieces.size(), 0);
  std::map<std::pair<int, std::size_t>, std::array<std::size_t, 4>> failed;
  // Moves `faces` from piece a to piece b, where the seam loses `removed` and gains `added`
  // (both sorted), if both pieces then pass. A fan's inner corners lie on no outline of b: b's
  // layout takes them from a's, fitted onto b's by a rigid motion.
  auto move = [&](std::pair<int, std::size_t> candidate, const std::vector<Face_index>& faces, int a, int b,
                  const std::vector<Edge_index>& removed, const std::vector<Edge_index>& added) {
    const std::array<std::size_t, 4> now{std::size_t(a), std::size_t(b), changes[a], changes[b]};
    if (const auto it = failed.find(candidate); it != failed.end() && it->second == now) return false;
    failed[candidate] = now;
    double area = 0;
    for (Face_index f : faces) area += face_area(f);
    const std::size_t faces_left = pieces[a].faces.size() - faces.size();
    if ((pieces[a].faces.size() >= options.keep_faces && faces_left < options.keep_faces) ||
        (pieces[a].area >= options.keep_area && pieces[a].area - area < options.keep_area))
      return false;
    const internal::Seam_edge_overlay<> moved_seams{seams, &removed, &added};
    const internal::Seam_vertices_of<internal::Seam_edge_overlay<>> moved_vertices{&mesh, moved_seams};
    std::vector<Face_index> gained = pieces[b].faces;
    gained.insert(gained.end(), faces.begin(), faces.end());
    std::sort(gained.begin(), gained.end());
    const Patch_view gainer(mesh, moved_seams, moved_vertices, gained);
    Developability_result gainer_test;
    if (!laid_out(gainer, pieces[b], faces.size() > 1 ? &pieces[a] : nullptr, gainer_test)) return false;
    std::vector<Face_index> kept = pieces[a].faces;
    kept.erase(std::remove_if(kept.begin(), kept.end(),
                              [&](Face_index f) { return std::find(faces.begin(), faces.end(), f) != faces.end(); }),
               kept.end());
    const Patch_view loser(mesh, moved_seams, moved_vertices, kept);
    Developability_result loser_test;
    if (!laid_out(loser, pieces[a], nullptr, loser_test)) return false;
    const double area_a = pieces[a].area - area, area_b = pieces[b].area + area;
    pieces[b] = make_flattened_patch(gainer, std::move(gained), std::move(gainer_test), area_b);
    pieces[a] = make_flattened_patch(loser, std::move(kept), std::move(loser_test), area_a);
    for (Edge_index e : removed) set_seam(mesh, seams, seam_vertices, e, false);
    for (Edge_index e : added) set_seam(mesh, seams, seam_vertices, e, true);
    for (Face_index f : faces) piece_of[f.idx()] = b;
    ++changes[a];
    ++changes[b];
    failed.erase(candidate);
    return true;
  };
  auto length_of = [&](const std::vector<Edge_index>& edges) {
    double total = 0;
    for (Edge_index e : edges) total += length(e);
    return total;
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
      std::vector<Edge_index> removed;
      for (k = 0; k < 3; ++k)
        if (k != inner) removed.push_back(mesh.edge(h[k]));
      std::sort(removed.begin(), removed.end());
      moved += move({0, f.idx()}, {f}, a, b, removed, {mesh.edge(h[inner])});
    }
    // Fans: the 2 to max_fan_faces faces of piece a round a seam vertex v whose only two seam
    // edges lead to one neighbour b and enclose less than a straight angle on a's side; b
    // takes them, and the seam runs along their far edges instead of through v.
    for (Vertex_index v : mesh.vertices()) {
      if (options.max_fan_faces < 2) break;
      if (!seam_vertices[v] || mesh.is_border(v)) continue;
      std::vector<Edge_index> removed;
      bool fan = true;
      for (Halfedge_index g : CGAL::halfedges_around_source(v, mesh)) {
        const Edge_index e = mesh.edge(g);
        if (!seams[e]) continue;
        fan = fan && !hard[e] && !mesh.is_border(e) && removed.size() < 2;
        removed.push_back(e);
      }
      if (!fan || removed.size() != 2) continue;
      // The faces round v by piece, and each piece's angle at v.
      int pieces_at[2] = {-1, -1};
      std::vector<Face_index> faces_at[2];
      double angle[2] = {0, 0};
      for (Halfedge_index g : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
        const Face_index f = mesh.face(g);
        const int q = piece_of[f.idx()];
        const int side = (pieces_at[0] < 0 || q == pieces_at[0])   ? 0
                         : (pieces_at[1] < 0 || q == pieces_at[1]) ? 1
                                                                   : -1;
        if (side < 0 || q < 0) {
          fan = false;
          break;
        }
        pieces_at[side] = q;
        faces_at[side].push_back(f);
        const Vector_3 x = mesh.point(mesh.source(g)) - mesh.point(v);
        const Vector_3 y = mesh.point(mesh.target(mesh.next(g))) - mesh.point(v);
        angle[side] += std::atan2(std::sqrt(CGAL::cross_product(x, y).squared_length()), x * y);
      }
      if (!fan || pieces_at[1] < 0) continue;
      const int side = angle[0] < angle[1] ? 0 : 1;
      const int a = pieces_at[side], b = pieces_at[1 - side];
      std::vector<Face_index>& faces = faces_at[side];
      if (faces.size() < 2 || faces.size() > options.max_fan_faces || angle[side] >= options.max_fan_angle ||
          faces.size() >= pieces[a].faces.size())
        continue;
      // The fan's far edges, all inside a, become the seam.
      std::vector<Edge_index> added;
      for (Face_index f : faces) {
        Halfedge_index g = mesh.halfedge(f);
        while (mesh.source(g) == v || mesh.target(g) == v) g = mesh.next(g);
        const Edge_index e = mesh.edge(g);
        fan = fan && !seams[e] && !mesh.is_border(e);
        added.push_back(e);
      }
      if (!fan || length_of(added) >= length_of(removed)) continue;
      if (sweep == 0) ++result.teeth;
      std::sort(removed.begin(), removed.end());
      std::sort(added.begin(), added.end());
      std::sort(faces.begin(), faces.end());
      moved += move({1, v.idx()}, faces, a, b, removed, added);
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
