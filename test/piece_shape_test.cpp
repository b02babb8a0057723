// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg/piece_shape.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace plushseg;

namespace {

// A flat piece: the cells of a grid of `step`-sized squares (two triangles each) whose centres
// `inside` keeps, as a mesh of its own (its border is the outline), laid out as it lies.
struct Flat_piece {
  Surface_mesh mesh;
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  std::vector<Eigen::Vector2d> uv;

  Flat_piece(double width, double height, double step, const std::function<bool(double, double)>& inside) {
    const int nx = static_cast<int>(std::lround(width / step)), ny = static_cast<int>(std::lround(height / step));
    std::vector<Vertex_index> grid((nx + 1) * (ny + 1));
    auto at = [&](int i, int j) -> Vertex_index {
      Vertex_index& v = grid[j * (nx + 1) + i];
      if (v == Vertex_index()) v = mesh.add_vertex(Point_3(i * step, j * step, 0));
      return v;
    };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (!inside((i + 0.5) * step, (j + 0.5) * step)) continue;
        mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
    seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  }
  Patch_view view() const {
    return Patch_view(mesh, seams, seam_vertices, std::vector<Face_index>(mesh.faces().begin(), mesh.faces().end()));
  }
  // The layout: every wedge where its vertex lies.
  std::vector<Eigen::Vector2d> layout() const {
    const Patch_view v = view();
    std::vector<Eigen::Vector2d> out;
    for (std::size_t w = 0; w < v.number_of_wedges(); ++w) out.emplace_back(v.point(w).x(), v.point(w).y());
    return out;
  }
  Piece_shape shape() const {
    return measure_piece_shape(view(), layout(), std::numeric_limits<double>::infinity(), true);
  }
};

}  // namespace

static_assert(is_piece_shape_policy_v<Compact_shape>);
static_assert(is_piece_shape_policy_v<Any_shape>);
static_assert(!is_piece_shape_policy_v<int>);

TEST(PieceShape, ASquareIsConvexWithAStraightOutline) {
  const Flat_piece square(1, 1, 0.125, [](double, double) { return true; });
  const Piece_shape s = square.shape();
  EXPECT_NEAR(s.area, 1, 1e-12);
  EXPECT_NEAR(s.hull_area, 1, 1e-12);
  EXPECT_NEAR(s.outline, 4, 1e-12);
  EXPECT_NEAR(s.hull_perimeter, 4, 1e-12);
  EXPECT_NEAR(s.solidity, 1, 1e-12);
  EXPECT_NEAR(s.outline_ratio, 1, 1e-12);
  EXPECT_TRUE(std::isinf(s.narrowest));  // no two sides face each other closely
  EXPECT_NEAR(s.width, 1, 1e-12);        // the inscribed circle touches all four sides
}

// The evaluator's closed form (../shared/tools/eval_patterns.py --self-test): an L of three
// unit squares has hull area 3.5, hull perimeter 6 + √2 and outline 8.
TEST(PieceShape, AnLOfThreeSquaresHasTheEvaluatorsFigures) {
  const Flat_piece l(2, 2, 0.25, [](double x, double y) { return x < 1 || y < 1; });
  const Piece_shape s = l.shape();
  EXPECT_NEAR(s.solidity, 3 / 3.5, 1e-12);
  EXPECT_NEAR(s.outline_ratio, 8 / (6 + std::sqrt(2.0)), 1e-12);
  // The largest circle sits in the corner, centred on the diagonal where its distance to the
  // outer sides, c, equals that to the inner corner, √2 (1 − c): found to the grid's spacing.
  const double c = std::sqrt(2.0) / (1 + std::sqrt(2.0));
  EXPECT_LE(s.width, 2 * c + 1e-12);
  EXPECT_GT(s.width, 2 * c - 0.125);
}

TEST(PieceShape, AStripIsAsNarrowAsItIsWideAndANeckIsFound) {
  const Flat_piece strip(10, 0.5, 0.125, [](double, double) { return true; });
  const Piece_shape s = strip.shape();
  EXPECT_NEAR(s.narrowest, 0.5, 1e-12);
  EXPECT_NEAR(s.width, 0.5, 1e-12);
  EXPECT_NEAR(s.solidity, 1, 1e-12);
  // Two 3 × 3 lobes joined by a neck 0.5 wide and 2 long.
  const Flat_piece dumbbell(8, 3, 0.125, [](double x, double y) {
    return x < 3 || x > 5 || (y > 1.25 && y < 1.75);
  });
  const Piece_shape d = dumbbell.shape();
  EXPECT_NEAR(d.narrowest, 0.5, 1e-12);
  EXPECT_NEAR(d.width, 3, 1e-12);
  EXPECT_NEAR(d.solidity, (18 + 1) / 24.0, 1e-12);
  // Only widths under a bound are looked for: the same neck, or none.
  std::vector<Eigen::Vector2d> outline;
  const Patch_view view = dumbbell.view();
  const std::vector<Eigen::Vector2d> uv = dumbbell.layout();
  for (Halfedge_index h : view.boundary_loops().front()) outline.push_back(uv[view.wedge_at_source(h)]);
  EXPECT_NEAR(narrowest_width(outline, 4, 0, 0.6), 0.5, 1e-12);
  EXPECT_TRUE(std::isinf(narrowest_width(outline, 4, 0, 0.4)));
}

