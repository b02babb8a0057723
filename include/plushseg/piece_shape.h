// SPDX-License-Identifier: GPL-3.0-or-later
//
// The shape of a flat piece: what a person who cuts it from fabric and sews it meets. A
// pattern maker draws compact pieces bounded by smooth curves; arms, hooks, ragged outlines and
// strips too narrow for the seam allowance are what they avoid. Measured on a piece's
// flattening (2D, the units of its layout):
//   solidity       2D area / area of the convex hull of its points (1 convex; low when the
//                  piece branches, hooks or has arms);
//   outline ratio  2D outline length / perimeter of that hull (1 convex; high when the
//                  outline is ragged or deeply notched);
//   narrowest      the narrowest neck or strip: the least distance between two points of the
//                  outline that are far apart along it (see narrowest_width()).
// Solidity and outline ratio are the definitions of ../shared/tools/eval_patterns.py.
//
// Concept PieceShapePolicy (docs/concepts.md): a copyable class with
//     static constexpr const char* name;
//     Piece_shape operator()(const Patch_view&, const std::vector<Eigen::Vector2d>& uv) const;
//     double quality(const Piece_shape&) const;   // in [0, 1]; 1: as good as a shape gets
//     bool acceptable(const Piece_shape&) const;  // a piece a pattern maker would draw
// Models: Compact_shape (the default) and Any_shape (shape ignored: the paper's method).
#pragma once

#include <plushseg/errors.h>
#include <plushseg/patch_view.h>

#include <CGAL/convex_hull_2.h>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <type_traits>
#include <vector>

