// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9b of DESIGN.md: straightening the seams that local seams left. A local seam follows
// an isoline of the area change snapped to mesh edges, or a chord: on a triangle mesh such a
// cut zigzags from face to face, which a maker sees as a saw-tooth outline that is hard to cut
// and sew. Between the same two junctions, the cheapest path under the appearance weight W
// through the two pieces it separates is the seam a designer would draw; it replaces the old
// one when both new pieces still pass the developability test. Pieces, junctions and hard
// seams stay as they are; only the path between two junctions moves.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>
#include <plushseg/patches.h>
#include <plushseg/seam_graph.h>
#include <plushseg/seam_removal.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <vector>

namespace plushseg {

struct Seam_straightening_options {
  Developability_options test;
  /// A new path is tried only if it costs (sum of W) at most this fraction of the old one.
  double max_cost_ratio = 0.9;
  /// The new path stays within this many rings of faces around the old one: it smooths the
  /// seam without reshaping the pieces (which would then fail the test more often than not).
  std::size_t corridor_rings = 2;
  /// Passes over all seam segments (a straightened seam can let its neighbour move too).
  std::size_t passes = 2;
};

struct Seam_straightening_result {
  std::size_t segments = 0;       ///< seam segments between two different pieces, not hard
  std::size_t tried = 0;          ///< with a cheaper path that was tested
  std::size_t straightened = 0;   ///< moved: both new pieces passed
  std::size_t tests = 0;
  double cost_before = 0, cost_after = 0;  ///< sum of W over all moved segments
};


/// Straightens, in place, the seams between the pieces (a passing flattening each, cut from
/// the mesh by exactly `seams`): see the file comment. Pieces keep their place in `pieces`;
/// `hard` seams never move. `weights` is W per edge (the cost of a seam path).
template <class Tester, class EdgeWeightMap, class HardSeamMap>
Seam_straightening_result straighten_seams(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                           HardSeamMap hard, EdgeWeightMap weights,
                                           std::vector<Flattened_patch>& pieces, const Tester& tester,
                                           const Seam_straightening_options& options = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  Seam_straightening_result result;
  std::vector<int> piece_of(mesh.number_of_faces(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces) piece_of[f] = static_cast<int>(k);
  auto piece_across = [&](Halfedge_index h) { return mesh.is_border(h) ? -1 : piece_of[mesh.face(h)]; };

  for (std::size_t pass = 0; pass < options.passes; ++pass) {
    std::size_t moved_this_pass = 0;
    const auto segments = extract_seam_segments(mesh, seams);
    // How many segments each pair of pieces shares: a pair with one forms a disc together.
    std::map<std::pair<int, int>, int> shared;
    for (const auto& segment : segments) {
      const int a = piece_across(segment.halfedges.front()), b = piece_across(mesh.opposite(segment.halfedges.front()));
      if (a >= 0 && b >= 0) ++shared[{std::min(a, b), std::max(a, b)}];
    }
    for (const auto& segment : segments) {
      const Halfedge_index h0 = segment.halfedges.front();
      const int a = piece_across(h0), b = piece_across(mesh.opposite(h0));
      if (segment.closed || a < 0 || b < 0 || a == b || shared[{std::min(a, b), std::max(a, b)}] != 1) continue;
      // Still the seam it was when listed (an earlier move may have changed its pieces).
      bool valid = true, is_hard = false;
      for (Halfedge_index h : segment.halfedges) {
        valid = valid && seams[mesh.edge(h)] && piece_across(h) == a && piece_across(mesh.opposite(h)) == b;
        is_hard = is_hard || get(hard, mesh.edge(h));
      }
      if (!valid || is_hard) continue;
      if (pass == 0) ++result.segments;
      const Vertex_index s = mesh.source(h0), t = mesh.target(segment.halfedges.back());
      if (s == t) continue;
      std::vector<char> on_segment(mesh.number_of_edges(), 0);
      double old_cost = 0;
      for (Halfedge_index h : segment.halfedges) {
        on_segment[mesh.edge(h)] = 1;
        old_cost += get(weights, mesh.edge(h));
      }
      // The corridor around the old path.
      std::vector<Vertex_index> path_vertices{s};
      for (Halfedge_index h : segment.halfedges) path_vertices.push_back(mesh.target(h));
      const std::vector<char> in_corridor = internal::faces_near(mesh, path_vertices, options.corridor_rings);
      auto in_region = [&](Halfedge_index h) {
        if (mesh.is_border(h) || !in_corridor[mesh.face(h)]) return false;
        const int p = piece_of[mesh.face(h)];
        return p == a || p == b;
      };
      auto edge_allowed = [&](Edge_index e) {
        const Halfedge_index h = mesh.halfedge(e);
        return in_region(h) && in_region(mesh.opposite(h)) && (!seams[e] || on_segment[e]);
      };
      // Through a vertex only if it is inside the two pieces and on no other seam.
      auto vertex_allowed = [&](Vertex_index v) {
        if (mesh.is_border(v)) return false;
        for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
          if (!in_region(h)) return false;
          const Edge_index e = mesh.edge(h);
          if (seams[e] && !on_segment[e]) return false;
        }
        return true;
      };
      const std::vector<Halfedge_index> path = internal::cheapest_path(
          mesh, s, t, edge_allowed, vertex_allowed, [&](Edge_index e) { return get(weights, e); });
      if (path.empty()) continue;
      double new_cost = 0;
      for (Halfedge_index h : path) new_cost += get(weights, mesh.edge(h));
      if (!(new_cost <= options.max_cost_ratio * old_cost)) continue;
      ++result.tried;
      // Move the seam, then split the two pieces' faces along it.
      for (Halfedge_index h : segment.halfedges) set_seam(mesh, seams, seam_vertices, mesh.edge(h), false);
      for (Halfedge_index h : path) set_seam(mesh, seams, seam_vertices, mesh.edge(h), true);
      auto undo = [&] {
        for (Halfedge_index h : path) set_seam(mesh, seams, seam_vertices, mesh.edge(h), false);
        for (Halfedge_index h : segment.halfedges) set_seam(mesh, seams, seam_vertices, mesh.edge(h), true);
      };
      // The side of the new path that keeps piece a's name: the faces left of it (as a's
      // faces were left of the old path).
      std::vector<Face_index> region = pieces[a].faces;
      region.insert(region.end(), pieces[b].faces.begin(), pieces[b].faces.end());
      std::vector<int> side(mesh.number_of_faces(), -1);
      std::vector<Face_index> stack;
      std::vector<std::vector<Face_index>> parts(2);
      const Face_index seeds[2] = {mesh.face(path.front()), mesh.face(mesh.opposite(path.front()))};
      for (int k = 0; k < 2; ++k) {
        if (side[seeds[k]] >= 0) continue;
        side[seeds[k]] = k;
        stack.push_back(seeds[k]);
        while (!stack.empty()) {
          const Face_index f = stack.back();
          stack.pop_back();
          parts[k].push_back(f);
          for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
            if (seams[mesh.edge(h)] || mesh.is_border(mesh.opposite(h))) continue;
            const Face_index g = mesh.face(mesh.opposite(h));
            if (side[g] < 0 && (piece_of[g] == a || piece_of[g] == b)) {
              side[g] = k;
              stack.push_back(g);
            }
          }
        }
      }
      if (parts[0].size() + parts[1].size() != region.size() || parts[1].empty()) {
        undo();
        continue;
      }
      std::vector<Flattened_patch> moved;
      bool passes = true;
      for (int k = 0; k < 2; ++k) {
        std::vector<Face_index>& part = parts[k];
        std::sort(part.begin(), part.end());
        const Patch_view view(mesh, seams, seam_vertices, part);
        if (!view.is_disc()) {
          passes = false;
          break;
        }
        // From the old layouts: each new piece is mostly its old self.
        Developability_result test;
        if constexpr (supports_warm_start<Tester>::value)
          test = tester(view, options.test, internal::joined_layout(view, pieces[k ? b : a], &pieces[k ? a : b]));
        else
          test = tester(view, options.test);
        ++result.tests;
        if (!test.passes) {
          passes = false;
          break;
        }
        moved.push_back(make_flattened_patch(view, part, std::move(test)));
      }
      if (!passes) {
        undo();
        continue;
      }
      for (Face_index f : moved[0].faces) piece_of[f] = a;
      for (Face_index f : moved[1].faces) piece_of[f] = b;
      pieces[a] = std::move(moved[0]);
      pieces[b] = std::move(moved[1]);
      ++result.straightened;
      ++moved_this_pass;
      result.cost_before += old_cost;
      result.cost_after += new_cost;
    }
    if (moved_this_pass == 0) break;
  }
  sort_pieces(pieces);
  return result;
}

}  // namespace plushseg
