// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 7 of DESIGN.md: local seams (paper §3.2). Every patch is tested; one that fails is
// first given darts where its distortion sits at a few cone-like vertices (a slit from the
// boundary to each relieves it, as pattern makers do), and otherwise cut in two. The paper cuts
// along an isoline of the area change; such cuts follow the noise of the distortion and leave
// ring-shaped and ragged parts. By default a failing patch is cut instead by a straight line
// across its flattened layout, perpendicular to the layout's major axis
// (Local_seam_options::peel), re-traced along the line. Where one side passes, the line moves
// across to let it grow as large as the test allows (peeling the largest piece that passes),
// and the rest is cut again in turn. A straight cut of a convex piece leaves two convex pieces,
// so the pieces stay compact and smooth-edged. Where no such cut works, the isoline, then a
// chord through the most distorted face (a path from boundary to boundary, which always cuts a
// disc into two discs), then two connected halves grown from two far faces are used. Each
// split makes both parts smaller, and a single triangle flattens exactly, so the loop ends.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/internal/graph_search.h>
#include <plushseg/internal/parallel.h>
#include <plushseg/internal/patch_cuts.h>
#include <plushseg/internal/seam_overlay.h>
#include <plushseg/internal/speculation.h>
#include <plushseg/patches.h>
#include <plushseg/piece_shape.h>
#include <plushseg/progress.h>

#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

