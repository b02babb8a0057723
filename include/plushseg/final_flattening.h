// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 10 of DESIGN.md: the final flattening. Fabric sewn along a seam puckers unless both
// sides have the same length; plushseg makes every side of every seam segment (the run of a
// piece's outline between two junctions) as long in the plane as it is on the model, so both
// sides agree without the pieces having to agree with each other. The ARAP tester already
// pulls every run to its 3D length and passes a layout only within 0.2 % of it
// (Arap_tester::run_length_weight); here each piece is flattened once more, to convergence,
// with the runs of the final seams (merges join runs, and local seams split their neighbours'
// runs). A piece that then leaves h, flips a face or crosses its own outline keeps its layout if
// that is within half the allowed mismatch; otherwise finalize_pieces() splits it until its parts
// follow (a single triangle always does: its sides at their 3D lengths are its 3D shape).
#pragma once

#include <plushseg/developability.h>
#include <plushseg/flattening.h>
#include <plushseg/internal/memoized_tester.h>
#include <plushseg/internal/parallel.h>
#include <plushseg/internal/seam_overlay.h>
#include <plushseg/local_seams.h>
#include <plushseg/outline_teeth.h>
#include <plushseg/patch_view.h>
#include <plushseg/seam_graph.h>
#include <plushseg/seam_removal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

