// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/final_flattening.h>
#include <plushseg/internal/layout_reuse.h>
#include <plushseg/outline_teeth.h>
#include <plushseg/piece_splitting.h>
#include <plushseg/pipeline.h>
#include <plushseg/seam_removal.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>

using namespace plushseg;

namespace {

struct Pipeline_run {
  Prepared_mesh prepared;
  Structural_seams structural;
  Seam_removal_result removal;
  std::size_t local_pieces = 0;
  std::size_t local_tests = 0;
};

// The paper's method: local seams along isolines without darts, removal that weighs no shape.
void as_in_the_paper(Developable_patch_options& patches, Seam_removal_pipeline_options& removal) {
  patches.local.split = Split_method::isoline;
  patches.local.max_darts = 0;
  patches.merge_slivers = false;
  removal.removal.shape_budget = std::numeric_limits<double>::infinity();
  removal.shape.min_solidity = 0;
  removal.shape.max_outline_ratio = std::numeric_limits<double>::infinity();
  removal.removal.reshape_rounds = 0;
}

Pipeline_run run_pipeline(Prepared_mesh prepared, Strategy_kind strategy = Strategy_kind::compact,
                          std::size_t threads = 0, Structural_seam_options structural = {}, bool paper = false,
                          Peel_direction peel = Peel_direction::across, bool remove_after_reshape = false) {
  Pipeline_run r;
  r.prepared = std::move(prepared);
  structural.threads = threads;
  Structural_seams s = generate_structural_seams(r.prepared, structural);
  Developable_patch_options patch_options;
  patch_options.local.threads = threads;
  patch_options.local.peel = peel;
  Seam_removal_pipeline_options options;
  if (paper) as_in_the_paper(patch_options, options);
  Local_seam_result local = generate_developable_patches(r.prepared, s, patch_options);
  r.local_pieces = local.patches.size();
  r.local_tests = local.tests;
  options.strategy = strategy;
  options.removal.threads = threads;
  options.removal.remove_after_reshape = remove_after_reshape;
  r.removal = remove_unneeded_seams(r.prepared, s, std::move(local), patch_options, options);
  r.structural = std::move(s);
  return r;
}

// Every piece: a disc of the final seams, its stored flattening within h, unflipped, and with
// an outline that does not cross itself; together the pieces cover every face once.
void expect_valid_pieces(const Pipeline_run& r, double h = 0.05) {
  const Surface_mesh& mesh = r.prepared.mesh;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = mesh.property_map<Vertex_index, bool>("v:seam").first;
  std::vector<int> covered(mesh.number_of_faces(), 0);
  for (const Flattened_patch& p : r.removal.pieces) {
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    ASSERT_TRUE(view.is_disc());
    ASSERT_EQ(view.number_of_wedges(), p.uv.size());
    for (std::size_t f = 0; f < view.number_of_faces(); ++f) EXPECT_EQ(view.wedges(f), p.corner_wedges[f]);
    Developability_result measured;
    measured.uv = p.uv;
    measure_flattening(view, Patch_geometry(view), {h}, measured);
    EXPECT_TRUE(measured.passes) << "delta " << measured.delta << " flipped " << measured.flipped_faces
                                 << " overlaps " << measured.boundary_overlaps;
    for (Face_index f : p.faces) ++covered[f];
  }
  for (int c : covered) EXPECT_EQ(c, 1);
  std::vector<std::size_t> patch(mesh.number_of_faces());
  EXPECT_EQ(label_patches(mesh, seams, CGAL::make_property_map(patch)), r.removal.pieces.size());
}

// The pieces as sets of input face indices, to compare runs on differently numbered input.
std::set<std::vector<std::size_t>> pieces_by_input_face(const Pipeline_run& r,
                                                        const std::vector<std::size_t>& input_of = {}) {
  const auto input = input_face_index_map(r.prepared.mesh);
  std::set<std::vector<std::size_t>> out;
  for (const Flattened_patch& p : r.removal.pieces) {
    std::vector<std::size_t> faces;
    for (Face_index f : p.faces) faces.push_back(input_of.empty() ? input[f] : input_of[input[f]]);
    std::sort(faces.begin(), faces.end());
    out.insert(faces);
  }
  return out;
}

}  // namespace

static_assert(is_segment_importance_v<Mean_unnaturalness>);
static_assert(is_segment_importance_v<Total_unnaturalness>);
static_assert(!is_segment_importance_v<int>);

TEST(SeamRemoval, ACapsuleAndARoundedCubeEndWithAFewPieces) {
  for (int shape = 0; shape < 2; ++shape) {
    const Surface_mesh mesh = shape == 0 ? test::capsule(0.15, 0.45, 32, 24, 10)
                                         : test::rounded_cube(0.5, 0.25, 12);
    SCOPED_TRACE(shape == 0 ? "capsule" : "rounded cube");
    // As in the paper: over-segmented by isolines, then pruned.
    const Pipeline_run greedy = run_pipeline(prepare_mesh(test::soup_of(mesh)), Strategy_kind::greedy, 0, {}, true);
    const Pipeline_run smallest = run_pipeline(prepare_mesh(test::soup_of(mesh)), Strategy_kind::smallest, 0, {}, true);
    expect_valid_pieces(greedy);
    expect_valid_pieces(smallest);
    EXPECT_GT(greedy.local_pieces, 10u);
    EXPECT_GE(smallest.removal.pieces.size(), 2u);
    EXPECT_LE(smallest.removal.pieces.size(), shape == 0 ? 6u : 10u);
    EXPECT_LE(greedy.removal.pieces.size(), shape == 0 ? 8u : 12u);
    EXPECT_LT(smallest.removal.segments_after, smallest.removal.segments_before);
    // The defaults: straight peeled cuts and darts need few pieces before any removal.
    const Pipeline_run compact = run_pipeline(prepare_mesh(test::soup_of(mesh)));
    expect_valid_pieces(compact);
    EXPECT_LE(compact.local_pieces, greedy.local_pieces);
    // Cuts across the layout's major axis take the capsule's caps apart (13 to 17 pieces seen).
    EXPECT_LE(compact.removal.pieces.size(), shape == 0 ? 18u : 12u);
    // Cut along it, the capsule's band is cut into gores: eight alike, as a pattern maker
    // would cut a sausage.
    const Pipeline_run gores = run_pipeline(prepare_mesh(test::soup_of(mesh)), Strategy_kind::compact, 0, {}, false,
                                            Peel_direction::along);
    expect_valid_pieces(gores);
    EXPECT_LE(gores.removal.pieces.size(), shape == 0 ? 8u : 12u);
    if (shape == 0)
      for (const Flattened_patch& p : gores.removal.pieces)
        EXPECT_NEAR(p.area, gores.removal.pieces.front().area, 0.02 * p.area);
  }
}

TEST(SeamRemoval, RemovalNeverBreaksTheTesterOnADataMesh) {
  const Pipeline_run r = run_pipeline(load_mesh(test::data_path("triceratops.off")));
  expect_valid_pieces(r);
  EXPECT_LT(r.removal.pieces.size(), r.local_pieces / 2);
  EXPECT_GT(r.removal.removed_segments, 0u);
  // Merges containing one that clearly failed are refused without a flattening.
  EXPECT_GT(r.removal.rejected_containing_failure, 0u);
  EXPECT_GT(r.removal.reshaped_pairs, 0u);
}

// With remove_after_reshape, the pieces redrawn merge further: no more pieces than without,
// every one still valid. (On elephant: since patches take up to six darts, triceratops' reshaped
// pieces merge no further.)
TEST(SeamRemoval, ReshapedPiecesMergeFurtherWhenAsked) {
  const Polygon_soup soup = read_polygon_soup_file(test::data_path("elephant.off"));
  const Pipeline_run once = run_pipeline(prepare_mesh(soup));
  const Pipeline_run again = run_pipeline(prepare_mesh(soup), Strategy_kind::compact, 0, {}, false,
                                          Peel_direction::across, true);
  expect_valid_pieces(again);
  EXPECT_GE(again.removal.reshaped_pairs, once.removal.reshaped_pairs);
  EXPECT_GT(again.removal.removed_segments, once.removal.removed_segments);
  EXPECT_LE(again.removal.pieces.size(), once.removal.pieces.size());
}

// A scrap that meets a neighbour along two runs of seam (wedged round the pieces between them)
// merges across one run only, the other left a slit; the final absorption tries those merges
// with darts too (Final_flattening_options::scrap_darts_across_runs). Whether a data mesh has
// such a scrap depends on the pieces removal leaves: cow had until the scraps' merges in
// removal were held to the shape floor (stop 53); the first of these models that has one
// shows it, and every one keeps its pieces valid either way.
TEST(FinalFlattening, ScrapDartsAreTriedAcrossOneOfSeveralRuns) {
  EXPECT_TRUE(Final_flattening_options().scrap_darts_across_runs);
  EXPECT_FALSE(Seam_removal_options().scrap_darts_across_runs);
  const Developable_patch_options options;
  bool shown = false;
  for (const char* name : {"cow.off", "triceratops.off", "dino.off", "elephant.off", "bear.off"}) {
    SCOPED_TRACE(name);
    const Polygon_soup soup = read_polygon_soup_file(test::data_path(name));
    Pipeline_run plain = run_pipeline(prepare_mesh(soup));
    Pipeline_run across = run_pipeline(prepare_mesh(soup));
    Final_flattening_options off;
    off.scrap_darts_across_runs = false;
    const Final_flattening_result a =
        finalize_flattening(plain.prepared, plain.structural, plain.removal.pieces, options, off);
    const Final_flattening_result b =
        finalize_flattening(across.prepared, across.structural, across.removal.pieces, options);
    EXPECT_LE(b.worst_delta, options.local.test.threshold);
    EXPECT_LE(b.worst_mismatch_after, Final_flattening_options().max_mismatch);
    expect_valid_pieces(across);
    shown = b.darted_small > a.darted_small && across.removal.pieces.size() < plain.removal.pieces.size();
    if (shown) break;
  }
  EXPECT_TRUE(shown);
}

// A mesh cut into pieces by a label per face (seams where the label changes, and `extra`),
// each piece laid out by ARAP.
struct Labelled_pieces {
  Surface_mesh mesh;
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  std::vector<int> label;  // per face
  std::vector<Flattened_patch> pieces;