namespace plushseg {

/// How a failing patch is cut in two (see the file comment).
enum class Split_method {
  straight,  ///< straight lines across its layout, peeling the largest piece that passes
  isoline    ///< the paper's: an isoline of the area change
};

/// Which way straight cuts run across a failing patch's layout (Split_method::straight).
enum class Peel_direction {
  across,  ///< across its major axis: shorter pieces, where cuts along it leave long strips
  along    ///< along it: gores, as on a surface of revolution
};

struct Local_seam_options {
  Developability_options test;
  Split_method split = Split_method::straight;
  /// Neither is best everywhere. Across leaves shorter, compact pieces where cuts along the
  /// axis leave strips the patch's length that no removal joins again (whole pipeline, mean
  /// solidity / pieces, across then along: triceratops 0.74 / 83, 0.54 / 76; dino 0.72 / 97,
  /// 0.53 / 81; scorpion 0.68 / 116, 0.40 / 89; bear 0.78 / 68, 0.75 / 58; torus 0.87 / 21,
  /// 0.64 / 12). Along cuts a capsule into 8 identical gores, across into 18 pieces.
  Peel_direction peel = Peel_direction::across;
  /// Darts tried on a failing patch before it is cut in two, one after the other (0: none).
  /// Each is a shortest path from the interior vertex with the largest angle defect among the
  /// most distorted faces to the nearest boundary point. Measured (straight cuts, the whole
  /// pipeline): 0 / 1 / 3 darts gave 101 / 88 / 89 pieces on bear, 140 / 123 / 110 on
  /// triceratops, 103 / 90 / 81 on elephant. With every later stage, over the nine models
  /// of the README: 3 / 6 darts, 611 / 611 pieces, 46 / 38 scraps, mean solidity 0.831 /
  /// 0.836, spiky surface 6.0 / 4.5 %: a patch that passes with more darts is not cut into
  /// parts that removal cannot join again.
  std::size_t max_darts = 6;
  /// A straight cut peels a piece of at most this share of the patch's area.
  double max_peel_share = 0.9;
  /// Each part of a split has at least this fraction of the faces (isolines, straight cuts).
  double min_part_fraction = 0.1;
  /// Isoline levels tried, as quantiles of the face area change (by face count).
  std::vector<double> quantiles = {0.5, 0.35, 0.65, 0.2, 0.8};
  /// An isoline cut is smoothed onto the cheapest path under W within this many face rings of
  /// it (internal::smooth_cut()); 0 keeps the zigzag of the snapped isoline, and of a straight
  /// cut, which is otherwise re-traced along its line (internal::hug_line()).
  std::size_t smoothing_rings = 2;
  /// Patches of at least this many faces are not split by a chord that nicks off less than
  /// min_part_fraction of them while a chord ending far along the boundary would not: on large
  /// patches such chords take slivers off one after another, each followed by another test of
  /// nearly the whole patch (local seams grew as n³ beyond 20k vertices). Smaller patches keep
  /// the nearest chord. Measured on the seven bundled toys, pieces after removal in total:
  /// 529 with 100, 499 with 300, 498–500 with 600 to 2000; local seams on Triceratops take
  /// 0.20 s with 300 and 0.29 s with 2000.
  std::size_t even_chord_faces = 300;
  /// Worker threads testing and splitting patches ahead of their turn (0: all available).
  /// Results do not depend on it.
  std::size_t threads = 0;
};

/// A patch that passed, with its flattening: uv per wedge, and per face the wedges of its
/// corners (corner k is the target of the face's k-th halfedge from mesh.halfedge(f)).
struct Flattened_patch {
  std::vector<Face_index> faces;
  std::vector<std::array<int, 3>> corner_wedges;
  std::vector<Vertex_index> wedge_vertices;
  std::vector<Eigen::Vector2d> uv;
  double delta = 0;
  double area = 0;  ///< 3D area
  std::size_t flipped_faces = 0;
  const char* tester = "";
};

struct Local_seam_result {
  std::vector<Flattened_patch> patches;
  std::size_t tests = 0;
  std::size_t straight_splits = 0;
  std::size_t isoline_splits = 0;
  std::size_t chord_splits = 0;
  std::size_t halving_splits = 0;
  std::size_t darts = 0;             ///< darts that made a patch pass
  std::size_t local_seam_edges = 0;  ///< edges added by splits and darts
  std::size_t disc_cut_edges = 0;    ///< edges added to make parts discs
  std::size_t rejected_by_bound = 0;
};

/// Splits a failing disc patch in two (see the file comment) without testing the parts: the
/// straight cut whose parts have the best shapes under `shape_policy` (Split_method::straight),
/// else an isoline, a chord or two halves. Returns the cut edges (not yet marked) and which
/// kind of split was used ("straight", "isoline", "chord", "halves").
template <class EdgeWeightMap, class ShapePolicy = Compact_shape>
std::pair<std::vector<Edge_index>, const char*> split_patch(const Patch_view& view,
                                                           const Developability_result& test,
                                                           EdgeWeightMap weights,
                                                           const Local_seam_options& options,
                                                           const ShapePolicy& shape_policy = {}) {
  PLUSHSEG_REQUIRE_PIECE_SHAPE_POLICY(ShapePolicy);
  const int nf = static_cast<int>(view.number_of_faces());
  auto is_disc_part = [&](const std::vector<int>& part_faces, const std::vector<Edge_index>& cut) {
    return internal::is_disc_part(view, part_faces, cut);
  };

  // 0. The straight cut across the layout that leaves the best-shaped parts.
  if (options.split == Split_method::straight && view.is_disc()) {
    std::vector<Eigen::Vector2d> layout = test.uv;
    if (layout.size() != view.number_of_wedges()) {
      const Patch_geometry g(view);
      Flattening lscm = flatten_lscm(view, g);
      if (lscm.ok) layout = std::move(lscm.uv);
    }
    const std::size_t min_part = std::max<std::size_t>(1, static_cast<std::size_t>(options.min_part_fraction * nf));
    std::vector<Edge_index> cut = internal::best_shaped_cut(view, layout, shape_policy, min_part, options.smoothing_rings > 0);
    if (!cut.empty()) return {cut, "straight"};
  }
  // 1. Isolines of the area change.
  const std::vector<double>& d = test.face_area_change;
  if (static_cast<int>(d.size()) == nf && nf >= 2) {
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const int min_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<Edge_index> best_cut;
    for (double q : options.quantiles) {
      const double level = sorted[std::clamp(static_cast<int>(q * nf), 0, nf - 1)];
      std::vector<char> above(nf, 0);
      for (int f = 0; f < nf; ++f) above[f] = d[f] >= level;
      for (int flip = 0; flip < 2; ++flip) {
        // The largest component of one side against everything else.
        std::vector<char> side(nf, 0);
        for (int f = 0; f < nf; ++f) side[f] = flip ? !above[f] : above[f];
        const auto parts = internal::components_within(view, side);
        if (parts.empty()) continue;
        const auto& largest = *std::max_element(
            parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
        std::vector<char> chosen(nf, 0);
        for (int f : largest) chosen[f] = 1;
        std::vector<char> rest(nf, 0);
        std::vector<int> rest_faces;
        for (int f = 0; f < nf; ++f)
          if (!chosen[f]) {
            rest[f] = 1;
            rest_faces.push_back(f);
          }
        if (static_cast<int>(largest.size()) < min_part || static_cast<int>(rest_faces.size()) < min_part)
          continue;
        if (internal::components_within(view, rest).size() != 1) continue;
        const std::vector<Edge_index> cut = internal::cut_between(view, chosen);
        if (!is_disc_part(largest, cut) || !is_disc_part(rest_faces, cut)) continue;
        double cost = 0;
        for (Edge_index e : cut) cost += get(weights, e);
        if (cost < best_cost) {
          best_cost = cost;
          best_cut = cut;
        }
      }
      if (!best_cut.empty()) {
        // Smoothed, if both parts are still connected discs of useful size.
        if (options.smoothing_rings > 0) {
          const std::vector<Edge_index> smooth = internal::smooth_cut(view, best_cut, weights, options.smoothing_rings);
          std::vector<char> is_cut(view.mesh().number_of_edges(), 0);
          for (Edge_index e : smooth) is_cut[e] = 1;
          // The parts: faces joined across interior edges not cut.
          std::vector<int> part(nf, -1);
          int parts = 0;
          std::vector<std::vector<int>> adjacent(nf);
          for (const auto& e : view.interior_edges())
            if (!is_cut[e.edge]) {
              adjacent[e.face_a].push_back(e.face_b);
              adjacent[e.face_b].push_back(e.face_a);
            }
          std::vector<std::vector<int>> members;
          for (int f0 = 0; f0 < nf; ++f0) {
            if (part[f0] >= 0) continue;
            members.emplace_back();
            std::vector<int> stack{f0};
            part[f0] = parts;
            while (!stack.empty()) {
              const int f = stack.back();
              stack.pop_back();
              members.back().push_back(f);
              for (int g : adjacent[f])
                if (part[g] < 0) {
                  part[g] = parts;
                  stack.push_back(g);
                }
            }
            ++parts;
          }
          const int min_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
          if (parts == 2 && static_cast<int>(members[0].size()) >= min_part &&
              static_cast<int>(members[1].size()) >= min_part && is_disc_part(members[0], smooth) &&
              is_disc_part(members[1], smooth))
            return {smooth, "isoline"};
        }
        return {best_cut, "isoline"};
      }
    }
  }

  // 2. A chord through the most distorted face: two disjoint paths from one of its interior
  //    wedges to the boundary. On a patch of even_chord_faces or more, a chord that nicks only
  //    a few faces off (less than min_part_fraction) is tried again with its second path
  //    ending far along the boundary from the first (a quarter of the loop's length either
  //    way).
  if (nf >= 2) {
    std::vector<char> on_boundary(view.number_of_wedges(), 0);
    std::vector<int> loop_of(view.number_of_wedges(), -1);
    std::vector<double> position(view.number_of_wedges(), 0.0);  // arc length along the loop
    std::vector<double> loop_length;
    for (const auto& loop : view.boundary_loops()) {
      double length = 0;
      for (Halfedge_index h : loop) {
        const int w = view.wedge_at_source(h);
        if (!on_boundary[w]) {
          on_boundary[w] = 1;
          loop_of[w] = static_cast<int>(loop_length.size());
          position[w] = length;
        }
        const Surface_mesh& m = view.mesh();
        length += std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
      }
      loop_length.push_back(length);
    }
    auto far_along = [&](int from, int w) {
      if (loop_of[w] != loop_of[from]) return true;
      const double l = loop_length[loop_of[w]], gap = std::abs(position[w] - position[from]);
      return std::min(gap, l - gap) >= 0.25 * l;
    };
    const internal::Adjacency graph = internal::wedge_graph(view, weights);
    // Start from the most distorted faces; without a flattening (the bound rejected the
    // patch), from the faces farthest from the boundary, which split it most evenly.
    std::vector<double> priority(nf, 0.0);
    if (static_cast<int>(d.size()) == nf) {
      for (int f = 0; f < nf; ++f) priority[f] = std::abs(d[f]);
    } else {
      std::vector<int> sources;
      for (int w = 0; w < static_cast<int>(on_boundary.size()); ++w)
        if (on_boundary[w]) sources.push_back(w);
      const internal::Search_tree depth = internal::shortest_paths(graph, sources);
      for (int f = 0; f < nf; ++f)
        for (int w : view.wedges(f))
          if (depth.reached(w)) priority[f] += depth.distance[w];
    }
    std::vector<int> order(nf);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return priority[a] > priority[b]; });
    // The smaller part's face count once `cut` is cut (0 if the patch stays in one piece).
    auto smaller_part = [&](const std::vector<Edge_index>& cut) {
      std::vector<char> is_cut(view.mesh().number_of_edges(), 0);
      for (Edge_index e : cut) is_cut[e] = 1;
      internal::Union_find parts(static_cast<std::size_t>(nf));
      for (const auto& e : view.interior_edges())
        if (!is_cut[e.edge]) parts.unite(static_cast<std::size_t>(e.face_a), static_cast<std::size_t>(e.face_b));
      std::vector<int> size(nf, 0);
      for (int f = 0; f < nf; ++f) ++size[parts.find(static_cast<std::size_t>(f))];
      const int first = size[parts.find(0)];
      return first == nf ? 0 : std::min(first, nf - first);
    };
    const int wanted_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
    std::vector<Edge_index> best_chord;
    int best_part = 0;
    for (int attempt = 0; attempt < std::min(nf, 8); ++attempt) {
      int start = -1;
      for (int k = 0; k < 3 && start < 0; ++k)
        if (!on_boundary[view.wedges(order[attempt])[k]]) start = view.wedges(order[attempt])[k];
      if (start < 0) continue;
      // The nearest boundary wedge that `target` accepts, through interior wedges not forbidden.
      auto to_boundary = [&](const std::vector<char>& forbidden, std::vector<int>& wedges, auto target) {
        int end = -1;
        const internal::Search_tree t = internal::shortest_paths(
            graph, {start}, [&](int v) { return !on_boundary[v]; },
            [&](int v) {
              if (on_boundary[v] && !forbidden[v] && target(v)) end = v;
              return end >= 0;
            },
            [&](const internal::Arc& arc) { return !forbidden[arc.to]; });
        if (end < 0) return std::vector<int>();
        for (int v = end; v != start; v = t.parent_node[v]) wedges.push_back(v);
        return internal::tree_path(t, end);
      };
      std::vector<char> forbidden(view.number_of_wedges(), 0);
      std::vector<int> first_wedges, second_wedges;
      const std::vector<int> path1 = to_boundary(forbidden, first_wedges, [](int) { return true; });
      if (path1.empty()) continue;
      const int first_end = first_wedges.front();
      for (int w : first_wedges) forbidden[w] = 1;  // the second path leaves `start` elsewhere
      // The nearest way back to the boundary first; if that only nicks a few faces off, one
      // that ends far along the boundary from the first.
      const int tries = nf >= static_cast<int>(options.even_chord_faces) ? 2 : 1;
      for (int far = 0; far < tries; ++far) {
        second_wedges.clear();
        const std::vector<int> path2 =
            far ? to_boundary(forbidden, second_wedges, [&](int w) { return far_along(first_end, w); })
                : to_boundary(forbidden, second_wedges, [](int) { return true; });
        if (path2.empty()) continue;
        std::vector<Edge_index> cut;
        internal::add_interior_arcs(path1, cut);
        internal::add_interior_arcs(path2, cut);
        if (cut.empty()) continue;
        const int part = smaller_part(cut);
        if (part >= wanted_part || tries == 1) return {cut, "chord"};
        if (part > best_part) {
          best_part = part;
          best_chord = std::move(cut);
        }
      }
    }
    if (!best_chord.empty()) return {best_chord, "chord"};
    // A patch whose wedges all lie on its boundary: one interior edge is a chord.
    if (!view.interior_edges().empty()) {
      const auto& e = view.interior_edges()[view.interior_edges().size() / 2];
      if (on_boundary[e.wedge_a] && on_boundary[e.wedge_b]) return {{e.edge}, "chord"};
    }
  }

