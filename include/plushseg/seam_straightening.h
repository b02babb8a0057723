// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9c of DESIGN.md: re-routing the seams between the final pieces. However the cuts
// were chosen, a seam is a chain of mesh edges, and where the triangulation does not run along
// it, it steps from edge to edge: a saw-tooth outline that is hard to cut and sew. Between the
// same two junctions, each seam segment is re-traced as the edge path that follows a smooth
// version of it (the old path smoothed with its ends fixed, as a pattern maker would draw it
// through the same places; Seam_path_objective::smooth, the default) or, as before, the
// cheapest path under the appearance weight W (Seam_path_objective::cheapest), within a
// corridor of the old one, and replaces it when both new pieces still pass the developability
// test. Pieces, junctions and hard seams stay as they are; only the path between two junctions
// moves.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/internal/speculation.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>
#include <plushseg/patches.h>
#include <plushseg/seam_graph.h>
#include <plushseg/seam_removal.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <vector>

namespace plushseg {

/// What a re-traced seam path is chosen for.
enum class Seam_path_objective {
  smooth,   ///< the edge path nearest the old path smoothed (ends fixed): as smooth as the mesh allows
  cheapest  ///< the cheapest path under W: as natural as W says
};

struct Seam_straightening_options {
  Developability_options test;
  Seam_path_objective objective = Seam_path_objective::smooth;
  /// cheapest: a new path is tried only if it costs (sum of W) at most this fraction of the
  /// old one.
  double max_cost_ratio = 0.9;
  /// smooth: a new path is tried only if its roughness (length over the length of its smoothed
  /// version, as ../shared/tools/eval_patterns.py measures seam jaggedness) is at least this
  /// much lower than the old one's.
  double min_roughness_gain = 0.005;
  /// smooth: rounds of Taubin smoothing (λ = 0.5, μ = −0.53) of the old path that give the
  /// curve to follow.
  std::size_t smoothing_rounds = 10;
  /// The new path stays within this many rings of faces around the old one: it smooths the
  /// seam without reshaping the pieces (which would then fail the test more often than not).
  std::size_t corridor_rings = 2;
  /// Passes over all seam segments (a straightened seam can let its neighbour move too).
  std::size_t passes = 2;
  /// Worker threads trying segments ahead of their turn (0: all available). Results do not
  /// depend on it.
  std::size_t threads = 0;
};

struct Seam_straightening_result {
  std::size_t segments = 0;       ///< seam segments between two different pieces, not hard
  std::size_t tried = 0;          ///< with a cheaper path that was tested
  std::size_t straightened = 0;   ///< moved: both new pieces passed
  std::size_t tests = 0;
  double cost_before = 0, cost_after = 0;  ///< sum of W over all moved segments
  /// Over all moved segments: their length, and their length after smoothing, before and after.
  double length_before = 0, smoothed_length_before = 0, length_after = 0, smoothed_length_after = 0;
};


namespace internal {

// What trying to straighten one segment gave; `moved` with the two new pieces.
struct Straightening_try {
  bool counted = false;  // a segment between two different pieces, not hard
  bool tried = false;    // a cheaper path was found and tested
  bool moved = false;
  bool retry = false;    // tried ahead and threw: to be tried again at its turn
  std::size_t tests = 0;
  double old_cost = 0, new_cost = 0;
  double old_length = 0, old_smoothed = 0, new_length = 0, new_smoothed = 0;
  std::vector<Halfedge_index> old_path, path;
  Flattened_patch pieces[2];  // a's, then b's
};

// The polyline smoothed by `rounds` Taubin rounds (a step of λ = 0.5 towards the neighbours'
// mean, then one of μ = −0.53), its ends fixed: smooth without shrinking.
inline std::vector<Point_3> smoothed_polyline(std::vector<Point_3> points, std::size_t rounds) {
  if (points.size() < 3) return points;
  std::vector<Point_3> next = points;
  for (std::size_t r = 0; r < rounds; ++r)
    for (const double step : {0.5, -0.53}) {
      for (std::size_t i = 1; i + 1 < points.size(); ++i) {
        const Point_3 mid = CGAL::midpoint(points[i - 1], points[i + 1]);
        next[i] = points[i] + step * (mid - points[i]);
      }
      std::swap(points, next);
    }
  return points;
}

inline double polyline_length(const std::vector<Point_3>& points) {
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += std::sqrt(CGAL::squared_distance(points[i - 1], points[i]));
  return length;
}

inline std::vector<Point_3> path_points(const Surface_mesh& mesh, const std::vector<Halfedge_index>& path) {
  std::vector<Point_3> points{mesh.point(mesh.source(path.front()))};
  for (Halfedge_index h : path) points.push_back(mesh.point(mesh.target(h)));
  return points;
}

// Tries one segment between pieces a and b on the given state (the seams, the piece of every
// face, and the two pieces' flattenings), changing none of it.
template <class Tester, class EdgeWeightMap, class HardSeamMap, class SeamMap>
Straightening_try try_straightening(const Surface_mesh& mesh, SeamMap seams, const std::vector<int>& piece_of,
                                    HardSeamMap hard, EdgeWeightMap weights,
                                    const std::vector<Halfedge_index>& segment, int a, int b,
                                    const Flattened_patch& piece_a, const Flattened_patch& piece_b,
                                    const Tester& tester, const Seam_straightening_options& options) {
  Straightening_try out;
  auto piece_across = [&](Halfedge_index h) { return mesh.is_border(h) ? -1 : piece_of[mesh.face(h)]; };
  // Still the seam it was when listed (an earlier move may have changed its pieces).
  bool valid = true, is_hard = false;
  for (Halfedge_index h : segment) {
    valid = valid && get(seams, mesh.edge(h)) && piece_across(h) == a && piece_across(mesh.opposite(h)) == b;
    is_hard = is_hard || get(hard, mesh.edge(h));
  }
  if (!valid || is_hard) return out;
  out.counted = true;
  const Vertex_index s = mesh.source(segment.front()), t = mesh.target(segment.back());
  if (s == t) return out;
  std::vector<Edge_index> old_edges;
  for (Halfedge_index h : segment) {
    old_edges.push_back(mesh.edge(h));
    out.old_cost += get(weights, mesh.edge(h));
  }
  std::sort(old_edges.begin(), old_edges.end());
  auto on_segment = [&](Edge_index e) { return std::binary_search(old_edges.begin(), old_edges.end(), e); };
  // The corridor around the old path.
  std::vector<Vertex_index> path_vertices{s};
  for (Halfedge_index h : segment) path_vertices.push_back(mesh.target(h));
  const std::vector<char> in_corridor = faces_near(mesh, path_vertices, options.corridor_rings);
  auto in_region = [&](Halfedge_index h) {
    if (mesh.is_border(h) || !in_corridor[mesh.face(h)]) return false;
    const int p = piece_of[mesh.face(h)];
    return p == a || p == b;
  };
  auto edge_allowed = [&](Edge_index e) {
    const Halfedge_index h = mesh.halfedge(e);
    return in_region(h) && in_region(mesh.opposite(h)) && (!get(seams, e) || on_segment(e));
  };
  // Through a vertex only if it is inside the two pieces and on no other seam.
  auto vertex_allowed = [&](Vertex_index v) {
    if (mesh.is_border(v)) return false;
    for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
      if (!in_region(h)) return false;
      const Edge_index e = mesh.edge(h);
      if (get(seams, e) && !on_segment(e)) return false;
    }
    return true;
  };
  const std::vector<Point_3> old_points = path_points(mesh, segment);
  out.old_length = polyline_length(old_points);
  out.old_smoothed = polyline_length(smoothed_polyline(old_points, options.smoothing_rounds));
  std::vector<Halfedge_index> path;
  if (options.objective == Seam_path_objective::cheapest) {
    path = cheapest_path(mesh, s, t, edge_allowed, vertex_allowed, [&](Edge_index e) { return get(weights, e); });
  } else {
    // Follow the smoothed old path: an edge's length, more the farther it strays from it.
    const std::vector<Point_3> curve = smoothed_polyline(old_points, options.smoothing_rounds);
    const double spacing = out.old_length / static_cast<double>(segment.size());
    auto distance_to_curve = [&](const Point_3& p) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 1; i < curve.size(); ++i)
        best = std::min(best, CGAL::squared_distance(p, Kernel::Segment_3(curve[i - 1], curve[i])));
      return std::sqrt(best);
    };
    path = cheapest_path(mesh, s, t, edge_allowed, vertex_allowed, [&](Edge_index e) {
      const Point_3 &p = mesh.point(mesh.vertex(e, 0)), &q = mesh.point(mesh.vertex(e, 1));
      const double off = distance_to_curve(CGAL::midpoint(p, q)) / spacing;
      return std::sqrt(CGAL::squared_distance(p, q)) * (1 + off * off);
    });
  }
  if (path.empty()) return out;
  for (Halfedge_index h : path) out.new_cost += get(weights, mesh.edge(h));
  const std::vector<Point_3> new_points = path_points(mesh, path);
  out.new_length = polyline_length(new_points);
  out.new_smoothed = polyline_length(smoothed_polyline(new_points, options.smoothing_rounds));
  if (options.objective == Seam_path_objective::cheapest) {
    if (!(out.new_cost <= options.max_cost_ratio * out.old_cost)) return out;
  } else {
    const double old_roughness = out.old_smoothed > 0 ? out.old_length / out.old_smoothed : 1.0;
    const double new_roughness = out.new_smoothed > 0 ? out.new_length / out.new_smoothed : 1.0;
    if (!(new_roughness <= old_roughness - options.min_roughness_gain) || path == segment) return out;
  }
  out.tried = true;
  // The seams with the path moved; then the two pieces' faces split along it.
  std::vector<Edge_index> new_edges;
  for (Halfedge_index h : path)
    if (!mesh.is_border(mesh.edge(h))) new_edges.push_back(mesh.edge(h));  // as set_seam() does
  std::sort(new_edges.begin(), new_edges.end());
  // The seams with the path moved.
  const Seam_edge_overlay<SeamMap> moved_seams{seams, &old_edges, &new_edges};
  const Seam_vertices_of<Seam_edge_overlay<SeamMap>> moved_seam_vertices{&mesh, moved_seams};
  // The side of the new path that keeps piece a's name: the faces left of it (as a's faces
  // were left of the old path).
  std::vector<Face_index> region = piece_a.faces;
  region.insert(region.end(), piece_b.faces.begin(), piece_b.faces.end());
  std::sort(region.begin(), region.end());
  std::vector<int> side(region.size(), -1);  // by position in `region`
  auto side_of = [&](Face_index f) -> int& {
    return side[std::lower_bound(region.begin(), region.end(), f) - region.begin()];
  };
  std::vector<std::vector<Face_index>> parts(2);
  std::vector<Face_index> stack;
  const Face_index seeds[2] = {mesh.face(path.front()), mesh.face(mesh.opposite(path.front()))};
  for (int k = 0; k < 2; ++k) {
    if (side_of(seeds[k]) >= 0) continue;
    side_of(seeds[k]) = k;
    stack.push_back(seeds[k]);
    while (!stack.empty()) {
      const Face_index f = stack.back();
      stack.pop_back();
      parts[k].push_back(f);
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        if (get(moved_seams, mesh.edge(h)) || mesh.is_border(mesh.opposite(h))) continue;
        const Face_index g = mesh.face(mesh.opposite(h));
        if ((piece_of[g] == a || piece_of[g] == b) && side_of(g) < 0) {
          side_of(g) = k;
          stack.push_back(g);
        }
      }
    }
  }
  if (parts[0].size() + parts[1].size() != region.size() || parts[1].empty()) return out;
  for (int k = 0; k < 2; ++k) {
    std::vector<Face_index>& part = parts[k];
    std::sort(part.begin(), part.end());
    const Patch_view view(mesh, moved_seams, moved_seam_vertices, part);
    if (!view.is_disc()) return out;
    // From the old layouts: each new piece is mostly its old self.
    Developability_result test;
    if constexpr (supports_warm_start<Tester>::value)
      test = tester(view, options.test, joined_layout(view, k ? piece_b : piece_a, k ? &piece_a : &piece_b));
    else
      test = tester(view, options.test);
    ++out.tests;
    if (!test.passes) return out;
    out.pieces[k] = make_flattened_patch(view, part, std::move(test));
  }
  out.moved = true;
  out.old_path = segment;
  out.path = path;
  return out;
}

}  // namespace internal

