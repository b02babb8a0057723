// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9d of DESIGN.md, after outline_teeth.h: pieces cut at their necks. Seam removal
// merges what passes the developability test, and a piece that passes may still branch: an arm
// round a neighbour, a hook, two lobes joined by a neck. A pattern maker cuts such a piece
// where it narrows, for compact pieces that are easy to cut and to sew.
//
// The cut is a chord of the piece's layout between two points of its outline, at least one of
// them where the outline turns inwards (the ends of a neck), traced along the mesh's edges
// (internal::hug_line_between()). Chords are scored on the layout by the shapes of the two
// polygons they leave (PieceShapePolicy::quality()) and by their length; the best few that
// lower the piece's shape defect (area × (1 − quality)) and are short against the outline they
// cut off are traced,
// scored again on the faces, and kept where both parts keep their share of the piece's layout
// (internal::reuse_layout()): mostly no flattening is needed, as a part of a valid layout is
// valid; where the new seam's length is off and the cut gains enough to stand alone, the part
// is flattened anew from that layout.
// Neither part may be a scrap.
//
// A cut adds a piece. The smaller part is therefore first offered to its neighbours across its
// outline (the arm goes to the piece it wraps round): their union, tested from the two layouts
// side by side, replaces the neighbour where it passes and the two pieces' shape defect falls
// by at least `exchange_gain`; the pieces stay as many. Only where no neighbour takes it is
// the cut made on its own, and then only for a gain of `min_gain`. Changed pieces are tried
// again, so the sweeps end when no cut gains.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/layout_reuse.h>
#include <plushseg/internal/patch_cuts.h>
#include <plushseg/internal/seam_overlay.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>
#include <plushseg/patches.h>
#include <plushseg/piece_shape.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <vector>