  // 3. Two connected halves grown at once from two far-apart faces.
  std::vector<std::vector<int>> adjacent(nf);
  for (const auto& e : view.interior_edges()) {
    adjacent[e.face_a].push_back(e.face_b);
    adjacent[e.face_b].push_back(e.face_a);
  }
  auto bfs_far = [&](int from) {
    std::vector<int> dist(nf, -1);
    std::deque<int> queue{from};
    dist[from] = 0;
    int last = from;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      last = f;
      for (int n : adjacent[f])
        if (dist[n] < 0) {
          dist[n] = dist[f] + 1;
          queue.push_back(n);
        }
    }
    return last;
  };
  const int a = bfs_far(0), b = bfs_far(a);
  std::vector<int> owner(nf, -1);
  std::deque<int> queue{a, b};
  owner[a] = 0;
  owner[b] = a == b ? 0 : 1;
  while (!queue.empty()) {
    const int f = queue.front();
    queue.pop_front();
    for (int n : adjacent[f])
      if (owner[n] < 0) {
        owner[n] = owner[f];
        queue.push_back(n);
      }
  }
  std::vector<char> side(nf, 0);
  for (int f = 0; f < nf; ++f) side[f] = owner[f] == 1;
  return {internal::cut_between(view, side), "halves"};
}