  void cut(int count, const std::vector<Edge_index>& extra = {}) {
    seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
    seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
    for (Edge_index e : mesh.edges())
      if (!mesh.is_border(e) && side(e, 0) != side(e, 1)) set_seam(mesh, seams, seam_vertices, e, true);
    for (Edge_index e : extra) set_seam(mesh, seams, seam_vertices, e, true);
    for (int q = 0; q < count; ++q) {
      std::vector<Face_index> faces;
      for (Face_index f : mesh.faces())
        if (label[f] == q) faces.push_back(f);
      const Patch_view view(mesh, seams, seam_vertices, faces);
      Developability_result r = Arap_tester{}(view, {});
      EXPECT_TRUE(r.passes);
      pieces.push_back(make_flattened_patch(view, faces, std::move(r)));
    }
  }
  int side(Edge_index e, int k) const { return label[mesh.face(mesh.halfedge(e, k))]; }
  // The seam edges between pieces p and q, sorted.
  std::vector<Edge_index> shared(int p, int q) const {
    std::vector<Edge_index> out;
    for (Edge_index e : mesh.edges())
      if (seams[e] && std::minmax(side(e, 0), side(e, 1)) == std::minmax(p, q)) out.push_back(e);
    return out;
  }
  // Whether `p` is a disc of the current seams whose stored layout passes `test`.
  testing::AssertionResult laid_out_within(const Flattened_patch& p, const Developability_options& test) const {
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    if (!view.is_disc()) return testing::AssertionFailure() << "not a disc";
    if (view.number_of_wedges() != p.uv.size()) return testing::AssertionFailure() << "layout of another view";
    Developability_result measured;
    measured.uv = p.uv;
    measure_flattening(view, Patch_geometry(view), test, measured);
    if (!measured.passes) return testing::AssertionFailure() << "fails, delta " << measured.delta;
    return testing::AssertionSuccess();
  }
  double seam_length() const {
    double total = 0;
    for (Edge_index e : mesh.edges())
      if (seams[e])
        total += std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
    return total;
  }
};

// An n × n grid of the unit square, two triangles per cell, cut into pieces by a label per
// face (label_of(i, j, t): cell (i, j), t = 0 for the triangle below its diagonal, 1 above).
struct Grid_pieces : Labelled_pieces {
  Grid_pieces(int n, int count, const std::function<int(int, int, int)>& label_of) {
    std::vector<Vertex_index> v;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) v.push_back(mesh.add_vertex(Point_3(double(i) / n, double(j) / n, 0)));
    auto at = [&](int i, int j) { return v[j * (n + 1) + i]; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        label.push_back(label_of(i, j, 0));
        label.push_back(label_of(i, j, 1));
      }
    cut(count);
  }
};

// The grid cut along x = ½ and y = ½ into four quadrant pieces, 0 = (low x, low y), 1 = (high
// x, low y), 2 = (low x, high y), 3; every piece and every merge flattens exactly.
struct Quadrants : Grid_pieces {
  explicit Quadrants(int n)
      : Grid_pieces(n, 4, [n](int i, int j, int) { return (2 * i >= n) + 2 * (2 * j >= n); }) {}
};

// A tester that passes the pieces of at most `max_faces` faces, laid out by ARAP: on a flat
// grid, a stand-in for a curved surface where large pieces fail.
struct At_most_faces_tester {
  static constexpr const char* name = "at most";
  static constexpr double bound_factor = 2.0;
  std::size_t max_faces;
  Developability_result operator()(const Patch_view& view, const Developability_options& test) const {
    Developability_result r = Arap_tester{}(view, test);
    if (view.number_of_faces() > max_faces) r.passes = false;
    return r;
  }
};

TEST(SeamRemoval, AMergeContainingAClearFailureIsRefusedUntested) {
  Quadrants grid(8);
  const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  const Arap_tester tester;
  const Seam_removal_options options;  // h = 0.05, margin 2
  // Shape is not what this is about: any merged piece is as good as another.
  Removal_state<Arap_tester, Any_shape> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights,
                                              grid.pieces, tester, options);
  const std::vector<Edge_index> zero_one = grid.shared(0, 1);
  ASSERT_GT(zero_one.size(), 1u);
  const Removal_evaluation early = state.evaluate(zero_one, 0, 1);
  EXPECT_TRUE(early.passes);

  Removal_evaluation near_miss;  // within the margin: left open
  near_miss.delta = 1.5 * options.test.threshold;
  state.learn_failure(zero_one, 0, 1, near_miss);
  EXPECT_EQ(state.failures_known(), 0u);
  Removal_evaluation clear_failure;  // as if 0 and 1 could not merge
  clear_failure.delta = 3 * options.test.threshold;
  state.learn_failure(zero_one, 0, 1, clear_failure);
  EXPECT_EQ(state.failures_known(), 1u);

  EXPECT_TRUE(state.contains_failed_piece(zero_one, 0, 1));
  EXPECT_FALSE(state.still_valid(early, zero_one, 0, 1));  // evaluated before it was learnt
  // Keeping one of the seams the failure had removed: a more cut piece, still open.
  const std::vector<Edge_index> most(zero_one.begin() + 1, zero_one.end());
  EXPECT_FALSE(state.contains_failed_piece(most, 0, 1));
  EXPECT_FALSE(state.contains_failed_piece(grid.shared(0, 2), 0, 2));

  // 0 takes in 2; the merged piece with 1 contains the failed one, so it is refused untested,
  // unless the caller asks for a last try.
  Removal_evaluation with_two = state.evaluate(grid.shared(0, 2), 0, 2);
  ASSERT_TRUE(with_two.passes);
  state.apply(grid.shared(0, 2), 0, 2, std::move(with_two));
  EXPECT_TRUE(grid.shared(1, 2).empty());  // 1 and 2 meet at a corner only
  const Removal_evaluation refused = state.evaluate(zero_one, 0, 1);
  EXPECT_TRUE(refused.contains_failure);
  EXPECT_FALSE(refused.passes);
  EXPECT_TRUE(state.evaluate(zero_one, 0, 1, /*cold_retry=*/true).passes);
  // With 3, which has none of 1's faces: tested, and it passes.
  const Removal_evaluation three = state.evaluate(grid.shared(2, 3), 0, 3);
  EXPECT_FALSE(three.contains_failure);
  EXPECT_TRUE(three.passes);
}

// Two quadrants side by side make a rectangle; a third makes an L, developable but with a
// shape defect of ¾ (1 − (6/7) / (8 / (6 + √2))) ≈ 0.154 of the unit square: over the default
// budget (0.01), inside an infinite one; and under a floor of 0.9 it is refused, also where the
// quadrant is a scrap (the scraps' absorption, a last try, takes it whatever its shape).
TEST(SeamRemoval, TheShapeBudgetAndFloorRefuseAnArmEvenToAScrap) {
  const double l_quality = (6.0 / 7) / (8 / (6 + std::sqrt(2.0)));
  auto bottom_half = [](Removal_state<Arap_tester>& state, const Quadrants& grid) {
    const Piece_shape predicted = state.predicted_shape(0, 1, grid.shared(0, 1));
    EXPECT_NEAR(predicted.solidity, 1, 1e-9);
    EXPECT_NEAR(predicted.outline_ratio, 1, 1e-9);
    EXPECT_NEAR(state.defect_change(0, 1, predicted), 0, 1e-9);
    Removal_evaluation rectangle = state.evaluate(grid.shared(0, 1), 0, 1);
    ASSERT_TRUE(rectangle.passes);
    EXPECT_NEAR(rectangle.shape.solidity, 1, 1e-6);
    state.apply(grid.shared(0, 1), 0, 1, std::move(rectangle));
  };
  const Arap_tester tester;
  for (int run = 0; run < 4; ++run) {
    SCOPED_TRACE(run);
    Quadrants grid(8);
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    Compact_shape shape;
    if (run >= 1) options.shape_budget = std::numeric_limits<double>::infinity();
    if (run >= 2) shape.min_solidity = 0.9;
    if (run == 3) options.small_piece_area = 0.3;  // a quadrant is a scrap
    Removal_state<Arap_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights, grid.pieces, tester,
                                     options, shape);
    bottom_half(state, grid);
    const Piece_shape predicted = state.predicted_shape(0, 2, grid.shared(0, 2));
    EXPECT_NEAR(predicted.solidity, 6.0 / 7, 1e-6);
    EXPECT_NEAR(state.defect_change(0, 2, predicted), 0.75 * (1 - l_quality), 1e-6);
    const Removal_evaluation l = state.evaluate(grid.shared(0, 2), 0, 2);
    EXPECT_NEAR(l.shape.solidity, 6.0 / 7, 1e-3);
    EXPECT_EQ(l.passes, run == 1);
    EXPECT_EQ(l.shape_refused, run != 1);
    // Refused on the layouts side by side, without a flattening: over twice the budget, or
    // under the floor.
    EXPECT_EQ(l.flattened, run == 1);
    // A last try ignores shape.
    EXPECT_TRUE(state.evaluate(grid.shared(0, 2), 0, 2, /*cold_retry=*/true).passes);
  }
}

// Pieces narrower than min_piece_width are absorbed like scraps: the four quadrants, half a
// unit wide, merge until the piece is wide enough, into the whole square.
TEST(SeamRemoval, NarrowPiecesAreAbsorbed) {
  for (const double min_width : {0.4, 0.6}) {
    Quadrants grid(8);
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.min_piece_width = min_width;
    const Arap_tester tester;  // the state holds it by reference
    Removal_state<Arap_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights, grid.pieces,
                                     tester, options);
    EXPECT_NEAR(state.width(0), 0.5, 1e-9);
    Seam_removal_result result;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    EXPECT_EQ(pieces.size(), min_width < 0.5 ? 4u : 1u) << min_width;
    EXPECT_EQ(result.absorbed_small, min_width < 0.5 ? 0u : 3u);
  }
}