namespace plushseg {

struct Final_flattening_options {
  Developability_options test;
  /// ARAP iterations with every run pulled to its 3D length.
  std::size_t interior_iterations = 100;
  /// The iterations stop once every run is within this (relative) of its 3D length: the two
  /// sides of a seam then agree to twice that, well inside max_mismatch. Iterating on to
  /// convergence changed little but the time (bear: 0.13 s against 0.03 s; worst mismatch
  /// 0.45 % either way). 0: iterate to convergence.
  double run_tolerance = 0.001;
  /// When positive, the iterations also end at the first iterate within h, with no flipped
  /// face, whose every run is within this (relative) of its 3D length, and nearer to it than
  /// the layout given and than half of max_mismatch (the iterates kept as a fallback). For a
  /// caller that only asks whether the sides can be pulled within a limit, as
  /// smooth_piece_seams() does with half of max_mismatch: where the runs settle just above
  /// run_tolerance, the iterations otherwise go on through every re-weighting round (spot:
  /// 5 × 100 iterations on its 1290-face piece in each of four rounds of giving curves back).
  /// 0: off.
  double accept_run_error = 0;
  /// Stiffness of the run springs, relative to the mean cotangent weight.
  double length_weight = 20;
  /// Arap_options::reweight_rounds for equalising, and (finalize_flattening()) at least as many
  /// for the tester that lays pieces out afresh and tests the scraps' unions. All of them fail
  /// first on small faces, such as the corners the seam curves cut off: with them the nine
  /// models' scraps taken in rise from 11 to 57 (armadillo: 230 pieces → 165).
  std::size_t arap_reweight_rounds = 4;
  /// finalize_pieces(): the two sides of every seam must agree to this (relative).
  double max_mismatch = 0.005;
  /// Where the fully pulled layout fails the test, the blends (1 − t)·given + t·pulled for
  /// t = k / (blend_steps + 1), k = 1 … blend_steps, are tried: the first whose runs are within
  /// 0.4 × max_mismatch, if it passes. 0: none. Most pieces that failed on their new seam
  /// curves (smooth_piece_seams() equalises too) had passed h and failed only here, the
  /// springs pulling their sides to 0.1 % and a face past h: bear gives back 11 curves
  /// instead of 23; and the final absorption takes in more scraps (armadillo: 165 pieces → 157).
  std::size_t blend_steps = 16;
  /// finalize_pieces(): how many times pieces that cannot follow are split.
  std::size_t max_split_rounds = 12;
  /// finalize_pieces(): how the split parts are tested and split further.
  Local_seam_options local;
  /// absorb_small_final_pieces(): pieces with fewer faces are merged into a neighbour; so are
  /// pieces under Seam_removal_options::small_piece_area of the surface, and pieces narrower
  /// than min_piece_width (the layouts' units; 0: any width).
  std::size_t small_piece_faces = 10;
  double min_piece_width = 0;
  /// Darts with which a scrap may be absorbed (Seam_removal_options::scrap_darts).
  std::size_t scrap_darts = Seam_removal_options().scrap_darts;
  /// Seam_removal_options::scrap_darts_across_runs, on here: the merges across one of several
  /// runs of seam a scrap shares with a neighbour are tried with darts too (the nine models at
  /// 30 cm: 599 pieces and 28 scraps instead of 611 and 38; armadillo 136 and 42 instead of 134
  /// and 40).
  bool scrap_darts_across_runs = true;
  /// Whether a scrap may be shared out among its neighbours (Seam_removal_options::dissolve_scraps).
  bool dissolve_scraps = Seam_removal_options().dissolve_scraps;
  /// Whether a scrap's union that crosses itself at a dart is tried with the dart sewn shut
  /// (Seam_removal_options::close_crossing_darts).
  bool close_crossing_darts = Seam_removal_options().close_crossing_darts;
  /// absorb_small_final_pieces(): how many times the scraps are absorbed, each time leaving
  /// alone those whose absorption the seams could not follow.
  std::size_t max_absorption_rounds = 4;
  /// reshape_final_pieces(): rounds in which two neighbours are divided anew where that leaves
  /// better shapes, as seam removal does (Seam_removal_options::reshape_rounds; 0: none).
  std::size_t reshape_rounds = Seam_removal_options().reshape_rounds;
  /// move_final_outline_teeth(): the teeth still on the outlines at the end moved across, each
  /// piece relaxed (at most `teeth_relax_iterations` per round) with this many re-weighting
  /// rounds to a layout that passes (Outline_teeth_options::reweight_rounds); 0: the teeth
  /// stay. The teeth stage after the straightening has no rounds, so as to leave removal's
  /// pieces the slack the later stages need: with them there, the nine models end with 21
  /// pieces more, and here with none more. 100 iterations instead of 30 move a quarter more
  /// teeth on cow at 1.7 times this step's time.
  std::size_t teeth_reweight_rounds = 4;
  std::size_t teeth_relax_iterations = 30;
  /// Outline_teeth_options::max_fan_faces and max_fan_angle there: the spikes of two or three
  /// faces round one seam vertex move too, where their angle is under 120°. With any angle
  /// below 180°, spot's step takes twice as long for a jaggedness of 1.027 instead of 1.030.
  std::size_t teeth_fan_faces = 3;
  double teeth_fan_angle = 2 * CGAL_PI / 3;
  /// Worker threads, one piece each (0: all available). Results do not depend on it.
  std::size_t threads = 0;
};

struct Final_flattening_result {
  std::size_t split_rounds = 0;   ///< rounds of splitting pieces that could not follow
  std::size_t split_pieces = 0;   ///< pieces split so
  std::size_t relaid_pieces = 0;  ///< pieces that could not follow, laid out afresh instead of split
  std::size_t equalised_pieces = 0;
  std::size_t kept_pieces = 0;  ///< equalising would have failed the test: left as they were
  /// Over all seam segments: max |L₁ − L₂| / ((L₁ + L₂)/2) of the two sides' 2D lengths,
  /// before and after.
  double worst_mismatch_before = 0;
  double worst_mismatch_after = 0;
  double worst_delta = 0;
  std::size_t absorbed_small = 0;  ///< tiny pieces merged into a neighbour at the end
  std::size_t recut_small = 0;     ///< tiny pieces cut anew with a neighbour at the end
  std::size_t darted_small = 0;    ///< tiny pieces absorbed with darts at the end
  std::size_t dissolved_small = 0; ///< tiny pieces shared out among neighbours at the end
  /// Tiny pieces' unions at the end that passed once crossing darts were sewn shut
  /// (Seam_removal_options::close_crossing_darts), whether or not the union taken was one.
  std::size_t closed_dart_unions = 0;
  std::size_t absorption_rounds = 0;  ///< passes of the final scrap absorption (0: no scraps)
  /// Scraps whose merge could not follow its seams, left as they were in the last pass.
  std::size_t scraps_left_alone = 0;
  /// absorb_small_final_pieces(): the scraps (and narrow pieces) it left, each by its faces,
  /// with what stopped its nearest union (Scrap_left).
  std::vector<Scrap_left> scraps_left;
  /// Neighbours divided anew for shape at the end (reshape_final_pieces()).
  std::size_t reshaped_pairs = 0;
  /// Pairs reshaped but given back, as the seams could then not be equalised.
  std::size_t reshapes_given_back = 0;
  /// move_final_outline_teeth(): teeth on the outlines at the end, those moved across, and
  /// those moved but given back, as a seam's sides then disagreed by more than max_mismatch.
  std::size_t teeth = 0, moved_teeth = 0, teeth_given_back = 0;
};

namespace internal {

// The 2D length of every patch-side boundary halfedge of every piece (NaN elsewhere), and the
// worst relative mismatch across seam edges.
inline std::vector<double> boundary_lengths(const Surface_mesh& mesh, Seam_edge_map seams,
                                            Seam_vertex_map seam_vertices,
                                            const std::vector<Flattened_patch>& pieces) {
  std::vector<double> length(mesh.number_of_halfedges(), std::numeric_limits<double>::quiet_NaN());
  for (const Flattened_patch& p : pieces) {
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    for (const auto& loop : view.boundary_loops())
      for (Halfedge_index h : loop)
        length[h] = (p.uv[view.wedge_at_source(h)] - p.uv[view.wedge_at_target(h)]).norm();
  }
  return length;
}

inline double worst_seam_mismatch(const Surface_mesh& mesh, Seam_edge_map seams,
                                  const std::vector<double>& length) {
  double worst = 0;
  for (const auto& segment : extract_seam_segments(mesh, seams)) {
    double a = 0, b = 0;
    for (Halfedge_index h : segment.halfedges) {
      a += length[h];
      b += length[mesh.opposite(h)];
    }
    if (std::isnan(a) || std::isnan(b) || !(a + b > 0)) continue;
    worst = std::max(worst, std::abs(a - b) / ((a + b) / 2));
  }
  return worst;
}

// One piece's layout `uv` with every side of every seam segment pulled to its 3D length (the
// work equalize_seam_lengths() does on each piece): the attempt, measured by the test, and
// whether ARAP gave a layout at all. Pulling the runs all the way to run_tolerance can take a
// face just past h where an iterate on the way had every run within half the allowed mismatch
// and every face within h: the one of those with the smallest run error is returned instead
// when the end fails (bear: 11 pieces were split for want of it, none are with it). Stiff
// springs may leave no such iterate; then a blend of the given and the pulled layouts is tried
// (Final_flattening_options::blend_steps).
inline Developability_result equalised_layout(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                              const Final_flattening_options& options, bool& flattened) {
  const Patch_geometry g(view);
  const std::vector<Run_target> runs = boundary_run_targets(view);
  auto run_error = [&runs](const std::vector<Eigen::Vector2d>& layout) { return worst_run_error(runs, layout); };
  Arap_options arap;
  arap.iterations = options.interior_iterations;
  arap.tolerance = 1e-9;
  arap.reweight_rounds = options.arap_reweight_rounds;
  arap.reweight_above = options.test.threshold;
  std::vector<Eigen::Vector2d> fallback;
  double fallback_error = std::min(run_error(uv), options.max_mismatch / 2);
  const Flattening_monitor runs_reached = [&](const std::vector<Eigen::Vector2d>& layout, std::size_t iteration) {
    const double error = run_error(layout);
    if (iteration > 0 && error < fallback_error) {
      const Layout_area_change change = layout_area_change(view, g, options.test, layout);
      if (!change.flipped && change.worst <= options.test.threshold) {
        fallback = layout;
        fallback_error = error;
        if (error <= options.accept_run_error) return true;
      }
    }
    return iteration > 0 && options.run_tolerance > 0 && error <= options.run_tolerance;
  };
  Flattening flat = flatten_arap(view, g, uv, arap, runs_reached, {}, options.length_weight, runs);
  flattened = flat.ok;
  Developability_result check;
  if (flat.ok) {
    check.uv = std::move(flat.uv);
    measure_flattening(view, g, options.test, check);
  }
  const bool done = flat.ok && check.passes && run_error(check.uv) <= run_error(uv);
  if (!done && !fallback.empty()) {
    Developability_result second;
    second.uv = std::move(fallback);
    measure_flattening(view, g, options.test, second);
    if (second.passes) check = std::move(second);
  }
  if (!done && !check.passes && flat.ok && options.blend_steps > 0) {
    // The springs pull the runs far past the allowed mismatch and a face past h, where the
    // way there had both within their limits: the blend of the two layouts nearest to the
    // layout given whose runs are within 0.4 × max_mismatch (so that two sides so far off
    // still agree, with room), if it passes.
    const std::vector<Eigen::Vector2d>& pulled = check.uv;
    std::vector<Eigen::Vector2d> blend(uv.size());
    for (std::size_t step = 1; step <= options.blend_steps; ++step) {
      const double t = static_cast<double>(step) / static_cast<double>(options.blend_steps + 1);
      for (std::size_t w = 0; w < uv.size(); ++w) blend[w] = (1 - t) * uv[w] + t * pulled[w];
      if (run_error(blend) > 0.4 * options.max_mismatch) continue;  // both sides so: they agree
      Developability_result third;
      third.uv = blend;
      measure_flattening(view, g, options.test, third);
      if (third.passes) return third;
      break;  // further on, the faces only move further from the given layout
    }
  }
  return check;
}
}  // namespace internal

/// Equalises the two sides of every seam across `pieces` (a passing flattening each, from
/// remove_seams() or generate_local_seams()), in place. `seams` must be the seams that cut
/// the mesh into exactly those pieces.
/// `failed`, when given, receives per piece the area change of every face in its failed
/// attempt (empty for a piece that was equalised), for split_patch().
inline Final_flattening_result equalize_seam_lengths(const Surface_mesh& mesh, Seam_edge_map seams,
                                                     Seam_vertex_map seam_vertices,
                                                     std::vector<Flattened_patch>& pieces,
                                                     const Final_flattening_options& options = {},
                                                     std::vector<Developability_result>* failed = nullptr) {
  if (failed) failed->assign(pieces.size(), Developability_result());
  Final_flattening_result result;
  const std::vector<double> before = internal::boundary_lengths(mesh, seams, seam_vertices, pieces);
  result.worst_mismatch_before = internal::worst_seam_mismatch(mesh, seams, before);
  // Each piece on its own: the pieces only read the seams, and each writes its own slot.
  enum class Outcome : char { equalised, kept };
  std::vector<Outcome> outcome(pieces.size(), Outcome::kept);
  // The largest pieces first, so that no thread starts one when the others are done.
  std::vector<std::size_t> order(pieces.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return pieces[a].faces.size() > pieces[b].faces.size(); });
  internal::parallel_for_index(pieces.size(), options.threads, [&](std::size_t i) {
    const std::size_t k = order[i];
    Flattened_patch& p = pieces[k];
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    // Every side of every seam segment at its 3D length.
    const std::vector<Run_target> runs = boundary_run_targets(view);
    auto run_error = [&runs](const std::vector<Eigen::Vector2d>& uv) { return worst_run_error(runs, uv); };
    bool flattened = false;
    Developability_result check = internal::equalised_layout(view, p.uv, options, flattened);
    if (check.passes && !check.uv.empty() && run_error(check.uv) <= run_error(p.uv)) {
      p.uv = std::move(check.uv);
      p.delta = check.delta;
      outcome[k] = Outcome::equalised;
      return;
    }
    // The layout it has may already be close enough; otherwise the failed attempt is kept
    // for split_patch().
    if (run_error(p.uv) <= options.max_mismatch / 2 || !failed) return;
    if (!flattened) {  // no field from the attempt: use the piece's own
      check = Developability_result();
      check.uv = p.uv;
      measure_flattening(view, Patch_geometry(view), options.test, check);
    }
    (*failed)[k] = std::move(check);
  });
  for (Outcome o : outcome) ++(o == Outcome::equalised ? result.equalised_pieces : result.kept_pieces);
  const std::vector<double> after = internal::boundary_lengths(mesh, seams, seam_vertices, pieces);
  result.worst_mismatch_after = internal::worst_seam_mismatch(mesh, seams, after);
  for (const Flattened_patch& p : pieces) result.worst_delta = std::max(result.worst_delta, p.delta);
  return result;
}