namespace plushseg {

struct Piece_splitting_options {
  Developability_options test;
  /// Pieces whose shape quality (PieceShapePolicy::quality()) is at most this are tried.
  double max_quality = 0.7;
  /// A cut on its own (a piece more) is made when it lowers the piece's shape defect by at
  /// least this share of the surface's area. It is the price of a piece: measured with the
  /// whole pipeline over nine toys (bear, cat, cow, dino, elephant, scorpion, spot, stuffedtoy,
  /// triceratops), pieces / mean solidity: no splitting 620 / 0.762; 0.004 667 / 0.785 (but
  /// stuffedtoy 64 → 72 pieces); 0.005 650 / 0.779; 0.0065 633 / 0.773. Measured again once
  /// the stages before had changed, without merges by darts: 0.005 583 / 0.800; 0.004 597 /
  /// 0.807; 0.003 624 / 0.814 (stuffedtoy 71). With them (Seam_removal_options::merge_darts,
  /// the default), which save pieces: 0.005 538 / 0.800; 0.003 594 / 0.816 (stuffedtoy 64);
  /// 0.002 641 / 0.824.
  double min_gain = 0.003;
  /// A cut whose smaller part goes to a neighbour (as many pieces) is made when it lowers the
  /// two pieces' shape defect by at least this share of the surface's area.
  double exchange_gain = 0.0005;
  /// Neighbours offered the smaller part, those sharing the longest seam with it first.
  std::size_t exchange_neighbours = 3;
  /// The chord is at most this times the shorter of the two outline arcs it closes: a neck,
  /// not a slice through the piece's body.
  double max_neck = 0.5;
  /// Outline points considered as ends of chords, those where it turns inwards most first.
  std::size_t candidates = 40;
  /// Chords inside the piece traced per piece, the most promising first.
  std::size_t chords = 8;
  /// The traced cut stays within this many mean edge lengths of the chord.
  double corridor = 5;
  /// Neither part may have fewer faces, less of the surface's area, or be narrower
  /// (piece_width(), 0: any) than this: Seam_removal_options' scrap limits.
  std::size_t small_piece_faces = 10;
  double small_piece_area = 0.005;
  double min_piece_width = 0;
  /// The parts keep the piece's layout; see internal::Layout_reuse_options. Where that
  /// leaves the new seam off its 3D length and the cut would stand alone (min_gain), the part
  /// is flattened anew from that layout.
  double max_run_error = 0.002;
  double length_weight = 20;
  std::size_t relax_iterations = 30;
};

struct Piece_splitting_result {
  std::size_t tried = 0;      ///< pieces whose quality was low enough to try
  std::size_t split = 0;      ///< cuts made on their own (each a piece more)
  std::size_t exchanged = 0;  ///< cuts whose smaller part went to a neighbour
  std::size_t chords_traced = 0;
  std::size_t tests = 0;         ///< flattenings run (unions with a neighbour)
  double seam_length_added = 0;  ///< 3D, less what exchanges removed
};

namespace internal {

// One outline point of a layout's single boundary loop per entry: its wedge and position.
struct Layout_outline {
  std::vector<int> wedge;
  std::vector<Eigen::Vector2d> at;
  Layout_outline(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) {
    for (Halfedge_index h : view.boundary_loops().front()) {
      wedge.push_back(view.wedge_at_source(h));
      at.push_back(uv[static_cast<std::size_t>(wedge.back())]);
    }
  }
};

// The outline points where it turns inwards by more than `min_turn` (sine of the turn over a
// window of a fortieth of the outline each side: the steps along the triangulation are no
// necks), sharpest first, at most `count`.
inline std::vector<std::size_t> inward_points(const Outline_arcs& arcs, std::size_t count, double min_turn = 0.2) {
  const std::size_t n = arcs.size();
  const double orientation = arcs.twice_signed_area(0, n - 1) >= 0 ? 1.0 : -1.0;
  const double window = arcs.along[n] / 40;
  std::vector<std::pair<double, std::size_t>> inward;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t before = i, after = i;
    for (std::size_t s = 0; s < n && arcs.arc_length(before, i) < window; ++s) before = (before + n - 1) % n;
    for (std::size_t s = 0; s < n && arcs.arc_length(i, after) < window; ++s) after = (after + 1) % n;
    const Eigen::Vector2d u = arcs.at[i] - arcs.at[before], v = arcs.at[after] - arcs.at[i];
    if (!(u.norm() > 0 && v.norm() > 0)) continue;
    const double turn = orientation * (u.x() * v.y() - u.y() * v.x()) / (u.norm() * v.norm());
    if (turn < -min_turn) inward.push_back({turn, i});
  }
  std::sort(inward.begin(), inward.end());
  if (inward.size() > count) inward.resize(count);
  std::vector<std::size_t> out;
  for (const auto& entry : inward) out.push_back(entry.second);
  return out;
}

// Whether the chord between outline points i and j crosses the outline (or touches it)
// anywhere but at its two ends: then it does not run inside the piece.
inline bool chord_leaves_outline(const Outline_arcs& arcs, std::size_t i, std::size_t j) {
  const std::size_t n = arcs.size();
  const Eigen::Vector2d &p = arcs.at[i], &q = arcs.at[j];
  auto side = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const double s = cross_2(a, b, c);
    return s > 0 ? 1 : s < 0 ? -1 : 0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t l = (k + 1) % n;
    if (k == i || l == i || k == j || l == j) continue;
    const Eigen::Vector2d &a = arcs.at[k], &b = arcs.at[l];
    if (side(p, q, a) * side(p, q, b) <= 0 && side(a, b, p) * side(a, b, q) <= 0) return true;
  }
  return false;
}

}  // namespace internal