/// A passing test's layout as a piece: `faces` are the view's, in its order; `area`, when the
/// caller knows it, is the 3D area.
inline Flattened_patch make_flattened_patch(const Patch_view& view, std::vector<Face_index> faces,
                                            Developability_result&& test, double area = -1) {
  Flattened_patch out;
  out.faces = std::move(faces);
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) out.corner_wedges.push_back(view.wedges(f));
  for (std::size_t w = 0; w < view.number_of_wedges(); ++w) out.wedge_vertices.push_back(view.vertex(w));
  out.uv = std::move(test.uv);
  out.delta = test.delta;
  out.flipped_faces = test.flipped_faces;
  out.tester = test.tester;
  out.area = area >= 0 ? area : Patch_geometry(view).total_area;
  return out;
}

namespace internal {

// A starting layout for a view made of faces of `a` and (optionally) `b`: a's layout, with
// b's turned and moved onto it where they share wedges (least squares), for the faces of the
// view only. A warm start for the tester: it lands next to the layouts that passed.
inline std::vector<Eigen::Vector2d> joined_layout(const Patch_view& view, const Flattened_patch& a,
                                                  const Flattened_patch* b) {
  std::vector<Eigen::Vector2d> uv(view.number_of_wedges(), Eigen::Vector2d::Zero());
  std::vector<char> set(view.number_of_wedges(), 0);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;  // (from b, onto a)
  std::vector<std::pair<int, Eigen::Vector2d>> from_b;
  for (int side = 0; side < (b ? 2 : 1); ++side) {
    const Flattened_patch& p = side ? *b : a;
    for (std::size_t i = 0; i < p.faces.size(); ++i) {
      const int local = view.local_face(p.faces[i]);
      if (local < 0) continue;
      for (int k = 0; k < 3; ++k) {
        const int w = view.wedges(local)[k];
        const Eigen::Vector2d& x = p.uv[p.corner_wedges[i][k]];
        if (side == 0) {
          if (!set[w]) uv[w] = x;
          set[w] = 1;
        } else {
          if (set[w] == 1) pairs.emplace_back(x, uv[w]);
          from_b.emplace_back(w, x);
        }
      }
    }
  }
  if (b) {
    const Rigid_motion_2 onto_a = fit_rigid_motion(pairs);
    for (const auto& [w, x] : from_b)
      if (set[w] != 1) {
        uv[w] = onto_a(x);
        set[w] = 2;
      }
  }
  return uv;
}

// What testing a failing patch's darts or straight cuts gave: the cut (empty when none
// worked) and the parts that already passed the test on the seams with the cut (their
// flattenings; the other parts are to be tested and split in turn), or, for darts, the patch
// itself with its darts.
struct Tested_split {
  std::vector<Edge_index> cut;  // sorted
  std::vector<Flattened_patch> passed;
  std::size_t tests = 0;
};

// The patch made of `faces` on `seams` with `cut` added, tested; false if it is not a disc or
// fails. `start`, when it has one point per wedge of the new view, is the tester's start.
template <class SeamMap, class Tester>
bool test_with_cut(const Surface_mesh& mesh, SeamMap seams, const std::vector<Edge_index>& cut,
                   std::vector<Face_index> faces, const Tester& tester, const Developability_options& options,
                   const Flattened_patch* start, Flattened_patch& piece, std::size_t& tests,
                   Developability_result* failed = nullptr) {
  const std::vector<Edge_index> none;
  const Seam_edge_overlay<SeamMap> cut_seams{seams, &none, &cut};
  const Seam_vertices_of<Seam_edge_overlay<SeamMap>> cut_vertices{&mesh, cut_seams};
  const Patch_view view(mesh, cut_seams, cut_vertices, faces);
  if (!view.is_disc()) return false;
  Developability_result test;
  if constexpr (supports_warm_start<Tester>::value) {
    if (start) test = tester(view, options, joined_layout(view, *start, nullptr));
    else test = tester(view, options);
  } else {
    test = tester(view, options);
  }
  ++tests;
  if (!test.passes) {
    if (failed) *failed = std::move(test);
    return false;
  }
  piece = make_flattened_patch(view, std::move(faces), std::move(test));
  return true;
}

// Darts for a failing patch, one after the other up to `max_darts`: a shortest path (3D
// length, through the interior) from the interior vertex with the largest angle defect among
// the faces that fail (all faces, when the bound rejected the patch unflattened) to the
// nearest boundary point. Returns them with the patch when it then
// passes; with no cut otherwise.
template <class SeamMap, class Tester>
Tested_split dart_patch(const Surface_mesh& mesh, SeamMap seams, const std::vector<Face_index>& faces,
                        Developability_result failed, const Tester& tester, const Local_seam_options& options) {
  Tested_split out;
  const std::vector<Edge_index> none;
  std::vector<Edge_index> darts;
  const auto length = boost::make_function_property_map<Edge_index>([&](Edge_index e) {
    return std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  });
  for (std::size_t k = 0; k < options.max_darts; ++k) {
    const Seam_edge_overlay<SeamMap> dart_seams{seams, &none, &darts};
    const Seam_vertices_of<Seam_edge_overlay<SeamMap>> dart_vertices{&mesh, dart_seams};
    const Patch_view view(mesh, dart_seams, dart_vertices, faces);
    // Rejected by the bound before any flattening: no field, every face counts.
    const bool field = failed.face_area_change.size() == view.number_of_faces();
    const Patch_geometry g(view);
    std::vector<char> on_boundary(view.number_of_wedges(), 0);
    for (const auto& loop : view.boundary_loops())
      for (Halfedge_index h : loop) on_boundary[view.wedge_at_source(h)] = 1;
    int cone = -1;
    double worst = 0;
    for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
      const double change = field ? failed.face_area_change[f] : std::numeric_limits<double>::infinity();
      if (!(std::abs(change) > options.test.threshold)) continue;
      for (int w : view.wedges(f))
        if (const double defect = std::abs(2 * M_PI - g.angle_sum[w]); !on_boundary[w] && defect > worst) {
          worst = defect;
          cone = w;
        }
    }
    if (cone < 0) break;
    int end = -1;
    const Search_tree tree = shortest_paths(
        wedge_graph(view, length), {cone}, [&](int v) { return !on_boundary[v]; },
        [&](int v) {
          if (on_boundary[v]) end = v;
          return end >= 0;
        });
    if (end < 0) break;
    add_interior_arcs(tree_path(tree, end), darts);
    std::sort(darts.begin(), darts.end());
    Flattened_patch piece;
    if (test_with_cut(mesh, seams, darts, faces, tester, options.test, nullptr, piece, out.tests, &failed)) {
      out.cut = darts;
      out.passed.push_back(std::move(piece));
      return out;
    }
  }
  return out;
}