namespace internal {

// Relative mismatch of every seam segment's two sides, with the pieces on them.
struct Segment_mismatch {
  double mismatch;
  int piece_a, piece_b;
};

inline std::vector<Segment_mismatch> segment_mismatches(const Surface_mesh& mesh, Seam_edge_map seams,
                                                        Seam_vertex_map seam_vertices,
                                                        const std::vector<Flattened_patch>& pieces) {
  const std::vector<double> length = boundary_lengths(mesh, seams, seam_vertices, pieces);
  std::vector<int> piece_of(mesh.number_of_faces(), -1);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces) piece_of[f] = static_cast<int>(k);
  std::vector<Segment_mismatch> out;
  for (const auto& segment : extract_seam_segments(mesh, seams)) {
    double a = 0, b = 0;
    for (Halfedge_index h : segment.halfedges) {
      a += length[h];
      b += length[mesh.opposite(h)];
    }
    const Halfedge_index h0 = segment.halfedges.front();
    if (std::isnan(a) || std::isnan(b) || !(a + b > 0)) continue;
    out.push_back({std::abs(a - b) / ((a + b) / 2), piece_of[mesh.face(h0)],
                   piece_of[mesh.face(mesh.opposite(h0))]});
  }
  return out;
}

}  // namespace internal