namespace plushseg {

/// The shape figures of one flat piece; lengths and areas in the layout's units.
struct Piece_shape {
  double area = 0;            ///< 2D area, Σ |face area|
  double hull_area = 0;       ///< area of the convex hull of the piece's points
  double outline = 0;         ///< 2D length of the boundary
  double hull_perimeter = 0;  ///< perimeter of that hull
  double solidity = 1;        ///< area / hull_area, at most 1
  double outline_ratio = 1;   ///< outline / hull_perimeter, at least 1 for a disc
  /// Narrowest neck or strip (narrowest_width()); infinity when not measured or when the
  /// outline has no two parts that face each other across the piece.
  double narrowest = std::numeric_limits<double>::infinity();
  /// The piece's width: the diameter of the largest circle inside it (piece_width()); 0 when
  /// not measured.
  double width = 0;
};

namespace internal {

inline double cross_2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Area and perimeter of the convex hull of `points` (CGAL::convex_hull_2, exact predicates).
inline std::pair<double, double> convex_hull_area_perimeter(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Point_2> in;
  in.reserve(points.size());
  for (const Eigen::Vector2d& p : points) in.emplace_back(p.x(), p.y());
  std::vector<Point_2> hull;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
  if (hull.size() < 3) {  // a point or a segment: no area, its two sides
    const double length = hull.size() == 2 ? std::sqrt(CGAL::squared_distance(hull[0], hull[1])) : 0.0;
    return {0.0, 2 * length};
  }
  double area = 0, perimeter = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point_2& a = hull[i];
    const Point_2& b = hull[(i + 1) % hull.size()];
    area += a.x() * b.y() - b.x() * a.y();
    perimeter += std::sqrt(CGAL::squared_distance(a, b));
  }
  return {std::abs(area) / 2, perimeter};
}

// The hull measures of `shape` from the layout points of its piece: hull area and
// perimeter, and from them and the piece's own area and outline, solidity and outline ratio.
inline void measure_hull(Piece_shape& shape, const std::vector<Eigen::Vector2d>& points) {
  std::tie(shape.hull_area, shape.hull_perimeter) = convex_hull_area_perimeter(points);
  if (shape.hull_area > 0) shape.solidity = std::min(1.0, shape.area / shape.hull_area);
  if (shape.hull_perimeter > 0) shape.outline_ratio = shape.outline / shape.hull_perimeter;
}

inline double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace internal

namespace internal {

// Whether p lies inside the closed polygon `outline` (crossing number; boundary points count
// either way).
inline bool inside_polygon(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, n = outline.size(), j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d &a = outline[i], &b = outline[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

}  // namespace internal

/// The narrowest neck or strip of a closed outline (`outline`: its points in order): the least
/// distance from an outline point to an outline segment across the piece, that is, more than
/// `detour` times that distance away along the outline (the shorter way round) and with the
/// gap between them inside the outline. The two sides of a strip, or of a neck between two
/// lobes, face each other so; neighbouring points of a smooth or convex outline do not (a
/// corner counts only when it is sharper than 2 asin(1/detour): 29° for 4), nor do the two
/// sides of a dart or a notch, whose gap is outside (its middle must lie inside the outline,
/// at least a quarter of the gap away from it); nor teeth of the outline shorter than
/// `min_apart` along it (a step of the triangulation is no strip). Only widths under `below`
/// are looked for (a grid of that spacing then finds the candidates: O(n) for an outline
/// whose segments are shorter than it); infinity when there is none.
inline double narrowest_width(const std::vector<Eigen::Vector2d>& outline, double detour = 4, double min_apart = 0,
                              double below = std::numeric_limits<double>::infinity()) {
  const std::size_t n = outline.size();
  double best = below;
  if (n < 4 || !(below > 0)) return std::numeric_limits<double>::infinity();
  std::vector<double> arc(n + 1, 0.0);  // arc length from point 0 to point i
  for (std::size_t i = 0; i < n; ++i) arc[i + 1] = arc[i] + (outline[(i + 1) % n] - outline[i]).norm();
  const double total = arc[n];
  // The segments near each point: all of them, or those in the grid cells around it.
  const bool gridded = std::isfinite(below);
  Eigen::Vector2d low = outline.front();
  for (const Eigen::Vector2d& p : outline) low = low.cwiseMin(p);
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  auto cell = [&](const Eigen::Vector2d& p) {
    return std::pair(static_cast<long>(std::floor((p.x() - low.x()) / below)),
                     static_cast<long>(std::floor((p.y() - low.y()) / below)));
  };
  if (gridded)
    for (std::size_t j = 0; j < n; ++j) {
      const auto [ax, ay] = cell(outline[j]);
      const auto [bx, by] = cell(outline[(j + 1) % n]);
      for (long x = std::min(ax, bx); x <= std::max(ax, bx); ++x)
        for (long y = std::min(ay, by); y <= std::max(ay, by); ++y) grid[{x, y}].push_back(j);
    }
  std::vector<std::size_t> near;
  std::vector<std::pair<double, Eigen::Vector2d>> candidates;  // distance, nearest point
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    if (gridded) {
      const auto [cx, cy] = cell(outline[i]);
      for (long x = cx - 1; x <= cx + 1; ++x)
        for (long y = cy - 1; y <= cy + 1; ++y)
          if (const auto it = grid.find({x, y}); it != grid.end()) near.insert(near.end(), it->second.begin(), it->second.end());
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
    } else {
      near.resize(n);
      std::iota(near.begin(), near.end(), std::size_t(0));
    }
    candidates.clear();
    auto along = [&](std::size_t k) {  // from point i to point k along the outline, the shorter way
      const double a = std::abs(arc[k] - arc[i]);
      return std::min(a, total - a);
    };
    for (std::size_t j : near) {
      const std::size_t next = (j + 1) % n;
      if (j == i || next == i) continue;  // segments at point i
      const Eigen::Vector2d& a = outline[j];
      const Eigen::Vector2d d = outline[next] - a;
      const double length2 = d.squaredNorm();
      const double t = length2 > 0 ? std::clamp((outline[i] - a).dot(d) / length2, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d nearest = a + t * d;
      const double distance = (nearest - outline[i]).norm();
      const double apart = std::min(along(j), along(next));
      if (distance < best && apart > detour * distance && apart >= min_apart)
        candidates.emplace_back(distance, nearest);
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    // Across the piece: the gap's middle inside it, and well clear of its outline (a gap along
    // the outline, or across a notch's mouth, has its middle on it).
    auto across = [&](double distance, const Eigen::Vector2d& middle) {
      if (!internal::inside_polygon(outline, middle)) return false;
      for (std::size_t j = 0; j < n; ++j)
        if (internal::point_segment_distance(middle, outline[j], outline[(j + 1) % n]) < distance / 4) return false;
      return true;
    };
    for (const auto& [distance, nearest] : candidates)
      if (across(distance, (outline[i] + nearest) / 2)) {
        best = distance;
        break;
      }
  }
  return best < below ? best : std::numeric_limits<double>::infinity();
}

/// The width of a flattened piece: the diameter of the largest circle inside it, found near
/// its points farthest from the outline through the piece (distances along its edges from the
/// outline's points: the eight farthest points, and the centres of the eight faces with the
/// farthest corners, are measured exactly against the outline). A strip
/// this narrow has its two seam allowances meet in the middle when it is narrower than twice
/// the allowance. O(n log n) for n points.
inline double piece_width(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) {
  const std::size_t n = view.number_of_wedges();
  if (uv.size() != n || n == 0) return 0;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> outline;
  std::vector<double> depth(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop) {
      outline.emplace_back(uv[view.wedge_at_source(h)], uv[view.wedge_at_target(h)]);
      depth[view.wedge_at_source(h)] = 0;
      queue.push({0.0, view.wedge_at_source(h)});
    }
  std::vector<std::vector<int>> adjacent(n);
  for (const auto& e : view.interior_edges()) {
    adjacent[e.wedge_a].push_back(e.wedge_b);
    adjacent[e.wedge_b].push_back(e.wedge_a);
  }
  while (!queue.empty()) {
    const auto [d, w] = queue.top();
    queue.pop();
    if (d > depth[w]) continue;
    for (int v : adjacent[w])
      if (const double nd = d + (uv[v] - uv[w]).norm(); nd < depth[v]) {
        depth[v] = nd;
        queue.push({nd, v});
      }
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t candidates = std::min<std::size_t>(8, n);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(candidates), order.end(),
                    [&](int a, int b) { return depth[a] > depth[b]; });
  // And the centres of the faces deepest inside (where every point of a piece lies on its
  // outline, as in a strip one triangle wide, the widest circle sits in a face).
  const std::size_t nf = view.number_of_faces();
  std::vector<double> face_depth(nf);
  std::vector<int> faces(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& w = view.wedges(f);
    face_depth[f] = depth[w[0]] + depth[w[1]] + depth[w[2]] +
                    std::abs(internal::cross_2(uv[w[0]], uv[w[1]], uv[w[2]])) * 1e-9;  // ties: the larger
    faces[f] = static_cast<int>(f);
  }
  const std::size_t face_candidates = std::min<std::size_t>(8, nf);
  std::partial_sort(faces.begin(), faces.begin() + static_cast<std::ptrdiff_t>(face_candidates), faces.end(),
                    [&](int a, int b) { return face_depth[a] > face_depth[b]; });
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < candidates; ++i) points.push_back(uv[order[i]]);
  for (std::size_t i = 0; i < face_candidates; ++i) {
    const auto& w = view.wedges(static_cast<std::size_t>(faces[i]));
    points.push_back((uv[w[0]] + uv[w[1]] + uv[w[2]]) / 3);
  }
  double widest = 0;
  for (const Eigen::Vector2d& p : points) {
    double clearance = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : outline) clearance = std::min(clearance, internal::point_segment_distance(p, a, b));
    if (std::isfinite(clearance)) widest = std::max(widest, clearance);
  }
  return 2 * widest;
}

/// The shape of a flattened piece: solidity and outline ratio; when `narrowest_below` is
/// positive, the narrowest neck or strip if it is narrower than that (narrowest_width(); at
/// most O(boundary²)); with `width`, the piece's width (piece_width()). `uv` has one point per
/// wedge of `view`.
inline Piece_shape measure_piece_shape(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                       double narrowest_below = 0, bool width = false) {
  Piece_shape shape;
  if (uv.size() != view.number_of_wedges() || view.number_of_faces() == 0) return shape;
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
    const auto& w = view.wedges(f);
    shape.area += std::abs(internal::cross_2(uv[w[0]], uv[w[1]], uv[w[2]])) / 2;
  }
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop) shape.outline += (uv[view.wedge_at_target(h)] - uv[view.wedge_at_source(h)]).norm();
  internal::measure_hull(shape, uv);
  if (width) shape.width = piece_width(view, uv);
  if (narrowest_below > 0 && view.boundary_loops().size() == 1) {
    std::vector<Eigen::Vector2d> outline;
    for (Halfedge_index h : view.boundary_loops().front()) outline.push_back(uv[view.wedge_at_source(h)]);
    // Strips and necks, not the steps of the outline along the triangulation: the two sides
    // must be at least eight outline edges apart along it.
    shape.narrowest =
        narrowest_width(outline, 4, 8 * shape.outline / static_cast<double>(outline.size()), narrowest_below);
  }
  return shape;
}