// Peels a failing patch (`view`, laid out as `layout`) with parallel straight cuts, across
// the layout's major axis or along it (Local_seam_options::peel): both halves are tested;
// where one passes, the cut moves across to let it grow (up to max_peel_share) while it still
// passes, so that it leaves as large a piece as the test allows. Where both pass, both are
// kept; where neither does, the halving cut is returned with no passed part. No cut when no
// straight cut gives two discs.
template <class SeamMap, class Tester>
Tested_split peel_patch(const Surface_mesh& mesh, SeamMap seams, const Patch_view& view,
                        const std::vector<Eigen::Vector2d>& layout, const Tester& tester,
                        const Local_seam_options& options) {
  Tested_split out;
  const std::size_t nf = view.number_of_faces();
  if (nf < 2 || layout.size() != view.number_of_wedges()) return out;
  const Layout_frame frame(view, layout);
  // The lines' normal: the major axis itself for lines across it.
  const double normal_angle = frame.major_axis + (options.peel == Peel_direction::along ? M_PI / 2 : 0.0);
  const Eigen::Vector2d normal(std::cos(normal_angle), std::sin(normal_angle));
  const std::size_t min_part = std::max<std::size_t>(1, static_cast<std::size_t>(options.min_part_fraction * nf));
  const bool retrace = options.smoothing_rings > 0;
  // The parent's layout, as a warm start for its parts.
  Flattened_patch parent;
  parent.faces = view.faces();
  for (std::size_t f = 0; f < nf; ++f) parent.corner_wedges.push_back(view.wedges(f));
  parent.uv = layout;
  auto cut_at = [&](double low_share) {
    return cut_along_line(view, layout, frame, line_at_share(frame, normal, low_share), min_part, retrace);
  };
  // The part below the line (low) or above it, tested with the cut in place.
  auto test_side = [&](const std::vector<Edge_index>& cut, bool low, Flattened_patch& piece) {
    const auto parts = parts_after_cut(view, cut);
    if (parts.size() != 2) return false;
    // The part below holds more of the faces whose centroids lie below the line through
    // the middle of the cut's own faces: decide by the mean position along the normal.
    double mean[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      for (int f : parts[k]) mean[k] += normal.dot(frame.centroid[f]);
      mean[k] /= static_cast<double>(parts[k].size());
    }
    const auto& part = (mean[0] < mean[1]) == low ? parts[0] : parts[1];
    std::vector<Face_index> faces;
    for (int f : part) faces.push_back(view.faces()[f]);
    std::sort(faces.begin(), faces.end());
    return test_with_cut(mesh, seams, cut, std::move(faces), tester, options.test, &parent, piece, out.tests);
  };
  const std::vector<Edge_index> half = cut_at(0.5);
  if (half.empty()) return out;
  Flattened_patch low_piece, high_piece;
  const bool low_passes = test_side(half, true, low_piece);
  const bool high_passes = test_side(half, false, high_piece);
  out.cut = half;
  if (low_passes && high_passes) {
    out.passed.push_back(std::move(low_piece));
    out.passed.push_back(std::move(high_piece));
    return out;
  }
  if (!low_passes && !high_passes) return out;
  // Grow the side that passed: its share searched between a half and max_peel_share.
  const bool low = low_passes;
  Flattened_patch best = low ? std::move(low_piece) : std::move(high_piece);
  double passing = 0.5, failing = std::max(0.5, options.max_peel_share);
  for (int step = 0; step < 3 && failing - passing > 0.02; ++step) {
    const double share = (passing + failing) / 2;
    const std::vector<Edge_index> cut = cut_at(low ? share : 1 - share);
    Flattened_patch piece;
    if (!cut.empty() && test_side(cut, low, piece)) {
      passing = share;
      best = std::move(piece);
      out.cut = cut;
    } else {
      failing = share;
    }
  }
  out.passed.push_back(std::move(best));
  return out;
}

}  // namespace internal