/// Stage 10 as a whole: equalize_seam_lengths(), and where a piece cannot follow its partners
/// (equalising would take it past h, flip a face or cross its outline) and a seam stays longer
/// on one side than `max_mismatch`, that piece is split (split_patch(): along an isoline of the
/// area change its equalised attempt had, else a chord) and its parts are tested and split
/// further like local seams; then again, up to `max_split_rounds` times. Smaller pieces follow
/// more easily; a piece that is a single triangle cannot change its lengths at all, so the
/// loop may end with a mismatch, which the result reports. `seams` and `seam_vertices` gain
/// the cuts.
template <class Tester, class EdgeWeightMap>
Final_flattening_result finalize_pieces(const Surface_mesh& mesh, Seam_edge_map seams,
                                        Seam_vertex_map seam_vertices, EdgeWeightMap weights,
                                        std::vector<Flattened_patch>& pieces, const Tester& tester,
                                        const Final_flattening_options& options = {}) {
  Final_flattening_result total;
  Local_seam_options local = options.local;
  local.test = options.test;
  for (std::size_t round = 0;; ++round) {
    std::vector<Developability_result> failed;
    const Final_flattening_result r = equalize_seam_lengths(mesh, seams, seam_vertices, pieces, options, &failed);
    if (round == 0) total.worst_mismatch_before = r.worst_mismatch_before;
    total.equalised_pieces = r.equalised_pieces;
    total.kept_pieces = r.kept_pieces;
    total.worst_mismatch_after = r.worst_mismatch_after;
    total.worst_delta = r.worst_delta;
    if (r.worst_mismatch_after <= options.max_mismatch || round >= options.max_split_rounds) break;
    // The pieces that could not take their seams' lengths.
    std::vector<char> split(pieces.size(), 0);
    for (std::size_t p = 0; p < pieces.size(); ++p)
      split[p] = !failed[p].face_area_change.empty() && pieces[p].faces.size() > 1;
    // Before one is split, the tester lays it out afresh on the seams as they are now (from
    // its layout, then from the tester's own start): the seams it passed with may since have
    // been cut by its neighbours' junctions, and a layout made for the runs it has now may
    // pass where the one made for the old runs cannot follow.
    std::vector<char> relaid(pieces.size(), 0);
    internal::parallel_for_index(pieces.size(), options.threads, [&](std::size_t p) {
      if (!split[p]) return;
      const Patch_view view(mesh, seams, seam_vertices, pieces[p].faces);
      const std::vector<Run_target> runs = boundary_run_targets(view);
      auto follows = [&](const Developability_result& r) {
        return r.passes && worst_run_error(runs, r.uv) <= options.max_mismatch / 2;
      };
      Developability_result r;
      if constexpr (supports_warm_start<Tester>::value) r = tester(view, options.test, pieces[p].uv);
      if (!follows(r)) r = tester(view, options.test);
      if (!follows(r)) return;
      pieces[p].uv = std::move(r.uv);
      pieces[p].delta = r.delta;
      split[p] = 0;
      relaid[p] = 1;
    });
    const std::size_t relaid_now = static_cast<std::size_t>(std::count(relaid.begin(), relaid.end(), 1));
    total.relaid_pieces += relaid_now;
    // Nothing to split (only single triangles failed): the pieces stay as they are. (Found by
    // fuzzing: this used to leave them moved from, empty.) Pieces laid out afresh are
    // equalised again first.
    if (std::none_of(split.begin(), split.end(), [](char c) { return c != 0; })) {
      if (relaid_now > 0) continue;
      break;
    }
    std::deque<std::vector<Face_index>> parts;
    std::vector<Flattened_patch> kept;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (!split[k]) {
        kept.push_back(std::move(pieces[k]));
        continue;
      }
      const Patch_view view(mesh, seams, seam_vertices, pieces[k].faces);
      const auto [cut, kind] = split_patch(view, failed[k], weights, local);
      (void)kind;
      for (Edge_index e : cut) set_seam(mesh, seams, seam_vertices, e, true);
      std::vector<char> all(view.number_of_faces(), 1);
      const Patch_view cut_view(mesh, seams, seam_vertices, pieces[k].faces);
      for (const auto& part : internal::components_within(cut_view, all)) {
        std::vector<Face_index> faces;
        for (int f : part) faces.push_back(pieces[k].faces[f]);
        std::sort(faces.begin(), faces.end());
        parts.push_back(std::move(faces));
      }
      ++total.split_pieces;
    }
    ++total.split_rounds;
    Local_seam_result developed;
    develop_patches(mesh, seams, seam_vertices, weights, tester, local, std::move(parts), developed);
    for (Flattened_patch& p : developed.patches) kept.push_back(std::move(p));
    pieces = std::move(kept);
    sort_pieces(pieces);
  }
  return total;
}