/// The shape figures of a set of pieces, each weighted by its 3D area as
/// ../shared/tools/eval_patterns.py weighs them.
struct Piece_shape_summary {
  double solidity_mean = 1;       ///< area-weighted
  double solidity_min = 1;
  double outline_ratio_mean = 1;  ///< area-weighted
  double outline_ratio_max = 1;
  /// Pieces, and the share of the area in pieces, with a solidity under `spiky_solidity`
  /// (branching or hooked pieces).
  std::size_t spiky_pieces = 0;
  double spiky_area_share = 0;
  double narrowest = std::numeric_limits<double>::infinity();  ///< over the pieces measured
  double width_min = std::numeric_limits<double>::infinity();  ///< the narrowest piece's width
};

/// Summarises `shapes` (one per piece) weighted by `areas` (3D, one per piece).
/// \throw Invalid_argument if the two differ in size.
inline Piece_shape_summary summarize_piece_shapes(const std::vector<Piece_shape>& shapes,
                                                  const std::vector<double>& areas, double spiky_solidity = 0.6) {
  if (shapes.size() != areas.size()) throw Invalid_argument("summarize_piece_shapes: one area per shape");
  Piece_shape_summary out;
  double total = 0, solidity = 0, outline = 0, spiky = 0;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const Piece_shape& s = shapes[k];
    total += areas[k];
    solidity += areas[k] * s.solidity;
    outline += areas[k] * s.outline_ratio;
    out.solidity_min = std::min(out.solidity_min, s.solidity);
    out.outline_ratio_max = std::max(out.outline_ratio_max, s.outline_ratio);
    out.narrowest = std::min(out.narrowest, s.narrowest);
    out.width_min = std::min(out.width_min, s.width);
    if (s.solidity < spiky_solidity) {
      ++out.spiky_pieces;
      spiky += areas[k];
    }
  }
  if (total > 0) {
    out.solidity_mean = solidity / total;
    out.outline_ratio_mean = outline / total;
    out.spiky_area_share = spiky / total;
  }
  return out;
}