/// Cuts the branching pieces at their necks, giving the smaller part to a neighbour where
/// `tester` passes their union (see the file comment); hard seams stay. Updates `seams`,
/// `seam_vertices` and `pieces` (they end in sort_pieces() order).
/// \pre the pieces are exactly the patches of `seams`, each with a passing layout.
template <class Tester, class HardSeamMap, class ShapePolicy = Compact_shape>
Piece_splitting_result split_pieces_at_necks(const Surface_mesh& mesh, Seam_edge_map seams,
                                             Seam_vertex_map seam_vertices, HardSeamMap hard,
                                             std::vector<Flattened_patch>& pieces, const Tester& tester,
                                             const Piece_splitting_options& options = {},
                                             const ShapePolicy& shape_policy = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  PLUSHSEG_REQUIRE_PIECE_SHAPE_POLICY(ShapePolicy);
  Piece_splitting_result result;
  double total_area = 0;
  for (const Flattened_patch& p : pieces) total_area += p.area;
  std::vector<int> piece_of(mesh.number_of_faces(), -1);
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (Face_index f : pieces[p].faces) piece_of[f.idx()] = static_cast<int>(p);
  internal::Layout_reuse_options reuse;
  reuse.test = options.test;
  reuse.max_run_error = options.max_run_error;
  reuse.length_weight = options.length_weight;
  reuse.relax_iterations = options.relax_iterations;
  const double least_area = options.small_piece_area * total_area;
  const double least_gain = options.min_gain * total_area, least_exchange = options.exchange_gain * total_area;
  auto edge_length = [&](Edge_index e) {
    return std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  };
  auto defect_of = [&](const Patch_view& view, const std::vector<Eigen::Vector2d>& uv, double area_3d) {
    return area_3d * (1 - shape_policy.quality(shape_policy(view, uv)));
  };
  // The pieces' shape defects, measured when first asked for and again once a piece changes.
  std::vector<double> known_defect(pieces.size(), -1.0);
  auto piece_defect = [&](int p) {
    double& known = known_defect[static_cast<std::size_t>(p)];
    if (known < 0) {
      const Patch_view view(mesh, seams, seam_vertices, pieces[p].faces);
      known = defect_of(view, internal::joined_layout(view, pieces[p], nullptr), pieces[p].area);
    }
    return known;
  };

  // The smaller part `arm` of piece `id`, cut off along `cut`, offered to its neighbours: the
  // neighbour whose union with it passes and gains most against `before` (the defect of the
  // piece and the neighbour, less the other part's), or -1.
  using Failed_union = std::tuple<Face_index, std::size_t, Face_index, std::size_t>;  // (lowest face, size) of both
  std::set<Failed_union> failed;
  struct Offer {
    int taker = -1;
    Flattened_patch grown;
    std::vector<Edge_index> removed;  // sorted: the seams between the part and the taker
  };
  auto offer = [&](const Flattened_patch& arm, const std::vector<Edge_index>& cut, int id, double piece_defect_now,
                   double other_defect) {
    Offer best;
    std::map<int, std::vector<Edge_index>> shared;
    std::map<int, double> shared_length;
    std::vector<int> refused;  // neighbours across a hard seam
    for (Face_index f : arm.faces)
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        const Halfedge_index o = mesh.opposite(h);
        if (mesh.is_border(o)) continue;
        const int q = piece_of[mesh.face(o).idx()];
        if (q == id) continue;
        if (get(hard, mesh.edge(h))) refused.push_back(q);
        shared[q].push_back(mesh.edge(h));
        shared_length[q] += edge_length(mesh.edge(h));
      }
    std::vector<std::pair<double, int>> order;
    for (const auto& [q, length] : shared_length)
      if (std::find(refused.begin(), refused.end(), q) == refused.end()) order.push_back({-length, q});
    std::sort(order.begin(), order.end());
    if (order.size() > options.exchange_neighbours) order.resize(options.exchange_neighbours);
    double best_gain = least_exchange;
    for (const auto& [minus_length, q] : order) {
      std::vector<Edge_index>& removed = shared[q];
      std::sort(removed.begin(), removed.end());
      const internal::Seam_edge_overlay<Seam_edge_map> changed{seams, &removed, &cut};
      const internal::Seam_vertices_of<decltype(changed)> changed_vertices{&mesh, changed};
      std::vector<Face_index> faces = pieces[q].faces;
      faces.insert(faces.end(), arm.faces.begin(), arm.faces.end());
      std::sort(faces.begin(), faces.end());
      // A union that failed before, with the same pieces, fails again.
      const Failed_union key{pieces[q].faces.front(), pieces[q].faces.size(), arm.faces.front(), arm.faces.size()};
      if (failed.count(key)) continue;
      const Patch_view view(mesh, changed, changed_vertices, faces);
      if (!view.is_disc()) continue;
      const double before = piece_defect_now + piece_defect(q) - other_defect;
      std::vector<Eigen::Vector2d> start = internal::joined_layout(view, pieces[q], &arm);
      const double area_3d = pieces[q].area + arm.area;
      if (before - defect_of(view, start, area_3d) < best_gain) continue;  // flattening changes shape little
      Developability_result test;
      if constexpr (supports_warm_start<Tester>::value) test = tester(view, options.test, std::move(start));
      else test = tester(view, options.test);
      ++result.tests;
      if (!test.passes) {
        failed.insert(key);
        continue;
      }
      const double gain = before - defect_of(view, test.uv, area_3d);
      if (gain < best_gain) continue;
      best_gain = gain;
      best.taker = q;
      best.grown = make_flattened_patch(view, std::move(faces), std::move(test), area_3d);
      best.removed = removed;
    }
    return best;
  };

  std::vector<std::size_t> work(pieces.size());
  for (std::size_t k = 0; k < work.size(); ++k) work[k] = k;
  for (std::size_t next = 0; next < work.size(); ++next) {
    const std::size_t id = work[next];
    if (pieces[id].faces.size() < 2 * options.small_piece_faces || pieces[id].area < 2 * least_area) continue;
    const Patch_view view(mesh, seams, seam_vertices, pieces[id].faces);
    if (!view.is_disc() || view.boundary_loops().size() != 1) continue;
    const std::vector<Eigen::Vector2d> uv = internal::joined_layout(view, pieces[id], nullptr);
    const Piece_shape shape = shape_policy(view, uv);
    if (shape_policy.quality(shape) > options.max_quality || !(shape.area > 0)) continue;
    ++result.tried;
    const double defect = pieces[id].area * (1 - shape_policy.quality(shape));
    known_defect[id] = defect;

    const internal::Layout_outline outline(view, uv);
    const internal::Outline_arcs arcs(outline.at);
    const std::size_t n = arcs.size();
    const double orientation = arcs.twice_signed_area(0, n - 1) >= 0 ? 1.0 : -1.0;
    std::vector<char> is_inward(n, 0);
    for (std::size_t i : internal::inward_points(arcs, options.candidates)) is_inward[i] = 1;
    // The chords' ends: every point of a short outline; else the inward points and 24 more
    // spread evenly along it.
    std::vector<std::size_t> ends;
    const std::size_t spacing = n <= options.candidates + 24 ? 1 : n / 24;
    for (std::size_t i = 0; i < n; ++i)
      if (is_inward[i] || i % spacing == 0) ends.push_back(i);

    struct Chord {
      double rank;
      std::size_t from, to;
    };
    std::vector<Chord> chords;
    for (std::size_t x = 0; x < ends.size(); ++x)
      for (std::size_t y = x + 1; y < ends.size(); ++y) {
        const std::size_t i = ends[x], j = ends[y];
        if (!is_inward[i] && !is_inward[j]) continue;
        const double chord = (arcs.at[j] - arcs.at[i]).norm();
        if (!(chord > 0) || chord > options.max_neck * std::min(arcs.arc_length(i, j), arcs.arc_length(j, i)))
          continue;
        // Both polygons on the piece's side of the chord: the chord runs inside.
        if (orientation * arcs.twice_signed_area(i, j) <= 0 || orientation * arcs.twice_signed_area(j, i) <= 0)
          continue;
        const Piece_shape first = arcs.shape(i, j), second = arcs.shape(j, i);
        if (std::min(first.area, second.area) / shape.area * pieces[id].area < least_area) continue;
        const double predicted = pieces[id].area / (first.area + second.area) *
                                 (first.area * (1 - shape_policy.quality(first)) +
                                  second.area * (1 - shape_policy.quality(second)));
        // Ranked by the gain less a tenth of the chord over √area (as best_shaped_cut()
        // scores cuts): of chords that leave equally good parts, the shortest.
        if (defect - predicted >= least_exchange)
          chords.push_back({defect - predicted - 0.1 * chord * std::sqrt(shape.area), i, j});
      }
    std::stable_sort(chords.begin(), chords.end(), [](const Chord& a, const Chord& b) { return a.rank > b.rank; });

    const internal::Layout_frame frame(view, uv);
    for (std::size_t k = 0, inside = 0; k < chords.size() && inside < options.chords; ++k) {
      const Eigen::Vector2d from = arcs.at[chords[k].from], to = arcs.at[chords[k].to];
      if (internal::chord_leaves_outline(arcs, chords[k].from, chords[k].to)) continue;
      ++inside;
      const Eigen::Vector2d d = (to - from).normalized(), normal(-d.y(), d.x());
      std::vector<Edge_index> cut = internal::hug_line_between(
          view, uv, frame, {normal, normal.dot(from)}, outline.wedge[chords[k].from], outline.wedge[chords[k].to],
          options.corridor);
      if (cut.empty() || !internal::splits_into_two_discs(view, cut, options.small_piece_faces)) continue;
      ++result.chords_traced;
      const std::vector<std::vector<int>> local_parts = internal::parts_after_cut(view, cut);
      // The parts' shapes on the piece's layout, before any flattening: a cut that cannot gain
      // is not made, and one that cannot stand alone has its parts flattened only where the
      // layout serves as it is.
      double predicted = 0, parts_2d = 0;
      for (const std::vector<int>& part : local_parts) {
        std::vector<char> in_part(view.number_of_faces(), 0);
        for (int f : part) in_part[static_cast<std::size_t>(f)] = 1;
        const Piece_shape part_shape = internal::part_shape(view, uv, in_part);
        parts_2d += part_shape.area;
        predicted += part_shape.area * (1 - shape_policy.quality(part_shape));
      }
      if (!(parts_2d > 0)) continue;
      predicted *= pieces[id].area / parts_2d;
      if (defect - predicted < least_exchange) continue;
      const bool alone = defect - predicted >= least_gain;
      const std::vector<Edge_index> none;
      const internal::Seam_edge_overlay<Seam_edge_map> cut_seams{seams, &none, &cut};
      const internal::Seam_vertices_of<decltype(cut_seams)> cut_vertices{&mesh, cut_seams};
      std::array<Flattened_patch, 2> parts;
      std::array<double, 2> part_defect{};
      bool made = true;
      for (std::size_t s = 0; s < 2 && made; ++s) {
        std::vector<Face_index> faces;
        for (int f : local_parts[s]) faces.push_back(view.faces()[static_cast<std::size_t>(f)]);
        std::sort(faces.begin(), faces.end());
        const Patch_view part_view(mesh, cut_seams, cut_vertices, faces);
        Developability_result test;
        made = internal::reuse_layout(mesh, seams, seam_vertices, part_view, pieces[id], reuse, test);
        if (!made && alone && part_view.is_disc()) {
          // The layout keeps every face but not the new seam's length: flattened anew from it.
          if constexpr (supports_warm_start<Tester>::value)
            test = tester(part_view, options.test, internal::joined_layout(part_view, pieces[id], nullptr));
          else
            test = tester(part_view, options.test);
          ++result.tests;
          made = test.passes;
        }
        made = made && (options.min_piece_width <= 0 || piece_width(part_view, test.uv) >= options.min_piece_width);
        if (!made) break;
        parts[s] = make_flattened_patch(part_view, std::move(faces), std::move(test));
        part_defect[s] = defect_of(part_view, parts[s].uv, parts[s].area);
        made = parts[s].area >= least_area;
      }
      if (!made || defect - part_defect[0] - part_defect[1] < least_exchange) continue;
      const std::size_t arm = parts[0].area <= parts[1].area ? 0 : 1, body = 1 - arm;
      Offer taken = offer(parts[arm], cut, static_cast<int>(id), defect, part_defect[body]);
      if (taken.taker < 0 && defect - part_defect[0] - part_defect[1] < least_gain) continue;

      for (Edge_index e : cut) {
        set_seam(mesh, seams, seam_vertices, e, true);
        result.seam_length_added += edge_length(e);
      }
      for (Face_index f : parts[body].faces) piece_of[f.idx()] = static_cast<int>(id);
      pieces[id] = std::move(parts[body]);
      known_defect[id] = part_defect[body];
      work.push_back(id);
      if (taken.taker >= 0) {
        for (Edge_index e : taken.removed) {
          set_seam(mesh, seams, seam_vertices, e, false);
          result.seam_length_added -= edge_length(e);
        }
        const auto q = static_cast<std::size_t>(taken.taker);
        for (Face_index f : taken.grown.faces) piece_of[f.idx()] = taken.taker;
        pieces[q] = std::move(taken.grown);
        known_defect[q] = -1;
        work.push_back(q);
        ++result.exchanged;
      } else {
        for (Face_index f : parts[arm].faces) piece_of[f.idx()] = static_cast<int>(pieces.size());
        pieces.push_back(std::move(parts[arm]));
        known_defect.push_back(part_defect[arm]);
        work.push_back(pieces.size() - 1);
        ++result.split;
      }
      break;
    }
  }
  sort_pieces(pieces);
  return result;
}

}  // namespace plushseg