// A caller's `follows` vetoes plain merges of scraps (the final absorption asks whether the
// union's seams can follow): here no piece may hold quadrants 0 and 1 both. Each veto sends
// the scrap to its next neighbour; the quadrants end as two pieces instead of one, and every
// union offered is the merged patch its layout belongs to.
TEST(SeamRemoval, AbsorptionTakesOnlyTheMergesTheCallerAccepts) {
  Quadrants grid(8);
  const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  Seam_removal_options options;
  options.min_piece_width = 0.6;  // every quadrant and every half is too narrow
  options.dissolve_scraps = false;
  options.scrap_darts = 0;
  options.recut_scraps = false;
  const Arap_tester tester;
  const Face_index in_0 = grid.pieces[0].faces.front(), in_1 = grid.pieces[1].faces.front();
  std::size_t offered = 0, vetoed = 0;
  const auto follows = [&](const Patch_view& view, const Flattened_patch& piece) {
    ++offered;
    EXPECT_TRUE(view.is_disc());
    EXPECT_EQ(view.number_of_faces(), piece.faces.size());
    EXPECT_EQ(view.number_of_wedges(), piece.uv.size());
    const bool both = std::binary_search(piece.faces.begin(), piece.faces.end(), in_0) &&
                      std::binary_search(piece.faces.begin(), piece.faces.end(), in_1);
    vetoed += both;
    return !both;
  };
  Removal_state<Arap_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights, grid.pieces,
                                   tester, options);
  Seam_removal_result result;
  internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result, {}, follows);
  const std::vector<Flattened_patch> pieces = state.take_pieces();
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(result.absorbed_small, 2u);
  EXPECT_GT(vetoed, 0u);
  EXPECT_EQ(offered, vetoed + result.absorbed_small);
  for (const Flattened_patch& p : pieces) {
    ASSERT_TRUE(std::is_sorted(p.faces.begin(), p.faces.end()));
    EXPECT_FALSE(std::binary_search(p.faces.begin(), p.faces.end(), in_0) &&
                 std::binary_search(p.faces.begin(), p.faces.end(), in_1));
  }
}

TEST(SeamRemoval, HardSeamsSurvive) {
  Structural_seam_options options;
  options.seam_chains = {{0, 1500}, {200, 2500}};
  const Pipeline_run r = run_pipeline(load_mesh(test::data_path("triceratops.off")), Strategy_kind::compact,
                             0, options);
  const Surface_mesh& mesh = r.prepared.mesh;
  const auto hard = mesh.property_map<Edge_index, bool>("e:hard_seam").first;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  std::size_t n_hard = 0;
  for (Edge_index e : mesh.edges()) {
    if (!hard[e]) continue;
    ++n_hard;
    EXPECT_TRUE(seams[e]);
  }
  EXPECT_GT(n_hard, 10u);
  EXPECT_GT(r.removal.hard_segments, 0u);
  expect_valid_pieces(r);
}

TEST(SeamRemoval, SameForAnyThreadCountAndNumbering) {
  const Polygon_soup soup = read_polygon_soup_file(test::data_path("cow.off"));
  const Pipeline_run one = run_pipeline(prepare_mesh(soup), Strategy_kind::compact, 1);
  const Pipeline_run two = run_pipeline(prepare_mesh(soup), Strategy_kind::compact, 2);
  EXPECT_EQ(one.local_pieces, two.local_pieces);
  EXPECT_EQ(one.local_tests, two.local_tests);
  EXPECT_EQ(pieces_by_input_face(one), pieces_by_input_face(two));
  EXPECT_EQ(one.removal.tests, two.removal.tests);
  EXPECT_EQ(one.removal.rejected_containing_failure, two.removal.rejected_containing_failure);
  EXPECT_EQ(one.removal.reshaped_pairs, two.removal.reshaped_pairs);
  // Faces and vertices renumbered.
  Polygon_soup renumbered = soup;
  const std::size_t nv = soup.points.size(), nf = soup.polygons.size();
  std::vector<std::size_t> to_new(nv);
  for (std::size_t i = 0; i < nv; ++i) to_new[i] = (i * 769 + 5) % nv;
  for (std::size_t i = 0; i < nv; ++i) renumbered.points[to_new[i]] = soup.points[i];
  std::vector<std::size_t> face_old(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    face_old[nf - 1 - f] = f;
    renumbered.polygons[nf - 1 - f] = soup.polygons[f];
    for (std::size_t& v : renumbered.polygons[nf - 1 - f]) v = to_new[v];
  }
  const Pipeline_run other = run_pipeline(prepare_mesh(renumbered), Strategy_kind::compact, 2);
  EXPECT_EQ(pieces_by_input_face(other, face_old), pieces_by_input_face(one));
}

// The final flattening (final_flattening.h) stops once every run is within run_tolerance of its
// 3D length: four flat quadrants laid out 1 % too large (δ 2 %, inside h) come back within it.
TEST(FinalFlattening, StopsOnceEveryRunIsWithinItsTolerance) {
  for (const double tolerance : {0.001, 0.0}) {
    Quadrants grid(8);
    for (Flattened_patch& p : grid.pieces) {
      for (Eigen::Vector2d& x : p.uv) x *= 1.01;
      const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
      ASSERT_NEAR(worst_run_error(boundary_run_targets(view), p.uv), 0.01, 1e-9);
    }
    Final_flattening_options options;
    options.run_tolerance = tolerance;
    const Final_flattening_result r =
        equalize_seam_lengths(grid.mesh, grid.seams, grid.seam_vertices, grid.pieces, options);
    SCOPED_TRACE(tolerance);
    EXPECT_EQ(r.equalised_pieces, 4u);
    for (const Flattened_patch& p : grid.pieces) {
      const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
      const double error = worst_run_error(boundary_run_targets(view), p.uv);
      EXPECT_LE(error, tolerance > 0 ? tolerance : 1e-5);
      EXPECT_LE(p.delta, 0.05);
    }
  }
}

// Where pulling the seams towards run_tolerance takes a face past h, an iterate on the way
// that passes h with every run within half the allowed mismatch is kept. A spherical cap (35°)
// laid out by ARAP has its rim over 1 % short; with h at the best δ of the iterates within
// half the mismatch, the last iterate leaves h, and the cap is equalised all the same (it was
// left as it was before, rim short, for the final flattening to split).
namespace {
// A spherical cap of 35° cut from an icosphere by a seam, as one piece.
struct Spherical_cap {
  Surface_mesh mesh = test::icosphere(1.0, 3);
  Seam_edge_map seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  Seam_vertex_map seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  std::vector<Face_index> faces;
  Spherical_cap() {
    auto in_cap = [&](Face_index f) {
      double z = 0;
      for (Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f))) z += mesh.point(v).z() / 3;
      return z > std::cos(35 * M_PI / 180);
    };
    for (Face_index f : mesh.faces())
      if (in_cap(f)) faces.push_back(f);
    for (Edge_index e : mesh.edges())
      if (in_cap(mesh.face(mesh.halfedge(e, 0))) != in_cap(mesh.face(mesh.halfedge(e, 1))))
        set_seam(mesh, seams, seam_vertices, e, true);
  }
};
}  // namespace

namespace {
// The ARAP settings equalised_layout() iterates with, without its springs: the cap's free
// layout, and the iterates the tests watch, come from them.
Arap_options equalising_arap(const Final_flattening_options& options) {
  Arap_options arap;
  arap.iterations = options.interior_iterations;
  arap.tolerance = 1e-9;
  return arap;
}
}  // namespace

TEST(FinalFlattening, KeepsAPassingIterateWhereTheLastOneLeavesH) {
  Spherical_cap c;
  auto& [mesh, seams, seam_vertices, cap] = c;
  const Patch_view view(mesh, seams, seam_vertices, cap);
  ASSERT_TRUE(view.is_disc());
  const Developability_options loose{1.0};
  const Patch_geometry g(view);
  Final_flattening_options options;
  options.blend_steps = 0;  // the iterates' fallback alone
  // Soft springs: the rim settles 0.2 % short, never reaching run_tolerance, and δ, after
  // falling, creeps up again over the last iterations.
  options.length_weight = 1;
  // Re-weighting rounds after the 100 iterations reach run_tolerance within this h: the
  // fallback is what is tested here.
  options.arap_reweight_rounds = 0;
  const Arap_options arap = equalising_arap(options);
  Developability_result plain;  // ARAP to convergence, the rim free
  plain.uv = flatten_arap(view, g, flatten_lscm(view, g).uv, arap).uv;
  const std::vector<Run_target> runs = boundary_run_targets(view);
  measure_flattening(view, g, loose, plain);
  ASSERT_TRUE(plain.passes);
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_GT(worst_run_error(runs, plain.uv), options.max_mismatch / 2);
  // The equalisation's own iterates: the best δ among those within half the mismatch, and the
  // last one's.
  double best_on_the_way = std::numeric_limits<double>::infinity(), last = 0;
  const Flattening_monitor watch = [&](const std::vector<Eigen::Vector2d>& uv, std::size_t iteration) {
    const double error = worst_run_error(runs, uv);
    last = layout_area_change(view, g, loose, uv).worst;
    if (iteration > 0 && error <= options.max_mismatch / 2 && error > options.run_tolerance)
      best_on_the_way = std::min(best_on_the_way, last);
    return iteration > 0 && error <= options.run_tolerance;
  };
  flatten_arap(view, g, plain.uv, arap, watch, {}, options.length_weight, runs);
  ASSERT_LT(best_on_the_way, last);
  std::vector<Flattened_patch> pieces{make_flattened_patch(view, cap, std::move(plain))};
  options.test.threshold = best_on_the_way;
  const Final_flattening_result r = equalize_seam_lengths(mesh, seams, seam_vertices, pieces, options);
  EXPECT_EQ(r.equalised_pieces, 1u);
  EXPECT_LE(pieces[0].delta, options.test.threshold);
  EXPECT_LE(worst_run_error(runs, pieces[0].uv), options.max_mismatch / 2);
  EXPECT_GT(worst_run_error(runs, pieces[0].uv), options.run_tolerance);
}