/// The default shape policy. Quality is solidity over outline ratio: 1 for a convex piece with
/// an outline that does not zigzag; an arm, a hook or a ragged edge lowers it. A piece is
/// acceptable when its solidity is at least `min_solidity` and its outline ratio at most
/// `max_outline_ratio`: seam removal makes no piece that is not (unless it is no worse than the
/// larger of the two it joins). The floor is what keeps arms and hooks off the pieces, and it
/// costs pieces: measured with the whole pipeline over nine toys (triceratops, bear, cow, dino,
/// elephant, stuffedtoy, spot, cat, scorpion), pieces / mean solidity / mean outline ratio: no
/// floor 509 / 0.54 / 1.43, 0.6 and 1.4 (the defaults) 611 / 0.61 / 1.27, 0.65 and 1.35
/// 626 / 0.62 / 1.26 (the method before shapes were weighed: 690 / 0.54 / 1.75).
struct Compact_shape {
  static constexpr const char* name = "compact";
  double min_solidity = 0.6;
  double max_outline_ratio = 1.4;

  Piece_shape operator()(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) const {
    return measure_piece_shape(view, uv);
  }
  double quality(const Piece_shape& s) const { return s.solidity / std::max(1.0, s.outline_ratio); }
  bool acceptable(const Piece_shape& s) const {
    return s.solidity >= min_solidity && s.outline_ratio <= max_outline_ratio;
  }
};

/// Shape ignored: every piece is acceptable and as good as any other (the paper's method,
/// where only developability decides).
struct Any_shape {
  static constexpr const char* name = "any";
  Piece_shape operator()(const Patch_view&, const std::vector<Eigen::Vector2d>&) const { return {}; }
  double quality(const Piece_shape&) const { return 1; }
  bool acceptable(const Piece_shape&) const { return true; }
};

/// True when T models PieceShapePolicy.
template <class T, class = void>
struct is_piece_shape_policy : std::false_type {};
template <class T>
struct is_piece_shape_policy<
    T, std::enable_if_t<
           std::is_convertible_v<decltype(std::declval<const T&>()(std::declval<const Patch_view&>(),
                                                                   std::declval<const std::vector<Eigen::Vector2d>&>())),
                                 Piece_shape> &&
           std::is_convertible_v<decltype(std::declval<const T&>().quality(std::declval<const Piece_shape&>())), double> &&
           std::is_convertible_v<decltype(std::declval<const T&>().acceptable(std::declval<const Piece_shape&>())), bool> &&
           std::is_convertible_v<decltype(T::name), const char*>>> : std::true_type {};
template <class T>
inline constexpr bool is_piece_shape_policy_v = is_piece_shape_policy<T>::value;

#define PLUSHSEG_REQUIRE_PIECE_SHAPE_POLICY(T)                                                   \
  static_assert(::plushseg::is_piece_shape_policy_v<T>,                                          \
                "a piece-shape policy needs `static constexpr const char* name`, a const call "  \
                "operator (const Patch_view&, const std::vector<Eigen::Vector2d>&) returning "   \
                "Piece_shape, and const quality(const Piece_shape&) -> double and "              \
                "acceptable(const Piece_shape&) -> bool (see docs/concepts.md)")

}  // namespace plushseg