namespace internal {

// Per piece, whether it is one of `marked` or shares a vertex with one.
inline std::vector<char> pieces_meeting(const Surface_mesh& mesh, const std::vector<Flattened_patch>& pieces,
                                        const std::vector<char>& marked) {
  std::vector<char> on_marked(mesh.num_vertices(), 0), meets(pieces.size(), 0);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (marked[k])
      for (Face_index f : pieces[k].faces)
        for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) on_marked[v.idx()] = 1;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces)
      for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) meets[k] = meets[k] || on_marked[v.idx()];
  return meets;
}

// What the final stage's scraps and reshapes are held to, as seam removal's.
inline Seam_removal_options final_removal_options(const Final_flattening_options& options) {
  Seam_removal_options removal;
  removal.test = options.test;
  removal.small_piece_faces = options.small_piece_faces;
  removal.min_piece_width = options.min_piece_width;
  removal.scrap_darts = options.scrap_darts;
  removal.scrap_darts_across_runs = options.scrap_darts_across_runs;
  removal.dissolve_scraps = options.dissolve_scraps;
  removal.close_crossing_darts = options.close_crossing_darts;
  removal.reshape_rounds = options.reshape_rounds;
  removal.threads = options.threads;
  return removal;
}

// The pieces and the seams as a stage found them, to go back to (scraps cut anew and reshaped
// pairs add seams too).
struct Saved_pieces {
  std::vector<Flattened_patch> pieces;
  std::vector<char> was_seam;
  Saved_pieces(const Surface_mesh& mesh, Seam_edge_map seams, const std::vector<Flattened_patch>& now)
      : pieces(now), was_seam(mesh.number_of_edges(), 0) {
    for (Edge_index e : mesh.edges()) was_seam[e.idx()] = seams[e];
  }
  void restore(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
               std::vector<Flattened_patch>& now) const {
    now = pieces;
    for (Edge_index e : mesh.edges())
      if (const bool was = was_seam[e.idx()] != 0; seams[e] != was) set_seam(mesh, seams, seam_vertices, e, was);
  }
};

// Whether a piece laid out as `uv` can follow its seams: every side of them within half the
// allowed mismatch of its 3D length, as it is or once equalised (the test still passing).
inline bool follows_its_seams(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                              const Final_flattening_options& options) {
  const double side_limit = options.max_mismatch / 2;
  const std::vector<Run_target> runs = boundary_run_targets(view);
  if (worst_run_error(runs, uv) <= side_limit) return true;
  Final_flattening_options equalising = options;
  equalising.accept_run_error = side_limit;
  bool flattened = false;
  const Developability_result r = equalised_layout(view, uv, equalising, flattened);
  return r.passes && worst_run_error(runs, r.uv) <= side_limit;
}

}  // namespace internal