/// Straightens, in place, the seams between the pieces (a passing flattening each, cut from
/// the mesh by exactly `seams`): see the file comment. Pieces keep their place in `pieces`;
/// `hard` seams never move. `weights` is W per edge (the cost of a seam path).
///
/// Segments are decided in order, and tried ahead on the other threads (internal::
/// Speculation) from a copy of the seams and of the piece of every face, taken after the last
/// move: a move changes only its two pieces, so a try whose pieces have not moved since it
/// was launched is what trying at its turn would give. The result does not depend on the
/// number of threads.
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
  struct Snapshot {  // what tries on other threads read instead of the state this thread edits
    std::vector<int> piece_of;
    std::vector<char> seams;
  };
  struct Ahead {
    std::shared_ptr<internal::Speculative_job<internal::Straightening_try>> job;
    int a = -1, b = -1;              // the pieces it tries
    std::size_t launched_after = 0;  // moves before its launch
  };
  std::vector<std::size_t> moved_at(pieces.size(), 0);  // per piece: the move that last changed it
  std::size_t moves = 0;

  internal::run_with_threads(options.threads, [&] {
    for (std::size_t pass = 0; pass < options.passes; ++pass) {
      std::size_t moved_this_pass = 0;
      const auto segments = extract_seam_segments(mesh, seams);
      // How many segments each pair of pieces shares: a pair with one forms a disc together.
      std::map<std::pair<int, int>, int> shared;
      for (const auto& segment : segments) {
        const int a = piece_across(segment.halfedges.front()), b = piece_across(mesh.opposite(segment.halfedges.front()));
        if (a >= 0 && b >= 0) ++shared[{std::min(a, b), std::max(a, b)}];
      }
      // Whether a segment is worth a try with the pieces on its sides now, and which.
      auto pieces_to_try = [&](const std::vector<Halfedge_index>& halfedges, bool closed) {
        const Halfedge_index h0 = halfedges.front();
        const int a = piece_across(h0), b = piece_across(mesh.opposite(h0));
        if (closed || a < 0 || b < 0 || a == b || shared[{std::min(a, b), std::max(a, b)}] != 1)
          return std::pair(-1, -1);
        return std::pair(a, b);
      };
      internal::Speculation speculation(options.threads != 1);
      // Segments tried ahead, eight per thread (two threads, min of 3: Triceratops 42 ms with
      // two, 33 with eight, 35 with sixteen; bear 116, 98, 99 ms; one thread 51 and 169 ms):
      // most tries fail quickly, so a worker needs a few at hand.
      const std::size_t window = speculation.parallel()
                                     ? 8 * (options.threads == 0 ? internal::worker_count() : options.threads)
                                     : 0;
      std::shared_ptr<const Snapshot> snapshot;
      std::vector<Ahead> ahead(segments.size());
      auto launch = [&](std::size_t i) {
        const auto [a, b] = pieces_to_try(segments[i].halfedges, segments[i].closed);
        if (a < 0) return;
        if (!snapshot) {
          auto copy = std::make_shared<Snapshot>();
          copy->piece_of = piece_of;
          copy->seams.resize(mesh.number_of_edges());
          for (Edge_index e : mesh.edges()) copy->seams[e] = seams[e];
          snapshot = std::move(copy);
        }
        ahead[i].a = a;
        ahead[i].b = b;
        ahead[i].launched_after = moves;
        ahead[i].job = std::make_shared<internal::Speculative_job<internal::Straightening_try>>(
            [&, i, a = a, b = b, state = snapshot, piece_a = pieces[a], piece_b = pieces[b]](internal::Straightening_try& out) {
              try {
                const auto snapshot_seams = boost::make_iterator_property_map(
                    state->seams.begin(), CGAL::get_initialized_edge_index_map(mesh));
                out = internal::try_straightening(mesh, snapshot_seams, state->piece_of, hard, weights,
                                                  segments[i].halfedges, a, b, piece_a, piece_b, tester, options);
              } catch (...) {  // tried again at its turn, where the error is reported
                out = internal::Straightening_try();
                out.retry = true;
              }
            });
        speculation.launch(ahead[i].job);
      };
      for (std::size_t i = 0; i < segments.size(); ++i) {
        const auto [a, b] = pieces_to_try(segments[i].halfedges, segments[i].closed);
        if (a < 0) continue;
        for (std::size_t j = i + 1; j < segments.size() && j <= i + window; ++j)
          if (!ahead[j].job) launch(j);
        // A try launched ahead is the one at this turn if its pieces are these and have not
        // moved since.
        Ahead& mine = ahead[i];
        const bool current = mine.job && mine.a == a && mine.b == b && moved_at[a] <= mine.launched_after &&
                             moved_at[b] <= mine.launched_after;
        internal::Straightening_try tried;
        if (current) {
          internal::Speculation::finish(*mine.job, [&] {
            for (std::size_t j = i + 1; j < segments.size() && j <= i + window; ++j)
              if (ahead[j].job && ahead[j].job->try_run()) return true;
            return false;
          });
          tried = std::move(mine.job->result());
        }
        if (!current || tried.retry) {
          if (mine.job) mine.job->cancel();
          tried = internal::try_straightening(mesh, seams, piece_of, hard, weights, segments[i].halfedges, a, b,
                                              pieces[a], pieces[b], tester, options);
        }
        if (pass == 0 && tried.counted) ++result.segments;
        result.tried += tried.tried;
        result.tests += tried.tests;
        if (!tried.moved) continue;
        for (Halfedge_index h : tried.old_path) set_seam(mesh, seams, seam_vertices, mesh.edge(h), false);
        for (Halfedge_index h : tried.path) set_seam(mesh, seams, seam_vertices, mesh.edge(h), true);
        for (Face_index f : tried.pieces[0].faces) piece_of[f] = a;
        for (Face_index f : tried.pieces[1].faces) piece_of[f] = b;
        pieces[a] = std::move(tried.pieces[0]);
        pieces[b] = std::move(tried.pieces[1]);
        ++moves;
        moved_at[a] = moved_at[b] = moves;
        snapshot.reset();  // tries launched from now on see the move
        ++result.straightened;
        ++moved_this_pass;
        result.cost_before += tried.old_cost;
        result.cost_after += tried.new_cost;
        result.length_before += tried.old_length;
        result.smoothed_length_before += tried.old_smoothed;
        result.length_after += tried.new_length;
        result.smoothed_length_after += tried.new_smoothed;
      }
      for (const Ahead& a : ahead)
        if (a.job) a.job->cancel();
      if (moved_this_pass == 0) break;
    }
  });
  sort_pieces(pieces);
  return result;
}

}  // namespace plushseg