/// The loop of generate_local_seams() on the given face sets (each a union of components of
/// the mesh cut along `seams`): each is made a disc, tested, and split until its parts pass.
/// Adds the passing pieces, and the counts, to `result`. `total_faces` scales the progress.
///
/// The patches are decided one after the other from a queue, but tested and split ahead of
/// their turn on the other threads (internal::Speculation): a test depends on the seams at
/// the patch's vertices (where its boundary has junctions), so a result computed ahead is used
/// only if no cut applied since touched one of those vertices, and is computed again
/// otherwise. The seams are therefore those of the one-at-a-time loop, whatever the number of
/// threads.
template <class Tester, class EdgeWeightMap>
void develop_patches(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                     EdgeWeightMap weights, const Tester& tester, const Local_seam_options& options,
                     std::deque<std::vector<Face_index>> queue, Local_seam_result& result,
                     const Progress_callback& progress = {}, double total_faces = 0) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  struct Outcome {
    bool computed = false, passes = false, rejected_by_bound = false;
    Flattened_patch piece;           // when it passes
    std::vector<Edge_index> cut;     // when it fails: the split
    const char* kind = "";
    std::vector<Flattened_patch> passed;  // parts of the split that already passed
    std::size_t extra_tests = 0;
    std::exception_ptr error;
  };
  // Tests run on other threads read the seams from these copies, which this thread updates
  // as it cuts; a test that raced a cut touched a vertex it read, and is discarded.
  internal::Shared_flags<Edge_index> shared_seams(mesh.edges(), mesh.number_of_edges(), seams);
  internal::Shared_flags<Vertex_index> shared_seam_vertices(mesh.vertices(), mesh.number_of_vertices(), seam_vertices);
  auto copy_seam = [&](Edge_index e) {
    shared_seams.set(e, seams[e]);
    for (int k = 0; k < 2; ++k) shared_seam_vertices.set(mesh.vertex(e, k), seam_vertices[mesh.vertex(e, k)]);
  };
  const std::vector<Edge_index> no_edges;
  // Tests, and splits if it fails, a patch that is a disc; leaves `o` not computed otherwise.
  auto compute = [&](const std::vector<Face_index>& faces, Outcome& o) {
    o = Outcome();
    try {
      const Patch_view view(mesh, shared_seams.map(), shared_seam_vertices.map(), faces);
      if (!view.is_disc()) return;
      o.computed = true;
      Developability_result test = tester(view, options.test);
      o.rejected_by_bound = test.rejected_by_bound;
      o.passes = test.passes;
      if (test.passes) {
        o.piece = make_flattened_patch(view, faces, std::move(test));
      } else if (faces.size() < 2) {
        throw Solver_error("a single triangle failed the developability test (" + test.message + ")");
      } else {
        // Darts first, then straight cuts with the parts tested; the untested split last.
        internal::Tested_split tried;
        if (options.max_darts > 0) {
          tried = internal::dart_patch(mesh, shared_seams.map(), faces, test, tester, options);
          o.kind = "dart";
        }
        if (tried.cut.empty() && options.split == Split_method::straight) {
          std::vector<Eigen::Vector2d> layout = test.uv;
          if (layout.size() != view.number_of_wedges()) {  // rejected by the bound: no layout yet
            const Patch_geometry g(view);
            Flattening lscm = flatten_lscm(view, g);
            if (lscm.ok) layout = std::move(lscm.uv);
          }
          const std::size_t dart_tests = tried.tests;
          tried = internal::peel_patch(mesh, shared_seams.map(), view, layout, tester, options);
          tried.tests += dart_tests;
          o.kind = "straight";
        }
        o.extra_tests = tried.tests;
        if (!tried.cut.empty()) {
          o.cut = std::move(tried.cut);
          o.passed = std::move(tried.passed);
          return;
        }
        std::tie(o.cut, o.kind) = split_patch(view, test, weights, options);
      }
    } catch (...) {
      o.computed = true;
      o.error = std::current_exception();
    }
  };
  using Job = internal::Speculative_job<Outcome>;
  struct Ahead {
    std::shared_ptr<Job> job;
    std::size_t stamp = 0;  // the clock when it was launched
  };
  std::vector<std::size_t> touched_at(mesh.number_of_vertices(), 0);
  std::size_t clock = 0;
  // The pieces that passed, by face: a cut that ends on a passed piece's outline splits one of
  // its seam sides in two, which it was flattened to keep at its 3D length as a whole; it is
  // tested again with the new ends, and split in turn if it no longer passes (else the final
  // flattening, which holds every side at its length, splits it at more cost).
  std::vector<int> passed_of_face(mesh.number_of_faces(), -1);
  std::vector<char> dropped(result.patches.size(), 0);
  for (std::size_t k = 0; k < result.patches.size(); ++k)
    for (Face_index f : result.patches[k].faces) passed_of_face[f] = static_cast<int>(k);
  auto finish = [&](Flattened_patch&& piece) {
    for (Face_index f : piece.faces) passed_of_face[f] = static_cast<int>(result.patches.size());
    result.patches.push_back(std::move(piece));
    dropped.push_back(0);
  };
  auto touch = [&](Edge_index e) {
    touched_at[mesh.vertex(e, 0)] = touched_at[mesh.vertex(e, 1)] = clock;
  };
  auto still_valid = [&](const Ahead& a, const std::vector<Face_index>& faces) {
    if (!a.job) return false;
    for (Face_index f : faces)
      for (Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f)))
        if (touched_at[v] > a.stamp) return false;
    return true;
  };
  internal::run_with_threads(options.threads, [&] {
    internal::Speculation speculation(options.threads != 1);
    // Patches tested ahead, eight per thread (Triceratops, local seams on two threads: 136 ms
    // with two, 110 with eight, 112 with sixteen; one thread 155 ms): most patches ahead are
    // siblings of the one being cut, so some window is needed to find work the cut leaves valid.
    const std::size_t window = speculation.parallel()
                                   ? 8 * (options.threads == 0 ? internal::worker_count() : options.threads)
                                   : 1;
    std::deque<Ahead> ahead(queue.size());  // ahead[i] belongs to queue[i]
    auto launch = [&](std::size_t i) {
      if (ahead[i].job) ahead[i].job->cancel();
      auto faces = std::make_shared<const std::vector<Face_index>>(queue[i]);  // the job's own copy
      ahead[i].job = std::make_shared<Job>([&compute, faces](Outcome& o) { compute(*faces, o); });
      ahead[i].stamp = clock;
      speculation.launch(ahead[i].job);
    };
    auto help = [&] {
      for (std::size_t i = 1; i < ahead.size() && i < window; ++i)
        if (ahead[i].job && ahead[i].job->try_run()) return true;
      return false;
    };
    double done_faces = 0;
    while (!queue.empty()) {
      for (std::size_t i = 0; i < queue.size() && i < window; ++i)
        if (!still_valid(ahead[i], queue[i])) launch(i);
      std::vector<Face_index> faces = std::move(queue.front());
      Ahead front = std::move(ahead.front());
      queue.pop_front();
      ahead.pop_front();
      internal::Speculation::finish(*front.job, help);
      Outcome o = std::move(front.job->result());
      if (!o.computed) {  // not a disc: cut it to one first, then test
        ++clock;
        const std::size_t before = result.disc_cut_edges;
        result.disc_cut_edges += cut_to_disc(mesh, seams, seam_vertices, weights, faces);
        if (result.disc_cut_edges != before)
          for (Face_index f : faces)
            for (Halfedge_index h : mesh.halfedges_around_face(mesh.halfedge(f)))
              if (seams[mesh.edge(h)]) {
                copy_seam(mesh.edge(h));
                touch(mesh.edge(h));
              }
        compute(faces, o);
      }
      if (o.error) std::rethrow_exception(o.error);
      ++result.tests;
      if (o.rejected_by_bound) ++result.rejected_by_bound;
      if (o.passes) {
        finish(std::move(o.piece));
        done_faces += static_cast<double>(faces.size());
        if (total_faces > 0) internal::report_progress(progress, "local seams", done_faces / total_faces);
        continue;
      }
      const std::string kind = o.kind;
      if (kind == "dart") ++result.darts;
      else if (kind == "straight") ++result.straight_splits;
      else if (kind == "isoline") ++result.isoline_splits;
      else if (kind == "chord") ++result.chord_splits;
      else ++result.halving_splits;
      ++clock;
      for (Edge_index e : o.cut) {
        if (!seams[e]) ++result.local_seam_edges;
        set_seam(mesh, seams, seam_vertices, e, true);
        copy_seam(e);
        touch(e);
      }
      // Passed pieces whose outline the cut reaches: tested again with the new junctions.
      std::vector<int> reached;
      for (Edge_index e : o.cut)
        for (int k = 0; k < 2; ++k)
          for (Face_index f : CGAL::faces_around_target(mesh.halfedge(mesh.vertex(e, k)), mesh))
            if (f != Surface_mesh::null_face() && passed_of_face[f] >= 0) reached.push_back(passed_of_face[f]);
      std::sort(reached.begin(), reached.end());
      reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
      for (int k : reached) {
        Flattened_patch& piece = result.patches[k];
        const Patch_view view(mesh, seams, seam_vertices, piece.faces);
        Developability_result again;
        if constexpr (supports_warm_start<Tester>::value) again = tester(view, options.test, piece.uv);
        else again = tester(view, options.test);
        ++result.tests;
        if (again.passes) {
          piece = make_flattened_patch(view, piece.faces, std::move(again), piece.area);
          continue;
        }
        dropped[k] = 1;
        for (Face_index f : piece.faces) passed_of_face[f] = -1;
        done_faces -= static_cast<double>(piece.faces.size());
        queue.push_back(std::move(piece.faces));
        ahead.emplace_back();
        piece = Flattened_patch();
      }
      if (o.passed.size() == 1 && o.passed.front().faces == faces) {  // darts made it pass
        result.tests += o.extra_tests;
        finish(std::move(o.passed.front()));
        done_faces += static_cast<double>(faces.size());
        continue;
      }
      // The parts: components of the patch across what is not a seam now; they are tested,
      // and made discs, in turn.
      const Patch_view cut_view(mesh, seams, seam_vertices, faces);
      const auto parts = internal::components_within(cut_view, std::vector<char>(faces.size(), 1));
      if (parts.size() < 2)
        throw Solver_error("splitting a patch of " + std::to_string(faces.size()) + " faces left it in one piece");
      result.tests += o.extra_tests;
      for (const auto& part : parts) {
        std::vector<Face_index> part_faces;
        for (int f : part) part_faces.push_back(faces[f]);
        std::sort(part_faces.begin(), part_faces.end());
        auto done = std::find_if(o.passed.begin(), o.passed.end(),
                                 [&](const Flattened_patch& p) { return p.faces == part_faces; });
        if (done != o.passed.end()) {
          finish(std::move(*done));
          done_faces += static_cast<double>(part_faces.size());
          continue;
        }
        queue.push_back(std::move(part_faces));
        ahead.emplace_back();
      }
    }
  });
  // The pieces tested again and split: no longer pieces.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < result.patches.size(); ++k) {
    if (dropped[k]) continue;
    if (kept != k) result.patches[kept] = std::move(result.patches[k]);
    ++kept;
  }
  result.patches.resize(kept);
}