// With accept_run_error (smooth_piece_seams() asks only whether the sides can follow), the
// iterations end at the first iterate within h whose runs are within it. Soft springs bring
// the 35° cap's rim, over 1 % short after plain ARAP, in slowly: without it the iterations go
// on towards run_tolerance and end nearer; with it they stop inside half the mismatch, sooner.
TEST(FinalFlattening, StopsAtTheFirstPassingIterateWithinTheAcceptedRunError) {
  Spherical_cap c;
  const Patch_view view(c.mesh, c.seams, c.seam_vertices, c.faces);
  ASSERT_TRUE(view.is_disc());
  const Patch_geometry g(view);
  Final_flattening_options options;
  options.test.threshold = 1.0;  // the runs are what this is about
  options.length_weight = 1;
  options.arap_reweight_rounds = 0;
  const Arap_options arap = equalising_arap(options);
  const std::vector<Eigen::Vector2d> plain = flatten_arap(view, g, flatten_lscm(view, g).uv, arap).uv;
  const std::vector<Run_target> runs = boundary_run_targets(view);
  ASSERT_GT(worst_run_error(runs, plain), 0.01);
  bool flattened = false;
  const Developability_result full = internal::equalised_layout(view, plain, options, flattened);
  ASSERT_TRUE(flattened);
  options.accept_run_error = options.max_mismatch / 2;  // as smooth_piece_seams() asks
  const Developability_result accepted = internal::equalised_layout(view, plain, options, flattened);
  ASSERT_TRUE(flattened);
  EXPECT_TRUE(full.passes);
  EXPECT_TRUE(accepted.passes);
  EXPECT_EQ(accepted.flipped_faces, 0u);
  const double full_error = worst_run_error(runs, full.uv), accepted_error = worst_run_error(runs, accepted.uv);
  EXPECT_LE(accepted_error, options.accept_run_error);
  EXPECT_GT(accepted_error, full_error);
  // The iterate it stopped at is the first of the soft springs' iterates within the limit.
  std::size_t iterations = 0;
  const Flattening_monitor first_within = [&](const std::vector<Eigen::Vector2d>& uv, std::size_t iteration) {
    iterations = iteration;
    return iteration > 0 && worst_run_error(runs, uv) <= options.accept_run_error;
  };
  const Flattening first = flatten_arap(view, g, plain, arap, first_within, {}, options.length_weight, runs);
  EXPECT_LT(iterations, options.interior_iterations);
  EXPECT_NEAR(worst_run_error(runs, first.uv), accepted_error, 1e-12);
}

// Where the stiff springs pull the runs in at once, so that no iterate passes on the way, and
// the pulled layout leaves h, the blend of the given and the pulled layouts nearest to the
// given one with its runs within 0.4 × max_mismatch is kept if it passes. The 35° cap's free
// ARAP layout has its rim over 1 % short; h is set just above that blend's δ and below the
// pulled layout's.
TEST(FinalFlattening, KeepsABlendOfTheGivenAndThePulledLayoutsThatPasses) {
  Spherical_cap c;
  const Patch_view view(c.mesh, c.seams, c.seam_vertices, c.faces);
  ASSERT_TRUE(view.is_disc());
  const Patch_geometry g(view);
  const Developability_options loose{1.0};
  Final_flattening_options options;
  options.arap_reweight_rounds = 0;
  const Arap_options arap = equalising_arap(options);
  Developability_result plain;
  plain.uv = flatten_arap(view, g, flatten_lscm(view, g).uv, arap).uv;
  measure_flattening(view, g, loose, plain);
  const std::vector<Run_target> runs = boundary_run_targets(view);
  ASSERT_GT(worst_run_error(runs, plain.uv), 0.01);
  // What the springs make of it, and the first blend within the runs' limit.
  options.test = loose;
  bool flattened = false;
  const Developability_result pulled = internal::equalised_layout(view, plain.uv, options, flattened);
  ASSERT_TRUE(flattened && pulled.passes);
  ASSERT_LT(worst_run_error(runs, pulled.uv), 0.4 * options.max_mismatch);
  double blend_delta = -1;
  std::vector<Eigen::Vector2d> blend(plain.uv.size());
  for (std::size_t k = 1; k <= options.blend_steps && blend_delta < 0; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(options.blend_steps + 1);
    for (std::size_t w = 0; w < blend.size(); ++w) blend[w] = (1 - t) * plain.uv[w] + t * pulled.uv[w];
    if (worst_run_error(runs, blend) <= 0.4 * options.max_mismatch) blend_delta = layout_area_change(view, g, loose, blend).worst;
  }
  ASSERT_GT(blend_delta, 0);
  ASSERT_LT(blend_delta, pulled.delta);
  options.test.threshold = (blend_delta + pulled.delta) / 2;
  for (const std::size_t steps : {std::size_t{0}, options.blend_steps}) {
    SCOPED_TRACE(steps);
    Final_flattening_options tried = options;
    tried.blend_steps = steps;
    std::vector<Flattened_patch> pieces{make_flattened_patch(view, c.faces, Developability_result(plain))};
    const Final_flattening_result r = equalize_seam_lengths(c.mesh, c.seams, c.seam_vertices, pieces, tried);
    if (steps == 0) {  // no iterate on the way passes, and the pulled layout does not
      EXPECT_EQ(r.equalised_pieces, 0u);
      continue;
    }
    EXPECT_EQ(r.equalised_pieces, 1u);
    EXPECT_LE(pieces[0].delta, tried.test.threshold);
    EXPECT_LE(worst_run_error(runs, pieces[0].uv), 0.4 * tried.max_mismatch);
    EXPECT_NEAR(pieces[0].delta, blend_delta, 1e-12);
  }
}

// A piece whose layout cannot be brought to its seams' lengths is laid out afresh by the tester
// before it is split. Here the left half of a grid comes with its layout scrambled (its seam
// side far off its length), and the final flattening has a single iteration to equalise it:
// that fails, but the tester, from its own start, lays it out exactly, so the half stays one
// piece.
TEST(FinalFlattening, APieceThatCannotFollowIsLaidOutAfreshBeforeItIsSplit) {
  Grid_pieces grid(8, 2, [](int i, int, int) { return i < 4 ? 0 : 1; });
  const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  std::mt19937 random(7);
  for (Eigen::Vector2d& x : grid.pieces[0].uv)
    x += 0.3 * Eigen::Vector2d(double(random()) / random.max() - 0.5, double(random()) / random.max() - 0.5);
  const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, grid.pieces[0].faces);
  const std::vector<Run_target> runs = boundary_run_targets(view);
  Final_flattening_options options;
  options.interior_iterations = 1;
  ASSERT_GT(worst_run_error(runs, grid.pieces[0].uv), options.max_mismatch);
  Arap_tester tester;
  tester.run_length_weight = 5;  // as the pipeline's
  std::vector<Flattened_patch> pieces = grid.pieces;
  const Final_flattening_result r =
      finalize_pieces(grid.mesh, grid.seams, grid.seam_vertices, weights, pieces, tester, options);
  EXPECT_EQ(r.relaid_pieces, 1u);
  EXPECT_EQ(r.split_pieces, 0u);
  EXPECT_LE(r.worst_mismatch_after, options.max_mismatch);
  ASSERT_EQ(pieces.size(), 2u);
  for (const Flattened_patch& p : pieces) {
    const Patch_view v(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
    Developability_result measured;
    measured.uv = p.uv;
    measure_flattening(v, Patch_geometry(v), options.test, measured);
    EXPECT_TRUE(measured.passes) << measured.delta << " " << measured.flipped_faces;
    EXPECT_LE(worst_run_error(boundary_run_targets(v), p.uv), options.max_mismatch / 2);
  }
}

// A scrap that no neighbour can absorb is cut anew with one: a strip one cell wide (16 faces,
// an eighth of the square) beside the rest (112 faces), on a tester that passes at most 100
// faces, cannot merge, but the square cut across its layout gives two pieces that pass and
// are no scraps. Without recut_scraps, the scrap stays.
TEST(SeamRemoval, AScrapNoNeighbourTakesIsCutAnewWithOne) {
  for (const bool recut : {true, false}) {
    SCOPED_TRACE(recut);
    Grid_pieces grid(8, 2, [](int i, int, int) { return i < 1 ? 0 : 1; });
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.small_piece_area = 0.2;  // the strip is a scrap
    options.recut_scraps = recut;
    const At_most_faces_tester tester{100};
    Removal_state<At_most_faces_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights,
                                              grid.pieces, tester, options);
    Seam_removal_result result;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
    EXPECT_EQ(result.absorbed_small, 0u);
    EXPECT_EQ(result.recut_small, recut ? 1u : 0u);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), 2u);
    // Left, the strip is reported with what stopped its union: a flat union within h that the
    // tester refuses for its own rule (more than 100 faces), and the neighbour across the seam.
    ASSERT_EQ(result.scraps_left.size(), recut ? 0u : 1u);
    if (!recut) {
      const Scrap_left& left = result.scraps_left.front();
      EXPECT_EQ(left.obstacle, Scrap_obstacle::tester_rule);
      EXPECT_STREQ(obstacle_name(left.obstacle), "tester's rule");
      EXPECT_LE(left.delta, options.test.threshold);
      const Flattened_patch& strip = pieces[0].faces.size() < pieces[1].faces.size() ? pieces[0] : pieces[1];
      const Flattened_patch& rest = &strip == &pieces[0] ? pieces[1] : pieces[0];
      EXPECT_EQ(left.faces.size(), 16u);
      for (Face_index f : left.faces)
        EXPECT_NE(std::find(strip.faces.begin(), strip.faces.end(), f), strip.faces.end());
      EXPECT_NE(std::find(rest.faces.begin(), rest.faces.end(), left.neighbour_face), rest.faces.end());
    }
    std::size_t faces = 0;
    for (const Flattened_patch& p : pieces) {
      ASSERT_TRUE(grid.laid_out_within(p, options.test));
      if (recut) EXPECT_LE(p.faces.size(), 100u);
      EXPECT_GE(p.area, recut ? 0.2 : 0.125 - 1e-9);
      faces += p.faces.size();
    }
    EXPECT_EQ(faces, 128u);
    // The seams are exactly the cut between the two pieces.
    std::vector<std::size_t> patch(grid.mesh.number_of_faces());
    EXPECT_EQ(label_patches(grid.mesh, grid.seams, CGAL::make_property_map(patch)), 2u);
  }
}

// A 16 × 16 grid: its left and right halves, and a scrap across the seam between them, the
// square x, y in [⅜, ⅝). Neither half can take all of the scrap (at most 260 faces pass; each
// would have 272), but each can take its side: the scrap is shared out, each face to the
// nearer half, and the seam between the halves is the straight line x = ½ again.
TEST(SeamRemoval, AScrapAcrossASeamIsSharedOutBetweenItsNeighbours) {
  for (const bool dissolve : {true, false}) {
    SCOPED_TRACE(dissolve);
    Grid_pieces grid(16, 3, [](int i, int j, int) { return i >= 6 && i < 10 && j >= 6 && j < 10 ? 2 : i < 8 ? 0 : 1; });
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.small_piece_area = 0.1;  // the scrap is 1/16 of the surface, each half 7/32
    options.dissolve_scraps = dissolve;
    options.recut_scraps = false;
    const At_most_faces_tester tester{260};
    Removal_state<At_most_faces_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights,
                                              grid.pieces, tester, options);
    Seam_removal_result result;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
    EXPECT_EQ(result.absorbed_small + result.darted_small + result.recut_small, 0u);
    EXPECT_EQ(result.dissolved_small, dissolve ? 1u : 0u);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), dissolve ? 2u : 3u);
    for (const Flattened_patch& p : pieces) {
      EXPECT_TRUE(grid.laid_out_within(p, options.test));
      if (dissolve) EXPECT_EQ(p.faces.size(), 256u);
    }
    if (!dissolve) continue;
    for (Edge_index e : grid.mesh.edges())
      if (grid.seams[e])
        for (int k = 0; k < 2; ++k) EXPECT_DOUBLE_EQ(grid.mesh.point(grid.mesh.vertex(e, k)).x(), 0.5);
    EXPECT_NEAR(grid.seam_length(), 1.0, 1e-12);
  }
}

