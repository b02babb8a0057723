// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 6 of DESIGN.md: the developability test (paper §3.2). A tester flattens a patch at
// true scale and measures the area change of every face; the patch passes when the worst
// change is at most the threshold h and no face is flipped.
//
// Concept DevelopabilityTester (docs/concepts.md): a copyable class with
//     static constexpr const char* name;
//     Developability_result operator()(const Patch_view& patch,
//                                      const Developability_options& options) const;
// Models: Arap_tester (the default: it gives the lower δ on the data meshes, see
// docs/concepts.md) and Lpfb_tester (the paper's). Both first apply isoperimetric_bound(),
// which rejects hopeless patches before any solve.
#pragma once

#include <plushseg/flattening.h>
#include <plushseg/patch_view.h>

#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace plushseg {

/// How the area change of a face, r = A′/A (A′ the flattened area), becomes δ.
enum class Area_measure {
  absolute,  ///< δ = max |r − 1|: growth and shrinkage both count (DESIGN.md)
  expansion  ///< δ = max (r − 1): the paper's eq. 9, only growth counts
};

struct Developability_options {
  double threshold = 0.05;  ///< h
  Area_measure measure = Area_measure::absolute;
  /// A piece whose outline crosses itself cannot be cut from one sheet: it fails unless this
  /// is set.
  bool allow_overlaps = false;
};

struct Developability_result {
  bool passes = false;
  /// The measured δ; when the bound rejected the patch, the bound (a lower bound of δ).
  double delta = std::numeric_limits<double>::infinity();
  /// Per wedge of the patch view; empty when rejected before flattening.
  std::vector<Eigen::Vector2d> uv;
  /// Per face of the patch view: r − 1 (signed; a flipped face has r < 0).
  std::vector<double> face_area_change;
  std::size_t flipped_faces = 0;
  /// Pairs of boundary segments that intersect without sharing a wedge (touching counts).
  std::size_t boundary_overlaps = 0;
  bool rejected_by_bound = false;
  const char* tester = "";
  std::string message;  ///< why the flattening failed, if it did
};

/// True when T models DevelopabilityTester.
template <class T, class = void>
struct is_developability_tester : std::false_type {};
template <class T>
struct is_developability_tester<
    T, std::enable_if_t<std::is_convertible_v<
           decltype(std::declval<const T&>()(std::declval<const Patch_view&>(),
                                             std::declval<const Developability_options&>())),
           Developability_result> && std::is_convertible_v<decltype(T::name), const char*>>>
    : std::true_type {};
template <class T>
inline constexpr bool is_developability_tester_v = is_developability_tester<T>::value;

#define PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(T)                                             \
  static_assert(::plushseg::is_developability_tester_v<T>,                                    \
                "a developability tester needs `static constexpr const char* name` and a "    \
                "const call operator (const Patch_view&, const Developability_options&) "     \
                "returning Developability_result (see docs/concepts.md)")

/// A lower bound of δ (absolute measure) for any flattening that keeps the boundary's length:
/// the flattened area is at most L²/(4π) (the isoperimetric inequality, which also bounds the
/// winding-number area of a self-overlapping boundary, Banchoff–Pohl), so some face shrinks by
/// at least 1 − L²/(4π A). Sewing needs the boundary at its length, so a patch this bound
/// rejects cannot be cut from fabric whatever the flattening. 0 when it says nothing.
inline double isoperimetric_bound(const Patch_view& patch, const Patch_geometry& g) {
  if (!patch.is_disc() || !(g.total_area > 0)) return 0.0;
  double perimeter = 0;
  for (Halfedge_index h : patch.boundary_loops().front())
    perimeter += std::sqrt(CGAL::squared_distance(patch.point(patch.wedge_at_source(h)),
                                                  patch.point(patch.wedge_at_target(h))));
  return std::max(0.0, 1.0 - perimeter * perimeter / (4 * M_PI * g.total_area));
}

/// The pairs of boundary halfedges of the flattened patch whose segments intersect, touching
/// included, other than neighbours sharing a wedge. Boxes first (CGAL's box_intersection_d),
/// then exact segment predicates.
inline std::vector<std::pair<Halfedge_index, Halfedge_index>> boundary_overlap_pairs(
    const Patch_view& patch, const std::vector<Eigen::Vector2d>& uv) {
  struct Segment {
    int a, b;
    Halfedge_index h;
  };
  std::vector<Segment> segments;
  for (const auto& loop : patch.boundary_loops())
    for (Halfedge_index h : loop) segments.push_back({patch.wedge_at_source(h), patch.wedge_at_target(h), h});
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box> boxes;
  boxes.reserve(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Eigen::Vector2d &p = uv[segments[i].a], &q = uv[segments[i].b];
    double lo[2] = {std::min(p.x(), q.x()), std::min(p.y(), q.y())};
    double hi[2] = {std::max(p.x(), q.x()), std::max(p.y(), q.y())};
    boxes.emplace_back(lo, hi, i);
  }
  std::vector<std::pair<Halfedge_index, Halfedge_index>> pairs;
  auto test = [&](const Box& x, const Box& y) {
    const Segment &s = segments[x.info()], &t = segments[y.info()];
    if (s.a == t.a || s.a == t.b || s.b == t.a || s.b == t.b) return;
    const Kernel::Segment_2 u(Point_2(uv[s.a].x(), uv[s.a].y()), Point_2(uv[s.b].x(), uv[s.b].y()));
    const Kernel::Segment_2 v(Point_2(uv[t.a].x(), uv[t.a].y()), Point_2(uv[t.b].x(), uv[t.b].y()));
    if (CGAL::do_intersect(u, v)) pairs.emplace_back(s.h, t.h);
  };
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
      boxes.begin(), boxes.end(), test, std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);
  return pairs;
}