/// Splitting pieces that cannot follow their seams leaves some tiny ones, which nobody wants
/// to cut from fabric. Each is merged into the neighbour with which it passes the test (hard
/// seams stay), or else cut anew with one (Seam_removal_options::recut_scraps), and the pieces
/// are equalised again. Where a seam then disagrees by more than `max_mismatch` (one between
/// pieces the absorptions left as they were, faces and runs, does not count: it disagreed
/// before them), the scraps
/// inside the pieces that could not follow their seams are left as they were and the rest are
/// absorbed again, up to `max_absorption_rounds` times; after that, everything is left as it
/// was. A test asked again in a later round is answered from memory (the tester's answer
/// depends on the question alone, docs/concepts.md). Returns the pieces merged or cut anew.
template <class Tester, class EdgeWeightMap, class HardSeamMap>
std::size_t absorb_small_final_pieces(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                      HardSeamMap hard, EdgeWeightMap weights, std::vector<Flattened_patch>& pieces,
                                      const Tester& tester, const Final_flattening_options& options,
                                      Final_flattening_result& result) {
  double total_area = 0;
  for (const Flattened_patch& p : pieces) total_area += p.area;
  const Seam_removal_options removal = internal::final_removal_options(options);
  auto is_scrap = [&](const Flattened_patch& p) {
    return p.faces.size() < options.small_piece_faces || p.area < removal.small_piece_area * total_area;
  };
  bool any_small = options.min_piece_width > 0;  // known only once measured
  for (const Flattened_patch& p : pieces) any_small = any_small || is_scrap(p);
  if (!any_small) return 0;
  const internal::Saved_pieces saved(mesh, seams, pieces);
  const std::vector<Flattened_patch>& before = saved.pieces;
  std::vector<int> piece_before(mesh.number_of_faces(), -1);
  for (std::size_t k = 0; k < before.size(); ++k)
    for (Face_index f : before[k].faces) piece_before[f] = static_cast<int>(k);
  auto restore = [&] { saved.restore(mesh, seams, seam_vertices, pieces); };
  // A merge is taken only where equalising could pull the union's seam sides within half the
  // allowed mismatch, as the pieces' own were; else the next best neighbour is tried. A union
  // that passes the test but cannot follow its seams fails the whole round, and the next round
  // leaves its scraps alone and tests every merge again: triceratops at 30 cm now keeps 17
  // absorptions in one round where it kept 16 in two.
  const auto follows = [&](const Patch_view& view, const Flattened_patch& piece) {
    return internal::follows_its_seams(view, piece.uv, options);
  };
  std::vector<int> left_alone;  // pieces of `before` whose absorption the seams cannot follow
  std::size_t newly_left = 0;    // where the pieces the last round left alone begin in it
  // Each round starts again from the same pieces and asks most of the last round's tests
  // again: they are answered from memory (armadillo at 30 cm: 5220 of 7849 tests before the
  // seam curves, 2895 of 5365 after; 60 MB).
  const internal::Memoized_tester<Tester> memo(tester);
  for (std::size_t round = 0; round < options.max_absorption_rounds; ++round) {
    if (round > 0) restore();
    Removal_state<internal::Memoized_tester<Tester>> state(mesh, seams, seam_vertices, hard, weights, pieces, memo, removal);
    // Left alone, a piece that is neither scrap nor narrow changes nothing (it may still take
    // a scrap in): where the last round left only such pieces, this one would repeat it
    // (triceratops, symmetric: the third round of three, 0.4 s of the tool's 3.9 s).
    if (round > 0 && std::none_of(left_alone.begin() + static_cast<std::ptrdiff_t>(newly_left), left_alone.end(),
                                  [&](int b) { return internal::is_scrap_or_narrow(state, b, removal); }))
      break;
    result.absorption_rounds = round + 1;
    result.scraps_left_alone = left_alone.size();
    Seam_removal_result merged;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, removal, merged, left_alone, follows);
    pieces = state.take_pieces();
    sort_pieces(pieces);
    result.scraps_left = merged.scraps_left;
    const std::size_t changed = merged.absorbed_small + merged.recut_small + merged.darted_small + merged.dissolved_small;
    if (changed == 0) break;
    const Final_flattening_result again = equalize_seam_lengths(mesh, seams, seam_vertices, pieces, options);
    std::vector<char> made_by_absorption(pieces.size(), 0);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const std::vector<Face_index>& faces = pieces[k].faces;
      const int b = piece_before[faces.front()];
      made_by_absorption[k] = faces.size() != before[b].faces.size() ||
                              std::any_of(faces.begin(), faces.end(), [&](Face_index f) { return piece_before[f] != b; });
    }
    // A seam that still disagrees between two pieces the round left as they were, faces and
    // runs (neither made by an absorption nor meeting one at a vertex), disagreed before it:
    // equalising gives them the same lengths with or without the round. Before the seam
    // curves some pieces cannot follow their seams yet; the final flattening splits those,
    // whether the scraps elsewhere were absorbed or not.
    const auto disagreements_predate_round = [&] {
      const std::vector<char> touched = internal::pieces_meeting(mesh, pieces, made_by_absorption);
      for (const internal::Segment_mismatch& s : internal::segment_mismatches(mesh, seams, seam_vertices, pieces))
        if (s.mismatch > options.max_mismatch && (s.piece_a < 0 || s.piece_b < 0 || touched[s.piece_a] || touched[s.piece_b]))
          return false;
      return true;
    };
    if (again.worst_mismatch_after <= options.max_mismatch || disagreements_predate_round()) {
      result.worst_mismatch_after = again.worst_mismatch_after;
      result.worst_delta = again.worst_delta;
      result.absorbed_small = merged.absorbed_small;
      result.recut_small = merged.recut_small;
      result.darted_small = merged.darted_small;
      result.dissolved_small = merged.dissolved_small;
      result.closed_dart_unions = merged.closed_dart_unions;
      return changed;
    }
    // The pieces that could not follow their seams (equalising is piece by piece, each side
    // of a seam to its 3D length): the scraps of `before` in them stay as they were next time.
    // Where none of those pieces is one absorption made, the seams that now disagree lie
    // between an absorbed scrap and a neighbour that cannot follow, their sides off their 3D
    // lengths alike until the scrap's were pulled to them: the scraps absorbed on either side
    // of those seams stay as they were instead.
    const std::size_t left_before = left_alone.size();
    newly_left = left_before;
    // Every piece of `before` in `piece`, the one it grew from too: narrow pieces are absorbed
    // as well as scraps, and one left out of this was absorbed again, the round failed the same
    // way and every absorption was undone (triceratops in the tool's millimetres: all 24, 56
    // pieces for 32). A piece left alone may still take a scrap in; that scrap is left alone
    // next time if the union cannot follow.
    auto leave_scraps_of = [&](const Flattened_patch& piece) {
      for (Face_index f : piece.faces) {
        const int b = piece_before[f];
        if (std::find(left_alone.begin(), left_alone.end(), b) == left_alone.end()) left_alone.push_back(b);
      }
    };
    bool absorbed_piece_left = false;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Patch_view view(mesh, seams, seam_vertices, pieces[k].faces);
      if (worst_run_error(boundary_run_targets(view), pieces[k].uv) <= options.max_mismatch / 2) continue;
      leave_scraps_of(pieces[k]);
      absorbed_piece_left = absorbed_piece_left || made_by_absorption[k];
    }
    if (!absorbed_piece_left)
      for (const internal::Segment_mismatch& s : internal::segment_mismatches(mesh, seams, seam_vertices, pieces))
        if (s.mismatch > options.max_mismatch)
          for (int k : {s.piece_a, s.piece_b})
            if (k >= 0 && made_by_absorption[k]) leave_scraps_of(pieces[k]);
    if (left_alone.size() == left_before) break;  // nothing to leave out: give up
  }
  restore();
  // Every scrap is back; those the last pass had absorbed could not follow their seams.
  std::set<Face_index> listed;
  for (const Scrap_left& left : result.scraps_left) listed.insert(left.faces.begin(), left.faces.end());
  for (const Flattened_patch& p : pieces)
    if (is_scrap(p) && std::none_of(p.faces.begin(), p.faces.end(), [&](Face_index f) { return listed.count(f); })) {
      Scrap_left left;
      left.faces = p.faces;
      left.obstacle = Scrap_obstacle::seam_lengths;
      result.scraps_left.push_back(left);
    }
  return 0;
}