// ARAP, failing every view that holds faces of both of two labels.
struct Kept_apart_tester {
  static constexpr const char* name = "kept apart";
  static constexpr double bound_factor = 2.0;
  const std::vector<int>* label;
  int x, y;
  Developability_result operator()(const Patch_view& view, const Developability_options& test) const {
    Developability_result r = Arap_tester{}(view, test);
    bool has_x = false, has_y = false;
    for (Face_index f : view.faces()) {
      has_x = has_x || (*label)[f] == x;
      has_y = has_y || (*label)[f] == y;
    }
    if (has_x && has_y) r.passes = false;
    return r;
  }
};

// A 12 × 12 grid: a scrap, the band y in [5/12, ½) from the left side to x = ½, ends at a block
// (x in [½, ⅚), y in [⅙, ¾)) that cannot take it; the rest, round both, meets the scrap along
// two runs, above and below it. Without both runs the union would be a ring round the block;
// across one run alone it is a disc, and the other run is sewn to itself.
TEST(SeamRemoval, AScrapMeetingItsNeighbourTwiceMergesAcrossOneRun) {
  Grid_pieces grid(12, 3, [](int i, int j, int) {
    if (j == 5 && i < 6) return 0;
    return i >= 6 && i < 10 && j >= 2 && j < 9 ? 1 : 2;
  });
  const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  Seam_removal_options options;
  options.small_piece_faces = 13;  // the scrap has 12 faces, the block 56
  options.small_piece_area = 0;
  options.recut_scraps = false;
  const Kept_apart_tester tester{&grid.label, 0, 1};
  Removal_state<Kept_apart_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights, grid.pieces,
                                         tester, options);
  EXPECT_FALSE(state.evaluate(grid.shared(0, 2), 0, 2, true).flattened);  // no disc
  Seam_removal_result result;
  internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
  EXPECT_EQ(result.absorbed_small, 1u);
  const std::vector<Flattened_patch> pieces = state.take_pieces();
  ASSERT_EQ(pieces.size(), 2u);
  for (const Flattened_patch& p : pieces) EXPECT_TRUE(grid.laid_out_within(p, options.test));
  EXPECT_EQ(pieces[0].faces.size() + pieces[1].faces.size(), 288u);
  // The seams: the block's outline (22 edges), and one run of six with the merged piece on
  // both sides.
  std::vector<int> piece_of(grid.mesh.number_of_faces());
  for (int k = 0; k < 2; ++k)
    for (Face_index f : pieces[k].faces) piece_of[f] = k;
  std::size_t seam_edges = 0, inside = 0;
  for (Edge_index e : grid.mesh.edges())
    if (grid.seams[e]) {
      ++seam_edges;
      inside += piece_of[grid.mesh.face(grid.mesh.halfedge(e, 0))] == piece_of[grid.mesh.face(grid.mesh.halfedge(e, 1))];
    }
  EXPECT_EQ(seam_edges, 28u);
  EXPECT_EQ(inside, 6u);
}

// A cone (radius 1, height 2, `rings` rings of 16 sectors) and its base, in three pieces: 0,
// half of the top `fan_rings` rings round the apex; 1, the rest of the side, cut from piece 0
// to the rim along one generator; 2, the base. Merged, 0 and 1 put the
// apex, a cone point, inside, and the side fails; a dart from the apex to the cut makes it the
// cone unrolled, a sector of 161°, which passes.
constexpr int cone_sectors = 16;
constexpr double cone_height = 2;
void build_cut_cone(Labelled_pieces& cone, int rings, int fan_rings) {
  const Vertex_index apex = cone.mesh.add_vertex(Point_3(0, 0, cone_height));
  std::vector<std::vector<Vertex_index>> ring(rings + 1);
  for (int r = 1; r <= rings; ++r)
    for (int i = 0; i < cone_sectors; ++i) {
      const double t = double(r) / rings, angle = 2 * M_PI * i / cone_sectors;
      ring[r].push_back(cone.mesh.add_vertex(Point_3(t * std::cos(angle), t * std::sin(angle), cone_height * (1 - t))));
    }
  const Vertex_index centre = cone.mesh.add_vertex(Point_3(0, 0, 0));
  auto face = [&](Vertex_index a, Vertex_index b, Vertex_index c, int label) {
    ASSERT_NE(cone.mesh.add_face(a, b, c), Surface_mesh::null_face());
    cone.label.push_back(label);
  };
  for (int i = 0; i < cone_sectors; ++i) {
    const int next = (i + 1) % cone_sectors;
    const int fan = i < cone_sectors / 2 ? 0 : 1;
    face(apex, ring[1][i], ring[1][next], fan);
    for (int r = 1; r < rings; ++r) {
      face(ring[r][i], ring[r + 1][i], ring[r + 1][next], r < fan_rings ? fan : 1);
      face(ring[r][i], ring[r + 1][next], ring[r][next], r < fan_rings ? fan : 1);
    }
    face(centre, ring[rings][next], ring[rings][i], 2);
  }
  std::vector<Edge_index> generator;  // from piece 0 to the rim, at angle 0
  for (int r = fan_rings; r < rings; ++r)
    generator.push_back(cone.mesh.edge(cone.mesh.halfedge(ring[r][0], ring[r + 1][0])));
  cone.cut(3, generator);
}

// The scrap is half the fan round the apex; the rest of the side is its only neighbour.
TEST(SeamRemoval, AScrapOnAConePointIsAbsorbedWithADart) {
  const int sectors = cone_sectors;
  const double height = cone_height;
  for (const std::size_t darts : {2, 0}) {
    SCOPED_TRACE(darts);
    Labelled_pieces cone;
    build_cut_cone(cone, 6, 1);
    const auto hard = cone.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = cone.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.small_piece_area = 0.03;  // the scrap is about 1 % of the surface
    options.scrap_darts = darts;
    options.recut_scraps = false;
    const Arap_tester tester;  // the state holds it by reference
    Removal_state<Arap_tester> state(cone.mesh, cone.seams, cone.seam_vertices, hard, weights, cone.pieces, tester,
                                     options);
    EXPECT_FALSE(state.evaluate(cone.shared(0, 1), 0, 1, true).passes);
    Seam_removal_result result;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
    EXPECT_EQ(result.absorbed_small + result.dissolved_small, 0u);
    EXPECT_EQ(result.darted_small, darts > 0 ? 1u : 0u);
    // Without darts the scrap stays, its union over h (the apex inside).
    ASSERT_EQ(result.scraps_left.size(), darts > 0 ? 0u : 1u);
    if (darts == 0) {
      const Scrap_left& left = result.scraps_left.front();
      EXPECT_EQ(left.obstacle, Scrap_obstacle::area_change);
      EXPECT_GT(left.delta, options.test.threshold);
      EXPECT_NE(left.neighbour_face, Surface_mesh::null_face());
      EXPECT_EQ(std::find(left.faces.begin(), left.faces.end(), left.neighbour_face), left.faces.end());
    }
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), darts > 0 ? 2u : 3u);
    for (const Flattened_patch& p : pieces) EXPECT_TRUE(cone.laid_out_within(p, options.test));
    if (darts == 0) continue;
    // The seams: the rim, and one generator from the apex to it.
    double length = 0;
    for (Edge_index e : cone.mesh.edges())
      if (cone.seams[e])
        length += std::sqrt(CGAL::squared_distance(cone.mesh.point(cone.mesh.vertex(e, 0)),
                                                   cone.mesh.point(cone.mesh.vertex(e, 1))));
    EXPECT_NEAR(length, 2 * sectors * std::sin(M_PI / sectors) + std::sqrt(1 + height * height), 1e-9);
  }
}

// Two pieces of the cone's side whose union fails (the apex inside) merge with a dart from the
// apex along the generator where the side is cut: one piece, the cone unrolled. Without merge
// darts, or with a margin the union's failure is over, the three pieces stay.
TEST(SeamRemoval, TwoPiecesWhoseUnionFailsMergeWithADart) {
  for (const auto& [darts, margin] : {std::pair<std::size_t, double>{2, 1e3}, {0, 1e3}, {2, 0.0}}) {
    SCOPED_TRACE(testing::Message() << darts << " darts, margin " << margin);
    Labelled_pieces cone;
    build_cut_cone(cone, 6, 3);  // piece 0 is about 9 % of the surface: no scrap
    const auto hard = cone.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = cone.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.merge_darts = darts;
    options.merge_dart_margin = margin;
    options.scrap_darts = 0;
    const Arap_tester tester;  // the state holds it by reference
    Removal_state<Arap_tester> state(cone.mesh, cone.seams, cone.seam_vertices, hard, weights, cone.pieces, tester,
                                     options);
    EXPECT_FALSE(state.evaluate(cone.shared(0, 1), 0, 1, true).passes);
    Seam_removal_result result;
    Compact_first_removal{}(state, Mean_unnaturalness{}, options, result);
    const bool merged = darts > 0 && margin > 0;
    EXPECT_EQ(result.darted_merges, merged ? 1u : 0u);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), merged ? 2u : 3u);
    for (const Flattened_patch& p : pieces) EXPECT_TRUE(cone.laid_out_within(p, options.test));
    // The seams: the rim, and the generator (from the apex where merged, else from ring 3)
    // with the seam between pieces 0 and 1.
    double length = 0;
    for (Edge_index e : cone.mesh.edges())
      if (cone.seams[e])
        length += std::sqrt(CGAL::squared_distance(cone.mesh.point(cone.mesh.vertex(e, 0)),
                                                   cone.mesh.point(cone.mesh.vertex(e, 1))));
    const double rim = 2 * cone_sectors * std::sin(M_PI / cone_sectors), slant = std::sqrt(1 + cone_height * cone_height);
    if (merged) EXPECT_NEAR(length, rim + slant, 1e-9);
    else EXPECT_GT(length, rim + slant);
  }
}