/// How many pairs of boundary segments of the flattened patch intersect
/// (boundary_overlap_pairs()).
inline std::size_t count_boundary_overlaps(const Patch_view& patch,
                                           const std::vector<Eigen::Vector2d>& uv) {
  return boundary_overlap_pairs(patch, uv).size();
}

/// Measures a flattening: fills delta, face_area_change, flipped_faces, boundary_overlaps and
/// passes.
inline void measure_flattening(const Patch_view& patch, const Patch_geometry& g,
                               const Developability_options& options,
                               Developability_result& result) {
  const std::size_t nf = patch.number_of_faces();
  result.face_area_change.resize(nf);
  result.flipped_faces = 0;
  double worst = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const double a2 = flattened_area(patch, result.uv, f);
    const double r = g.area[f] > 0 ? a2 / g.area[f] : 1.0;
    result.face_area_change[f] = r - 1;
    if (!(a2 > 0) && g.area[f] > 0) ++result.flipped_faces;
    const double d = options.measure == Area_measure::absolute ? std::abs(r - 1) : r - 1;
    worst = std::max(worst, d);
  }
  result.delta = worst;
  result.passes = worst <= options.threshold && result.flipped_faces == 0;
  if (result.passes && !options.allow_overlaps) {
    result.boundary_overlaps = count_boundary_overlaps(patch, result.uv);
    result.passes = result.boundary_overlaps == 0;
  }
}

namespace internal {
// `bound_factor`: the tester rejects a patch before flattening it when the isoperimetric bound
// exceeds bound_factor × h (1 where the bound is strict).
template <class Flatten>
Developability_result run_tester(const Patch_view& patch, const Developability_options& options,
                                 const char* name, double bound_factor, Flatten flatten) {
  Developability_result result;
  result.tester = name;
  if (!patch.is_disc()) {
    result.message = "not a disc";
    return result;
  }
  const Patch_geometry g(patch);
  if (options.measure == Area_measure::absolute) {
    const double bound = isoperimetric_bound(patch, g);
    if (bound > bound_factor * options.threshold) {
      result.delta = bound;
      result.rejected_by_bound = true;
      return result;
    }
  }
  Flattening flat = flatten(patch, g, result);
  if (result.rejected_by_bound) return result;
  if (!flat.ok) {
    result.message = flat.message;
    return result;
  }
  result.uv = std::move(flat.uv);
  measure_flattening(patch, g, options, result);
  return result;
}
}  // namespace internal

/// The paper's tester: LPFB boundary, then the interior with the boundary fixed. After the
/// boundary solve, the polygon's area alone may already prove the patch fails (its faces'
/// areas sum to it): then the interior is not solved.
class Lpfb_tester {
 public:
  static constexpr const char* name = "lpfb";
  static constexpr double bound_factor = 1.0;
  Lpfb_options options;

  Developability_result operator()(const Patch_view& patch,
                                   const Developability_options& test) const {
    return internal::run_tester(patch, test, name, 1.0,
                                [&](const Patch_view& p, const Patch_geometry& g,
                                    Developability_result& result) {
      Flattening boundary = lpfb_boundary(p, g, options);
      if (!boundary.ok) return boundary;
      double polygon = 0;  // shoelace over the loop
      for (Halfedge_index h : p.boundary_loops().front()) {
        const Eigen::Vector2d& a = boundary.uv[p.wedge_at_source(h)];
        const Eigen::Vector2d& b = boundary.uv[p.wedge_at_target(h)];
        polygon += (a.x() * b.y() - b.x() * a.y()) / 2;
      }
      const double mean_change = polygon / g.total_area - 1;
      const double bound = test.measure == Area_measure::absolute ? std::abs(mean_change)
                                                                  : mean_change;
      if (bound > test.threshold) {
        result.delta = bound;
        result.rejected_by_bound = true;
        return boundary;
      }
      return flatten_interior(p, g, boundary.uv, options.interior_arap_iterations);
    });
  }
};

/// A layout's worst area change (δ under the test's measure) and whether a face is flipped
/// (flattened area not positive): the test without the outline check, cheap enough to watch
/// every iteration of a flattening.
struct Layout_area_change {
  double worst = 0;
  bool flipped = false;
};
inline Layout_area_change layout_area_change(const Patch_view& patch, const Patch_geometry& g,
                                             const Developability_options& test,
                                             const std::vector<Eigen::Vector2d>& uv) {
  Layout_area_change out;
  for (std::size_t f = 0; f < patch.number_of_faces(); ++f) {
    const double a2 = flattened_area(patch, uv, f);
    if (!(a2 > 0)) out.flipped = true;
    const double r = g.area[f] > 0 ? a2 / g.area[f] - 1 : 0.0;
    out.worst = std::max(out.worst, test.measure == Area_measure::absolute ? std::abs(r) : r);
  }
  return out;
}