// The two sides of a slot face each other across a gap outside the piece: a notch, not a neck.
// What is narrow is the bridge the slot leaves above it (1 wide); the prongs beside it (1.375
// wide, 2 long) are too short to be strips.
TEST(PieceShape, TheSidesOfASlotAreNoNeck) {
  const Flat_piece slotted(3, 3, 0.125, [](double x, double y) { return !(x > 1.375 && x < 1.625 && y < 2); });
  const Piece_shape s = slotted.shape();
  EXPECT_NEAR(s.narrowest, 1.0, 1e-12);  // the bridge, not the slot's 0.25
  EXPECT_NEAR(s.outline, 12 - 0.25 + 2 + 0.25 + 2, 1e-12);  // the slot's sides and end
  EXPECT_GT(s.outline_ratio, 1.3);
}

// A point sharper than 2 asin(1/4) ≈ 29° is narrow near its tip, a blunter corner is not; and
// steps of the outline shorter than `min_apart` along it never count.
TEST(PieceShape, SharpPointsAreNarrowBluntCornersAndShortStepsAreNot) {
  auto wedge = [](double degrees) {
    const double a = degrees * M_PI / 180;
    std::vector<Eigen::Vector2d> outline;
    for (int i = 10; i > 0; --i) outline.emplace_back(i * std::cos(a / 2), i * std::sin(a / 2));
    outline.emplace_back(0, 0);
    for (int i = 1; i <= 10; ++i) outline.emplace_back(i * std::cos(a / 2), -i * std::sin(a / 2));
    return outline;
  };
  EXPECT_LT(narrowest_width(wedge(20)), 1.0);
  EXPECT_TRUE(std::isinf(narrowest_width(wedge(60))));
  EXPECT_TRUE(std::isinf(narrowest_width(wedge(20), 4, 100)));
}

TEST(PieceShape, SummariesWeighPiecesByArea) {
  Piece_shape convex, spiky;
  spiky.solidity = 0.4;
  spiky.outline_ratio = 1.6;
  spiky.narrowest = 0.2;
  spiky.width = 0.5;
  convex.width = 2;
  const Piece_shape_summary s = summarize_piece_shapes({convex, spiky}, {3.0, 1.0});
  EXPECT_NEAR(s.solidity_mean, (3 * 1.0 + 0.4) / 4, 1e-12);
  EXPECT_NEAR(s.outline_ratio_mean, (3 * 1.0 + 1.6) / 4, 1e-12);
  EXPECT_EQ(s.spiky_pieces, 1u);
  EXPECT_NEAR(s.spiky_area_share, 0.25, 1e-12);
  EXPECT_NEAR(s.solidity_min, 0.4, 1e-12);
  EXPECT_NEAR(s.outline_ratio_max, 1.6, 1e-12);
  EXPECT_NEAR(s.narrowest, 0.2, 1e-12);
  EXPECT_NEAR(s.width_min, 0.5, 1e-12);
  EXPECT_THROW(summarize_piece_shapes({convex}, {1.0, 2.0}), Invalid_argument);
}

TEST(PieceShape, PoliciesJudgeQualityAndAcceptability) {
  Piece_shape l;
  l.solidity = 3 / 3.5;
  l.outline_ratio = 8 / (6 + std::sqrt(2.0));
  Piece_shape arm;
  arm.solidity = 0.45;
  arm.outline_ratio = 1.5;
  const Compact_shape compact;
  EXPECT_NEAR(compact.quality(Piece_shape{}), 1, 1e-12);
  EXPECT_NEAR(compact.quality(l), l.solidity / l.outline_ratio, 1e-12);
  EXPECT_LT(compact.quality(arm), compact.quality(l));
  EXPECT_TRUE(compact.acceptable(l));
  EXPECT_FALSE(compact.acceptable(arm));
  Compact_shape strict;
  strict.min_solidity = 0.9;
  EXPECT_FALSE(strict.acceptable(l));
  const Any_shape any;
  EXPECT_EQ(any.quality(arm), 1);
  EXPECT_TRUE(any.acceptable(arm));
}