// A 16 × 16 grid: a strip one cell wide along its left, bottom and right sides (a U, 18 % of
// the area, 1/16 wide), the rest divided at x = ½. The strip's union with either neighbour
// passes (at most 400 faces), but is a block with a hook round the other (solidity under
// 0.6). Narrower than min_piece_width alone, the strip is no scrap by its size: it is not
// merged whole; shared out between its neighbours (dissolve_scraps) it leaves two rectangles,
// else it stays. Where it is a scrap by its size (small_piece_area above its share), it is
// merged whole, the shape aside.
TEST(SeamRemoval, APieceNarrowOnlyIsAbsorbedOnlyWhereTheShapePasses) {
  struct Case {
    bool small_by_size, dissolve;
    std::size_t merged, dissolved;
  };
  for (const Case c : {Case{false, false, 0, 0}, Case{false, true, 0, 1}, Case{true, false, 1, 0}}) {
    SCOPED_TRACE(testing::Message() << (c.small_by_size ? "a scrap by its size" : "narrow only")
                                    << (c.dissolve ? ", dissolved" : ""));
    Grid_pieces grid(16, 3, [](int i, int j, int) { return i == 0 || j == 0 || i == 15 ? 0 : 2 * i < 16 ? 1 : 2; });
    ASSERT_EQ(grid.pieces[0].faces.size(), 92u);
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    Seam_removal_options options;
    options.min_piece_width = 3.0 / 16;
    options.small_piece_area = c.small_by_size ? 0.2 : 0.005;
    options.dissolve_scraps = c.dissolve;
    const At_most_faces_tester tester{400};
    Removal_state<At_most_faces_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights,
                                              grid.pieces, tester, options);
    ASSERT_LT(state.width(0), options.min_piece_width);
    for (int q : {1, 2}) {  // either union passes, and its shape would be refused in a merge
      const Removal_evaluation ev = state.evaluate(grid.shared(0, q), 0, q, true);
      ASSERT_TRUE(ev.passes);
      EXPECT_TRUE(state.refuses_shape(state.shape_rule(0, q), ev.shape, 0, std::numeric_limits<double>::infinity()));
    }
    Seam_removal_result result;
    internal::absorb_small_pieces(state, Mean_unnaturalness{}, options, result);
    EXPECT_EQ(result.absorbed_small + result.darted_small, c.merged);
    EXPECT_EQ(result.dissolved_small, c.dissolved);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), c.merged + c.dissolved > 0 ? 2u : 3u);
    for (const Flattened_patch& p : pieces) {
      EXPECT_TRUE(grid.laid_out_within(p, options.test));
      const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
      if (c.dissolved > 0) EXPECT_GT(measure_piece_shape(view, p.uv).solidity, 0.95);
    }
  }
}

// The lower half of a 16 × 16 grid with an arm two cells wide up the right side (x > ⅞, y
// from ½ to 15/16) round its neighbour, as a scrap's union may leave it at the end. The final
// stage divides the two anew along the chord between the ends of their seam: both pieces
// compact, the seam shorter, both sides of it one length, the piece count kept. Without
// rounds nothing changes.
TEST(FinalFlattening, AnArmLeftAtTheEndIsRedrawnWithItsSeamsEqual) {
  for (const std::size_t rounds : {std::size_t{6}, std::size_t{0}}) {
    SCOPED_TRACE(testing::Message() << rounds << " rounds");
    Grid_pieces grid(16, 2, [](int i, int j, int) { return j < 8 || (i >= 14 && j < 15) ? 0 : 1; });
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    const double before = grid.seam_length();
    ASSERT_NEAR(before, 0.875 + 0.4375 + 0.125, 1e-12);
    Final_flattening_options options;
    options.reshape_rounds = rounds;
    options.threads = 1;
    const At_most_faces_tester tester{400};
    Final_flattening_result result;
    const std::size_t reshaped =
        reshape_final_pieces(grid.mesh, grid.seams, grid.seam_vertices, hard, weights, grid.pieces, tester, options, result);
    EXPECT_EQ(reshaped, rounds > 0 ? 1u : 0u);
    EXPECT_EQ(result.reshaped_pairs, reshaped);
    EXPECT_EQ(result.reshapes_given_back, 0u);
    ASSERT_EQ(grid.pieces.size(), 2u);
    const Pattern_check check = check_patterns(grid.mesh, grid.seams, grid.seam_vertices, grid.pieces);
    EXPECT_EQ(check.flipped_faces, 0u);
    EXPECT_EQ(check.self_overlapping_pieces, 0u);
    EXPECT_LE(check.worst_seam_mismatch, options.max_mismatch);
    for (const Flattened_patch& p : grid.pieces) {
      EXPECT_TRUE(grid.laid_out_within(p, options.test));
      EXPECT_LE(p.faces.size(), 400u);
    }
    if (rounds > 0) {
      EXPECT_GT(check.shape.solidity_min, 0.9);
      EXPECT_LT(grid.seam_length(), before - 0.2);
    } else {
      EXPECT_LT(check.shape.solidity_min, 0.85);
      EXPECT_NEAR(grid.seam_length(), before, 1e-12);
    }
  }
}

// The tool's warning and report.json's "passed" come from here: each promise, in order.
TEST(PatternCheck, NamesTheFirstPromiseBroken) {
  Pattern_check check;
  EXPECT_TRUE(check.passed());
  EXPECT_EQ(check.broken_promise(), "");
  check.worst_seam_mismatch = 0.0124;
  EXPECT_FALSE(check.passed());
  EXPECT_EQ(check.broken_promise(), "the two sides of a seam differ by 1.24 % (at most 0.50 %)");
  EXPECT_TRUE(check.passed(0.02));
  check.worst_seam_mismatch = std::numeric_limits<double>::quiet_NaN();  // never measured
  EXPECT_FALSE(check.passed(1.0));
  check.worst_seam_mismatch = 0;
  check.self_overlapping_pieces = 1;
  EXPECT_EQ(check.broken_promise(), "1 piece whose outline crosses itself");
  check.self_overlapping_pieces = 2;
  EXPECT_EQ(check.broken_promise(), "2 pieces whose outlines cross themselves");
  check.flipped_faces = 3;
  EXPECT_EQ(check.broken_promise(), "3 flipped faces");
}

// The lower half of a 16 × 16 grid with an arm up the right side (x > ¾, y from ½ to ⅞) round
// its neighbour, which is the rest. Their union fails (at most 400 of its 512 faces pass). The
// seam between them, 1⅜ long, runs from the left side at y = ½ round the arm to the right side
// at y = ⅞; reshaping redraws it along the chord between those two ends, y = ½ + ⅜ x (on the
// grid's edges, 1.155 long): both pieces become trapezoids, which pass. Without rounds, or
// when the pieces are better than reshape_quality (both are above the default 0.7), nothing
// changes.
TEST(SeamRemoval, AnArmRoundItsNeighbourIsRedrawnAsAStraightSeam) {
  struct Case {
    std::size_t rounds;
    double quality;
  };
  for (const Case c : {Case{6, 1.0}, Case{0, 1.0}, Case{6, Seam_removal_options{}.reshape_quality}}) {
    SCOPED_TRACE(testing::Message() << c.rounds << " rounds, quality " << c.quality);
    const bool rounds = c.rounds > 0 && c.quality >= 1;  // reshaped
    Grid_pieces grid(16, 2, [](int i, int j, int) { return j < 8 || (i >= 12 && j < 14) ? 0 : 1; });
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const auto weights = grid.mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
    const double before = grid.seam_length();
    ASSERT_NEAR(before, 1.375, 1e-12);
    Seam_removal_options options;
    options.reshape_rounds = c.rounds;
    options.reshape_quality = c.quality;
    const At_most_faces_tester tester{400};
    Removal_state<At_most_faces_tester> state(grid.mesh, grid.seams, grid.seam_vertices, hard, weights,
                                              grid.pieces, tester, options);
    const double defect_before = state.defect(0) + state.defect(1);
    EXPECT_LT(std::min(state.shape(0).solidity, state.shape(1).solidity), 0.85);  // the arm, and the notch it leaves
    Seam_removal_result result;
    internal::reshape_neighbour_pairs(state, Mean_unnaturalness{}, options, result);
    EXPECT_EQ(result.reshaped_pairs, rounds ? 1u : 0u);
    EXPECT_LT(state.defect(0) + state.defect(1), rounds ? defect_before - 0.05 : defect_before + 1e-12);
    const std::vector<Flattened_patch> pieces = state.take_pieces();
    ASSERT_EQ(pieces.size(), 2u);
    std::size_t faces = 0;
    for (const Flattened_patch& p : pieces) {
      ASSERT_TRUE(grid.laid_out_within(p, options.test));
      EXPECT_LE(p.faces.size(), 400u);
      const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
      if (rounds) EXPECT_GT(measure_piece_shape(view, p.uv).solidity, 0.9);
      faces += p.faces.size();
    }
    EXPECT_EQ(faces, 512u);
    std::vector<std::size_t> patch(grid.mesh.number_of_faces());
    EXPECT_EQ(label_patches(grid.mesh, grid.seams, CGAL::make_property_map(patch)), 2u);
    // The new seam keeps the old one's ends and follows the chord between them, one edge off
    // at most.
    if (rounds) {
      EXPECT_NEAR(grid.seam_length(), 6 * std::sqrt(2.0) / 16 + 10.0 / 16, 1e-12);
      for (Edge_index e : grid.mesh.edges()) {
        if (!grid.seams[e]) continue;
        for (int k = 0; k < 2; ++k) {
          const Point_3& x = grid.mesh.point(grid.mesh.vertex(e, k));
          EXPECT_LE(std::abs(x.y() - (0.5 + 0.375 * x.x())), 1.0 / 16 + 1e-12);
        }
      }
      for (Vertex_index v : grid.mesh.vertices()) {
        const Point_3& x = grid.mesh.point(v);
        if ((x.x() == 0 && x.y() == 0.5) || (x.x() == 1 && x.y() == 0.875)) EXPECT_TRUE(grid.seam_vertices[v]);
      }
    } else {
      EXPECT_NEAR(grid.seam_length(), before, 1e-12);
    }
  }
}