/// The scraps' unions ignore shape (a scrap left on the sheet is worse): a union may wrap an
/// arm round a neighbour or close round one. Once they are absorbed, neighbours are divided
/// anew along a straight chord between corners of their outline where that leaves better
/// shapes (internal::reshape_neighbour_pairs(), as seam removal does before its scraps; the
/// piece count stays) and both parts can follow their seams, and the pieces are equalised
/// again. Where a seam then disagrees by more than `max_mismatch`, every reshape is given
/// back. Returns the pairs reshaped.
template <class Tester, class EdgeWeightMap, class HardSeamMap>
std::size_t reshape_final_pieces(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                 HardSeamMap hard, EdgeWeightMap weights, std::vector<Flattened_patch>& pieces,
                                 const Tester& tester, const Final_flattening_options& options,
                                 Final_flattening_result& result) {
  if (options.reshape_rounds == 0 || pieces.size() < 2) return 0;
  const Seam_removal_options removal = internal::final_removal_options(options);
  const internal::Saved_pieces saved(mesh, seams, pieces);
  Seam_removal_result reshaped;
  {
    Removal_state<Tester> state(mesh, seams, seam_vertices, hard, weights, pieces, tester, removal);
    const auto keeps = [&](const Recut_evaluation& division) {
      const internal::Seam_edge_overlay<Seam_edge_map> divided{seams, &division.removed, &division.cut};
      const internal::Seam_vertices_of<decltype(divided)> divided_vertices{&mesh, divided};
      return std::all_of(division.parts.begin(), division.parts.end(), [&](const Flattened_patch& part) {
        return internal::follows_its_seams(Patch_view(mesh, divided, divided_vertices, part.faces), part.uv, options);
      });
    };
    internal::reshape_neighbour_pairs(state, Mean_unnaturalness{}, removal, reshaped, keeps);
    if (reshaped.reshaped_pairs == 0) return 0;
    pieces = state.take_pieces();
  }
  sort_pieces(pieces);
  const Final_flattening_result again = equalize_seam_lengths(mesh, seams, seam_vertices, pieces, options);
  if (again.worst_mismatch_after <= options.max_mismatch) {
    result.worst_mismatch_after = again.worst_mismatch_after;
    result.worst_delta = again.worst_delta;
    result.reshaped_pairs = reshaped.reshaped_pairs;
    return reshaped.reshaped_pairs;
  }
  saved.restore(mesh, seams, seam_vertices, pieces);
  result.reshapes_given_back = reshaped.reshaped_pairs;
  return 0;
}