/// Puts pieces in a canonical order: faces ascending within a piece, pieces by their lowest
/// face, whatever order the splits came in.
inline void sort_pieces(std::vector<Flattened_patch>& pieces) {
  for (Flattened_patch& p : pieces) {
    std::vector<std::size_t> order(p.faces.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.faces[a] < p.faces[b]; });
    std::vector<Face_index> faces;
    std::vector<std::array<int, 3>> corners;
    for (std::size_t i : order) {
      faces.push_back(p.faces[i]);
      corners.push_back(p.corner_wedges[i]);
    }
    p.faces = std::move(faces);
    p.corner_wedges = std::move(corners);
  }
  std::sort(pieces.begin(), pieces.end(),
            [](const Flattened_patch& a, const Flattened_patch& b) { return a.faces.front() < b.faces.front(); });
}

/// Tests every patch of the seam set and splits the failing ones until all pass (see the file
/// comment). `seams` and `seam_vertices` gain the local seams and disc cuts.
/// \throw Topology_error if a patch cannot be made a disc.
template <class Tester, class EdgeWeightMap>
Local_seam_result generate_local_seams(const Surface_mesh& mesh, Seam_edge_map seams,
                                       Seam_vertex_map seam_vertices, EdgeWeightMap weights,
                                       const Tester& tester, const Local_seam_options& options = {},
                                       const Progress_callback& progress = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  Local_seam_result result;
  update_seam_vertices(mesh, seams, seam_vertices);
  std::vector<std::size_t> patch_of(mesh.number_of_faces());
  const std::size_t count = label_patches(mesh, seams, CGAL::make_property_map(patch_of));
  std::deque<std::vector<Face_index>> queue;
  for (auto& faces : faces_by_patch(mesh, CGAL::make_property_map(patch_of), count))
    queue.push_back(std::move(faces));
  develop_patches(mesh, seams, seam_vertices, weights, tester, options, std::move(queue), result,
                  progress, static_cast<double>(mesh.number_of_faces()));
  sort_pieces(result.patches);
  internal::report_progress(progress, "local seams", 1.0);
  return result;
}

}  // namespace plushseg