// A tooth: one triangle of the upper half of the grid that belongs to the lower half sticks
// into the upper half. Moving it back replaces its two seam edges by one; the seam is then the
// straight line across the grid, and both pieces still pass with the layouts they have. A hard
// seam stays where it is.
TEST(OutlineTeeth, ATriangleStickingIntoItsNeighbourMovesAcross) {
  for (const bool hard_tooth : {false, true}) {
    SCOPED_TRACE(hard_tooth);
    // Cell (3, 4) lies just above the middle; its lower-right triangle (t = 0) is below's.
    Grid_pieces grid(8, 2, [](int i, int j, int t) { return j >= 4 && !(i == 3 && j == 4 && t == 0) ? 1 : 0; });
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    if (hard_tooth)
      for (Edge_index e : grid.shared(0, 1))
        hard[e] = true;
    const double before = grid.seam_length();
    EXPECT_NEAR(before, 1 - 1.0 / 8 + std::sqrt(2.0) / 8 + 1.0 / 8, 1e-12);
    std::vector<Flattened_patch> pieces = grid.pieces;
    const Outline_teeth_result result =
        move_outline_teeth(grid.mesh, grid.seams, grid.seam_vertices, hard, pieces);
    EXPECT_EQ(result.teeth, hard_tooth ? 0u : 1u);
    EXPECT_EQ(result.moved, hard_tooth ? 0u : 1u);
    EXPECT_NEAR(result.seam_length_before, before, 1e-12);
    EXPECT_NEAR(result.seam_length_after, hard_tooth ? before : 1.0, 1e-12);
    EXPECT_NEAR(grid.seam_length(), result.seam_length_after, 1e-12);
    ASSERT_EQ(pieces.size(), 2u);
    for (const Flattened_patch& p : pieces) {
      EXPECT_EQ(p.faces.size(), hard_tooth ? (p.faces.front() == Face_index(0) ? 65u : 63u) : 64u);
      const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, p.faces);
      ASSERT_TRUE(view.is_disc());
      ASSERT_EQ(view.number_of_wedges(), p.uv.size());
      for (std::size_t f = 0; f < view.number_of_faces(); ++f) EXPECT_EQ(view.wedges(f), p.corner_wedges[f]);
      Developability_result measured;
      measured.uv = p.uv;
      measure_flattening(view, Patch_geometry(view), {}, measured);
      EXPECT_TRUE(measured.passes);
      EXPECT_NEAR(p.area, 0.5 + (hard_tooth ? (p.faces.front() == Face_index(0) ? 1.0 : -1.0) / 128 : 0.0), 1e-12);
    }
  }
}

// A spike of two triangles of the lower piece, round a middle vertex c of the base line y = 0,
// reaches up to v = (0, 1) into the upper piece: v's two seam edges meet at 53°. The
// neighbour takes the fan, and the seam, 1.5 + 2 × √1.25 + 1.5 long through v, becomes the
// straight line y = 0 (4 long). The fan's far corner c lies on no outline of the upper piece:
// its place comes from the lower piece's layout. Only triangles move without fans, and no fan
// moves wider than max_fan_angle, nor where it would leave the losing piece under keep_area.
// (The upper piece's own fans at the spike's foot, two faces each, meet at 117°: under 1.5
// rad they stay.)
struct Spike_pieces : Labelled_pieces {
  Spike_pieces() {
    std::map<std::pair<int, int>, Vertex_index> v;  // tenths
    auto at = [&](int x, int y) {
      auto [it, added] = v.try_emplace({x, y});
      if (added) it->second = mesh.add_vertex(Point_3(x / 10.0, y / 10.0, 0));
      return it->second;
    };
    auto face = [&](std::pair<int, int> a, std::pair<int, int> b, std::pair<int, int> c, int l) {
      mesh.add_face(at(a.first, a.second), at(b.first, b.second), at(c.first, c.second));
      label.push_back(l);
    };
    const std::pair<int, int> a{-5, 0}, c{0, 0}, b{5, 0}, tip{0, 10};
    face({-20, -10}, {20, -10}, c, 0);
    face({20, -10}, {20, 0}, b, 0);
    face({20, -10}, b, c, 0);
    face({-20, -10}, c, a, 0);
    face({-20, -10}, a, {-20, 0}, 0);
    face(a, c, tip, 0);  // the spike
    face(c, b, tip, 0);
    const std::pair<int, int> p{-10, 10}, q{10, 10};
    face({-20, 0}, a, p, 1);
    face(a, tip, p, 1);
    face({-20, 0}, p, {-20, 20}, 1);
    face({-20, 20}, p, {0, 20}, 1);
    face(p, tip, {0, 20}, 1);
    face({0, 20}, tip, q, 1);
    face({0, 20}, q, {20, 20}, 1);
    face(tip, b, q, 1);
    face(b, {20, 0}, q, 1);
    face(q, {20, 0}, {20, 20}, 1);
    cut(2);
  }
};

TEST(OutlineTeeth, AFanOfTwoTrianglesMovesAcrossWhereFansAreAsked) {
  struct Case {
    std::size_t fan_faces;
    double fan_angle;
    double keep_area;
    bool moves;
  };
  // The lower piece's area is 4.5 with the spike; keeping 4.5 keeps the spike on it.
  for (const Case c : {Case{2, 1.5, 0, true}, Case{1, 1.5, 0, false}, Case{3, 0.9, 0, false}, Case{3, 1.5, 4.5, false},
                       Case{3, 1.5, 4, true}}) {
    SCOPED_TRACE(testing::Message() << c.fan_faces << " faces, " << c.fan_angle << " rad, keep " << c.keep_area);
    Spike_pieces spike;
    const auto hard = spike.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    const double before = spike.seam_length();
    ASSERT_NEAR(before, 3 + 2 * std::sqrt(1.25), 1e-12);
    Outline_teeth_options options;
    options.max_fan_faces = c.fan_faces;
    options.max_fan_angle = c.fan_angle;
    options.keep_area = c.keep_area;
    std::vector<Flattened_patch> pieces = spike.pieces;
    const Outline_teeth_result result =
        move_outline_teeth(spike.mesh, spike.seams, spike.seam_vertices, hard, pieces, options);
    EXPECT_EQ(result.teeth, c.fan_faces > 1 && c.fan_angle > 1 ? 1u : 0u);
    EXPECT_EQ(result.moved, c.moves ? 1u : 0u);
    EXPECT_NEAR(spike.seam_length(), c.moves ? 4.0 : before, 1e-12);
    ASSERT_EQ(pieces.size(), 2u);
    std::size_t faces = 0;
    for (const Flattened_patch& p : pieces) {
      EXPECT_TRUE(spike.laid_out_within(p, options.test));
      faces += p.faces.size();
    }
    EXPECT_EQ(faces, 17u);
    // The upper piece (the one with the top corners) holds the spike once it moved.
    const Flattened_patch& upper = pieces[0].area > pieces[1].area ? pieces[0] : pieces[1];
    EXPECT_NEAR(upper.area, 8 - (c.moves ? 0.0 : 0.5), 1e-12);
  }
}

// The final flattening's last step moves the spike too, and reports it; without re-weighting
// rounds it looks for no teeth.
TEST(FinalFlattening, TheTeethLeftAtTheEndMoveAcross) {
  for (const std::size_t rounds : {std::size_t{4}, std::size_t{0}}) {
    SCOPED_TRACE(testing::Message() << rounds << " rounds");
    Spike_pieces spike;
    const auto hard = spike.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    Final_flattening_options options;
    options.teeth_reweight_rounds = rounds;
    options.teeth_fan_angle = 1.5;  // the spike's tip, not its foot (Spike_pieces)
    Final_flattening_result result;
    const std::size_t moved =
        move_final_outline_teeth(spike.mesh, spike.seams, spike.seam_vertices, hard, spike.pieces, options, result);
    EXPECT_EQ(moved, rounds ? 1u : 0u);
    EXPECT_EQ(result.moved_teeth, moved);
    EXPECT_EQ(result.teeth, rounds ? 1u : 0u);
    EXPECT_EQ(result.teeth_given_back, 0u);
    EXPECT_NEAR(spike.seam_length(), rounds ? 4.0 : 3 + 2 * std::sqrt(1.25), 1e-12);
    const Pattern_check check = check_patterns(spike.mesh, spike.seams, spike.seam_vertices, spike.pieces);
    EXPECT_EQ(check.flipped_faces, 0u);
    EXPECT_EQ(check.self_overlapping_pieces, 0u);
    EXPECT_LE(check.worst_seam_mismatch, options.max_mismatch);
    if (rounds) EXPECT_LE(result.worst_mismatch_after, options.max_mismatch);
  }
}

// A layout 15 % too large every way (each face 32 % too large, over 2h): reuse_layout() does
// not relax it by default, and with re-weighting rounds relaxes it on to one that passes.
TEST(LayoutReuse, ALayoutFarPastHIsRelaxedOnlyWhenAskedToGoOnUntilItPasses) {
  Grid_pieces grid(8, 2, [](int, int j, int) { return j < 4 ? 0 : 1; });
  Flattened_patch scaled = grid.pieces[0];
  for (Eigen::Vector2d& x : scaled.uv) x *= 1.15;
  const Patch_view view(grid.mesh, grid.seams, grid.seam_vertices, scaled.faces);
  for (const std::size_t rounds : {std::size_t{0}, std::size_t{4}}) {
    SCOPED_TRACE(testing::Message() << rounds << " rounds");
    internal::Layout_reuse_options options;
    options.reweight_rounds = rounds;
    if (rounds) options.relax_from = 8;
    Developability_result test;
    const bool reused = internal::reuse_layout(grid.mesh, grid.seams, grid.seam_vertices, view, scaled, options, test);
    EXPECT_EQ(reused, rounds > 0);
    if (rounds) {
      EXPECT_TRUE(test.passes);
      EXPECT_LE(test.delta, options.test.threshold);
    } else {
      EXPECT_NEAR(test.delta, 1.15 * 1.15 - 1, 1e-9);
    }
  }
}