/// The last step of finalize_flattening(): the teeth the outlines still have once the scraps
/// are absorbed and the neighbours reshaped (the teeth stage after the straightening moves
/// only those whose pieces pass as they are, or relaxed until their seam sides are at length;
/// and the seam curves, the scraps' unions and the reshapes draw new outlines), moved across as
/// move_outline_teeth() does, fans too, each piece relaxed on until it passes
/// (Final_flattening_options::teeth_reweight_rounds), where the piece losing them does not
/// become a scrap (small_piece_faces, Seam_removal_options::small_piece_area). Each side of
/// each seam stays within Outline_teeth_options::max_run_error of its 3D length (or of what it
/// had); where two sides still disagree by more than max_mismatch, every move is given back.
/// Returns the teeth moved.
template <class HardSeamMap>
std::size_t move_final_outline_teeth(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                     HardSeamMap hard, std::vector<Flattened_patch>& pieces,
                                     const Final_flattening_options& options, Final_flattening_result& result) {
  if (options.teeth_reweight_rounds == 0 || pieces.size() < 2) return 0;
  const internal::Saved_pieces saved(mesh, seams, pieces);
  Outline_teeth_options teeth;
  teeth.test = options.test;
  teeth.relax_iterations = options.teeth_relax_iterations;
  teeth.reweight_rounds = options.teeth_reweight_rounds;
  // From further than 8h, a relaxation hardly ever passes (cow and dino: 4 of 55 tries, a
  // fifth of this step's time).
  teeth.relax_from = 8;
  teeth.max_fan_faces = options.teeth_fan_faces;
  teeth.max_fan_angle = options.teeth_fan_angle;
  double total_area = 0;
  for (const Flattened_patch& p : pieces) total_area += p.area;
  teeth.keep_faces = options.small_piece_faces;
  teeth.keep_area = internal::final_removal_options(options).small_piece_area * total_area;

  const Outline_teeth_result moved = move_outline_teeth(mesh, seams, seam_vertices, hard, pieces, teeth);
  result.teeth = moved.teeth;
  if (moved.moved == 0) return 0;
  const double worst =
      internal::worst_seam_mismatch(mesh, seams, internal::boundary_lengths(mesh, seams, seam_vertices, pieces));
  if (worst > options.max_mismatch) {
    saved.restore(mesh, seams, seam_vertices, pieces);
    result.teeth_given_back = moved.moved;
    return 0;
  }
  result.worst_mismatch_after = worst;
  result.worst_delta = 0;
  for (const Flattened_patch& p : pieces) result.worst_delta = std::max(result.worst_delta, p.delta);
  result.moved_teeth = moved.moved;
  return moved.moved;
}

/// What the pieces a user will cut must be, checked on the final layouts: no flipped face, no
/// piece whose outline crosses itself, both sides of every seam of one length; and what they
/// look like: every piece's shape (piece_shape.h, the narrowest neck or strip included, in the
/// layouts' units).
struct Pattern_check {
  std::size_t flipped_faces = 0;
  std::size_t self_overlapping_pieces = 0;
  double worst_seam_mismatch = 0;  ///< max over seam segments of |L₁ − L₂| / mean
  double worst_delta = 0;
  std::vector<Piece_shape> shapes;  ///< one per piece
  Piece_shape_summary shape;        ///< weighted by the pieces' 3D areas

  /// The first of the pipeline's promises the layouts break, in words (no flipped face, no
  /// piece whose outline crosses itself, both sides of every seam within `max_mismatch`
  /// relative, Final_flattening_options::max_mismatch); empty when they keep them all.
  std::string broken_promise(double max_mismatch = Final_flattening_options().max_mismatch) const {
    if (flipped_faces > 0) return std::to_string(flipped_faces) + (flipped_faces == 1 ? " flipped face" : " flipped faces");
    if (self_overlapping_pieces > 0)
      return std::to_string(self_overlapping_pieces) +
             (self_overlapping_pieces == 1 ? " piece whose outline crosses itself" : " pieces whose outlines cross themselves");
    if (!(worst_seam_mismatch <= max_mismatch)) {
      char text[120];
      std::snprintf(text, sizeof text, "the two sides of a seam differ by %.2f %% (at most %.2f %%)",
                    100 * worst_seam_mismatch, 100 * max_mismatch);
      return text;
    }
    return {};
  }
  bool passed(double max_mismatch = Final_flattening_options().max_mismatch) const {
    return broken_promise(max_mismatch).empty();
  }
};

inline Pattern_check check_patterns(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                    const std::vector<Flattened_patch>& pieces) {
  Pattern_check check;
  std::vector<double> areas;
  for (const Flattened_patch& p : pieces) {
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    check.shapes.push_back(measure_piece_shape(view, p.uv, std::numeric_limits<double>::infinity(), true));
    areas.push_back(p.area);
    for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
      const auto& w = view.wedges(f);
      const Eigen::Vector2d a = p.uv[w[1]] - p.uv[w[0]], b = p.uv[w[2]] - p.uv[w[0]];
      check.flipped_faces += !(a.x() * b.y() - a.y() * b.x() > 0);
    }
    check.self_overlapping_pieces += count_boundary_overlaps(view, p.uv) > 0;
    check.worst_delta = std::max(check.worst_delta, p.delta);
  }
  const std::vector<double> length = internal::boundary_lengths(mesh, seams, seam_vertices, pieces);
  check.worst_seam_mismatch = internal::worst_seam_mismatch(mesh, seams, length);
  check.shape = summarize_piece_shapes(check.shapes, areas);
  return check;
}

}  // namespace plushseg