/// Watches ARAP's iterations for the test's decision: stop as soon as the layout passes
/// (every face within h, none flipped: a valid flattening, whatever further iterations would
/// give), or when after `patience` iterations it is still far from passing.
/// With `runs`, a layout passes only when each run is also within `run_tolerance` of its
/// length.
inline Flattening_monitor decision_monitor(const Patch_view& patch, const Patch_geometry& g,
                                           const Developability_options& test,
                                           const std::vector<Run_target>& runs = {},
                                           double run_tolerance = 0, std::size_t patience = 6,
                                           double hopeless = 3.0) {
  return [&patch, &g, test, &runs, run_tolerance, patience, hopeless](
             const std::vector<Eigen::Vector2d>& uv, std::size_t iteration) {
    const auto [worst, flipped] = layout_area_change(patch, g, test, uv);
    const bool lengths_ok = worst_run_error(runs, uv) <= run_tolerance;
    if (!flipped && worst <= test.threshold && lengths_ok) return true;
    return iteration >= patience && worst > hopeless * test.threshold;
  };
}

/// ARAP with a free boundary from LSCM: near-isometric, but the boundary may stretch, so
/// the isoperimetric bound is not strict for it: ARAP spreads the shortage of area over
/// stretched boundary faces too. On spherical caps its δ is 0.55–0.7 times the bound; on the
/// patches of the data meshes it was never below 1.3 times (test
/// Developability.BoundIsSafeForArapOnDataMeshes). It rejects when the bound exceeds 2h.
class Arap_tester {
 public:
  static constexpr const char* name = "arap";
  static constexpr double bound_factor = 2.0;
  Arap_options options;
  /// Stiffness (relative to the mean cotangent weight) of springs that pull every side of
  /// every seam segment (Patch_view::boundary_runs()) to its 3D length, so that the two sides
  /// of a seam come out as long, as sewing needs. A layout passes only when every run is
  /// within `run_tolerance` of its length. 0: plain ARAP, boundary lengths free.
  double run_length_weight = 0;
  double run_tolerance = 0.002;

  std::vector<Run_target> runs(const Patch_view& p) const {
    if (run_length_weight <= 0) return {};
    return boundary_run_targets(p);
  }

  Developability_result operator()(const Patch_view& patch,
                                   const Developability_options& test) const {
    return internal::run_tester(patch, test, name, bound_factor,
                                [&](const Patch_view& p, const Patch_geometry& g,
                                    Developability_result&) {
      Flattening start = flatten_lscm(p, g);
      if (!start.ok) return start;
      const std::vector<Run_target> r = runs(p);
      return flatten_arap(p, g, std::move(start.uv), arap_options(test), decision_monitor(p, g, test, r, run_tolerance),
                          {}, run_length_weight, r);
    });
  }

  /// The same from a caller's starting layout (one uv per wedge), e.g. two pieces' flattenings
  /// put side by side before they merge: no LSCM solve, and fewer ARAP iterations.
  Developability_result operator()(const Patch_view& patch, const Developability_options& test,
                                   const std::vector<Eigen::Vector2d>& start) const {
    if (start.size() != patch.number_of_wedges()) return (*this)(patch, test);
    return internal::run_tester(patch, test, name, bound_factor,
                                [&](const Patch_view& p, const Patch_geometry& g,
                                    Developability_result&) {
      const std::vector<Run_target> r = runs(p);
      return flatten_arap(p, g, start, arap_options(test), decision_monitor(p, g, test, r, run_tolerance), {},
                          run_length_weight, r);
    });
  }

 private:
  // Re-weighting rounds (Arap_options::reweight_rounds) only while a face is beyond h.
  Arap_options arap_options(const Developability_options& test) const {
    Arap_options o = options;
    o.reweight_above = std::max(o.reweight_above, test.threshold);
    return o;
  }
};

/// True when the tester can start from a given layout (tester(view, options, start)).
template <class T, class = void>
struct supports_warm_start : std::false_type {};
template <class T>
struct supports_warm_start<
    T, std::void_t<decltype(std::declval<const T&>()(std::declval<const Patch_view&>(),
                                                    std::declval<const Developability_options&>(),
                                                    std::declval<const std::vector<Eigen::Vector2d>&>()))>>
    : std::true_type {};

/// Tests the patch made of `faces` (a union of components of the mesh cut along `seams`).
template <class Tester, class FaceRange>
Developability_result test_developability(const Surface_mesh& mesh, Seam_edge_map seams,
                                          Seam_vertex_map seam_vertices, const FaceRange& faces,
                                          const Tester& tester,
                                          const Developability_options& options = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  const Patch_view patch(mesh, seams, seam_vertices, faces);
  return tester(patch, options);
}

}  // namespace plushseg