// Unit cells (i, j) of a width × height grid in the plane, two triangles each, where
// label_of(i, j) ≥ 0: the label of both; cut into pieces by label.
struct Cell_pieces : Labelled_pieces {
  Cell_pieces(int width, int height, int count, const std::function<int(int, int)>& label_of) {
    std::map<std::pair<int, int>, Vertex_index> v;
    auto at = [&](int i, int j) {
      auto [it, added] = v.try_emplace({i, j});
      if (added) it->second = mesh.add_vertex(Point_3(i, j, 0));
      return it->second;
    };
    for (int j = 0; j < height; ++j)
      for (int i = 0; i < width; ++i) {
        const int l = label_of(i, j);
        if (l < 0) continue;
        mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        label.push_back(l);
        label.push_back(l);
      }
    cut(count);
  }
  // The seam edges, and whether each runs along x = `x`.
  std::vector<Edge_index> seam_edges() const {
    std::vector<Edge_index> out;
    for (Edge_index e : mesh.edges())
      if (seams[e]) out.push_back(e);
    return out;
  }
  bool along_x(Edge_index e, double x) const {
    return mesh.point(mesh.vertex(e, 0)).x() == x && mesh.point(mesh.vertex(e, 1)).x() == x;
  }
};

TEST(PieceSplitting, ADumbbellIsCutAtItsNeck) {
  // Two 8 × 8 lobes joined by a neck 8 long and 2 wide: solidity 144 / 192, one piece.
  Cell_pieces dumbbell(24, 8, 1, [](int i, int j) { return i < 8 || i >= 16 || (j >= 3 && j < 5) ? 0 : -1; });
  const auto hard = dumbbell.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  ASSERT_EQ(dumbbell.pieces.size(), 1u);
  EXPECT_TRUE(dumbbell.seam_edges().empty());
  std::vector<Flattened_patch> pieces = dumbbell.pieces;
  const Piece_splitting_result result =
      split_pieces_at_necks(dumbbell.mesh, dumbbell.seams, dumbbell.seam_vertices, hard, pieces, Arap_tester{});
  // The cut runs across the neck where it meets a lobe, and the lobe comes off whole; the
  // rest (quality 0.69) is cut again where the neck meets the other lobe: two 8 × 8 lobes and
  // the 8 × 2 neck, all rectangles. No neighbour: no exchange.
  EXPECT_EQ(result.split, 2u);
  EXPECT_EQ(result.exchanged, 0u);
  EXPECT_EQ(result.tried, 2u);
  ASSERT_EQ(pieces.size(), 3u);
  const std::vector<Edge_index> cut = dumbbell.seam_edges();
  ASSERT_EQ(cut.size(), 4u);
  for (Edge_index e : cut) EXPECT_TRUE(dumbbell.along_x(e, 8) || dumbbell.along_x(e, 16));
  EXPECT_NEAR(result.seam_length_added, 4, 1e-12);
  std::multiset<std::size_t> sizes;
  for (const Flattened_patch& p : pieces) {
    EXPECT_TRUE(dumbbell.laid_out_within(p, {}));
    sizes.insert(p.faces.size());
  }
  EXPECT_EQ(sizes, (std::multiset<std::size_t>{32, 128, 128}));

  // Convex pieces are left alone.
  std::vector<Flattened_patch> again = pieces;
  const Piece_splitting_result second =
      split_pieces_at_necks(dumbbell.mesh, dumbbell.seams, dumbbell.seam_vertices, hard, again, Arap_tester{});
  EXPECT_EQ(second.tried, 0u);
  EXPECT_EQ(again.size(), 3u);
}

TEST(PieceSplitting, AnArmRoundANeighbourGoesToIt) {
  // A 16 × 8 grid: piece 0 an L, the right half and an arm one cell high along the top of the
  // left half; piece 1 the rest of the left half, under the arm.
  const auto label = [](int i, int j) { return i >= 8 || j == 7 ? 0 : 1; };
  for (const bool hard_seam : {false, true}) {
    SCOPED_TRACE(hard_seam);
    Cell_pieces grid(16, 8, 2, label);
    const auto hard = grid.mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    if (hard_seam)
      for (Edge_index e : grid.shared(0, 1)) hard[e] = true;
    std::vector<Flattened_patch> pieces = grid.pieces;
    Piece_splitting_options options;
    if (hard_seam) options.min_gain = 1;  // no cut on its own
    const Piece_splitting_result result =
        split_pieces_at_necks(grid.mesh, grid.seams, grid.seam_vertices, hard, pieces, Arap_tester{}, options);
    ASSERT_EQ(pieces.size(), 2u);
    if (hard_seam) {  // the arm may not cross the hard seam to the piece under it
      EXPECT_EQ(result.split + result.exchanged, 0u);
      EXPECT_EQ(std::max(pieces[0].faces.size(), pieces[1].faces.size()), 144u);
      continue;
    }
    // The two halves, each an 8 × 8 square, sewn along x = 8.
    EXPECT_EQ(result.exchanged, 1u);
    EXPECT_EQ(result.split, 0u);
    EXPECT_GE(result.tests, 1u);
    // The cut across the arm's root (1) in, the seam under the arm (8) out: 15 → 8.
    EXPECT_NEAR(result.seam_length_added, -7, 1e-12);
    const std::vector<Edge_index> seam = grid.seam_edges();
    EXPECT_EQ(seam.size(), 8u);
    for (Edge_index e : seam) EXPECT_TRUE(grid.along_x(e, 8));
    for (const Flattened_patch& p : pieces) {
      EXPECT_EQ(p.faces.size(), 128u);
      EXPECT_NEAR(p.area, 64, 1e-9);
      EXPECT_TRUE(grid.laid_out_within(p, {}));
    }
  }
}

TEST(SeamGraph, SegmentsFromAnEdgeListMatchAFullScan) {
  Prepared_mesh m = load_mesh(test::data_path("stuffedtoy.obj"));
  generate_structural_seams(m);
  const auto seams = m.mesh.property_map<Edge_index, bool>("e:seam").first;
  std::vector<Edge_index> list;
  for (Edge_index e : m.mesh.edges())
    if (seams[e]) list.push_back(e);
  std::reverse(list.begin(), list.end());  // any order
  const auto a = extract_seam_segments(m.mesh, seams);
  const auto b = extract_seam_segments(m.mesh, seams, list);
  ASSERT_EQ(a.size(), b.size());
  std::size_t edges = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].halfedges, b[k].halfedges);
    edges += a[k].halfedges.size();
    // A segment runs between junctions: its inner vertices have seam valence 2.
    const auto valence = seam_valence(m.mesh, seams);
    for (std::size_t i = 0; i + 1 < a[k].halfedges.size(); ++i)
      EXPECT_EQ(valence[m.mesh.target(a[k].halfedges[i])], 2u);
  }
  EXPECT_EQ(edges, list.size());
}

namespace {

// An 8 × 8 flat grid with a dart: a slit along row 4 from the outline at (0, 4) to its tip at
// (4, 4), laid out flat with the slit's upper side lifted by `lift` from column `from` to the
// outline (the columns nearer the tip lie on the lower side: there the sides touch).
struct Slit_grid {
  Surface_mesh mesh;
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  std::vector<Edge_index> slit;  // from the tip
  Slit_grid() {
    CGAL::make_grid(8, 8, mesh, [](std::size_t i, std::size_t j) { return Point_3(double(i), double(j), 0); }, true);
    seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
    seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
    const auto at = [&](int i, int j) {
      for (Vertex_index v : mesh.vertices())
        if (mesh.point(v) == Point_3(i, j, 0)) return v;
      return Vertex_index();
    };
    for (int i = 4; i > 0; --i) {
      const Edge_index e = mesh.edge(mesh.halfedge(at(i, 4), at(i - 1, 4)));
      set_seam(mesh, seams, seam_vertices, e, true);
      slit.push_back(e);
    }
  }
  Patch_view view() const {
    return Patch_view(mesh, seams, seam_vertices, std::vector<Face_index>(mesh.faces().begin(), mesh.faces().end()));
  }
  std::vector<Eigen::Vector2d> layout(const Patch_view& v, double lift, double from) const {
    std::vector<Eigen::Vector2d> uv(v.number_of_wedges());
    for (std::size_t f = 0; f < v.number_of_faces(); ++f) {
      const Point_3 c = CGAL::centroid(v.point(v.wedges(f)[0]), v.point(v.wedges(f)[1]), v.point(v.wedges(f)[2]));
      for (int k = 0; k < 3; ++k) {
        const Point_3& p = v.point(v.wedges(f)[k]);
        const bool lifted = c.y() > 4 && p.y() == 4 && p.x() <= from;
        uv[v.wedges(f)[k]] = Eigen::Vector2d(p.x(), p.y() + (lifted ? lift : 0.0));
      }
    }
    return uv;
  }
};

}  // namespace

TEST(ScrapAbsorption, ADartWhoseSidesTouchIsFoundFromItsTip) {
  const Slit_grid grid;
  const Patch_view view = grid.view();
  ASSERT_TRUE(view.is_disc());
  // Laid flat, the dart's two sides lie on each other: all of it crosses.
  const std::vector<internal::Crossing_dart> flat = internal::crossing_darts(view, grid.layout(view, 0, 0));
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_TRUE(flat[0].from_tip);
  EXPECT_EQ(flat[0].edges, grid.slit);
  EXPECT_EQ(flat[0].crossing.front(), 0u);
  EXPECT_EQ(flat[0].crossing.back(), 3u);
  // Sewing it from the tip through its last crossing edge is sewing it whole: one closure.
  const auto flat_closures = internal::crossing_dart_closures(flat);
  ASSERT_EQ(flat_closures.size(), 1u);
  std::vector<Edge_index> whole = grid.slit;
  std::sort(whole.begin(), whole.end());
  EXPECT_EQ(flat_closures[0], whole);
  // Opened from column 2 to the outline, the sides touch only near the tip (the edges from
  // (4, 4) to (2, 4)): the dart whole, then its first two edges.
  const std::vector<internal::Crossing_dart> near_tip = internal::crossing_darts(view, grid.layout(view, 0.5, 2));
  ASSERT_EQ(near_tip.size(), 1u);
  EXPECT_EQ(near_tip[0].crossing.back(), 1u);
  const auto closures = internal::crossing_dart_closures(near_tip);
  ASSERT_EQ(closures.size(), 2u);
  EXPECT_EQ(closures[0], whole);
  std::vector<Edge_index> tip_part(grid.slit.begin(), grid.slit.begin() + 2);
  std::sort(tip_part.begin(), tip_part.end());
  EXPECT_EQ(closures[1], tip_part);
  // Open all the way to the tip, nothing crosses.
  EXPECT_TRUE(internal::crossing_darts(view, grid.layout(view, 0.5, 3)).empty());
}
