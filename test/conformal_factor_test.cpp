// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/conformal_factor.h>
#include <plushseg/curvature.h>
#include <plushseg/internal/cotangent_laplacian.h>
#include <plushseg/mesh_preparation.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

using namespace plushseg;

namespace {

std::vector<double> conformal_factor(const Surface_mesh& mesh) {
  std::vector<double> phi(mesh.number_of_vertices());
  compute_conformal_factor(mesh, CGAL::make_property_map(phi));
  return phi;
}

// Vertices within `rings` edges of v, excluding v.
std::set<Vertex_index> ring(const Surface_mesh& mesh, Vertex_index v, int rings) {
  std::set<Vertex_index> seen{v}, frontier{v};
  for (int r = 0; r < rings; ++r) {
    std::set<Vertex_index> next;
    for (Vertex_index u : frontier)
      for (Vertex_index w : CGAL::vertices_around_target(mesh.halfedge(u), mesh))
        if (seen.insert(w).second) next.insert(w);
    frontier = next;
  }
  seen.erase(v);
  return seen;
}

}  // namespace

TEST(ConformalFactor, IsConstantOnASphere) {
  // A sphere already has uniform curvature: no scaling is needed anywhere.
  const Surface_mesh sphere = test::icosphere(1.7, 4);
  const std::vector<double> phi = conformal_factor(sphere);
  for (double x : phi) EXPECT_NEAR(x, 0.0, 2e-5);
  // Its variation is rounding-level: no vertex stands out as an extremum.
  EXPECT_TRUE(find_conformal_extrema(sphere, CGAL::make_property_map(phi)).empty());
  // The data sphere, triangulated irregularly, too.
  const Prepared_mesh m = load_mesh(test::data_path("sphere966.off"));
  for (double x : conformal_factor(m.mesh)) EXPECT_NEAR(x, 0.0, 5e-4);
}

TEST(ConformalFactor, SolvesTheCurvatureEquationWithZeroMean) {
  const Prepared_mesh m = load_mesh(test::data_path("triceratops.off"));
  const Surface_mesh& mesh = m.mesh;
  const std::vector<double> phi = conformal_factor(mesh);
  const auto g = internal::compute_cotangent_geometry(mesh, mesh.points());
  std::vector<double> defect(mesh.number_of_vertices());
  compute_angle_defect(mesh, CGAL::make_property_map(defect));
  const double total_k = std::accumulate(defect.begin(), defect.end(), 0.0);
  double weighted_mean = 0, worst = 0, scale = 0;
  const Eigen::SparseMatrix<double> L = internal::cotangent_laplacian(g);
  Eigen::VectorXd x(phi.size());
  for (std::size_t i = 0; i < phi.size(); ++i) x[i] = phi[i];
  const Eigen::VectorXd lx = L * x;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    weighted_mean += g.mixed_area[i] * phi[i];
    const double target = g.mixed_area[i] * total_k / g.total_area;
    worst = std::max(worst, std::abs(lx[i] - (target - defect[i])));
    scale = std::max(scale, std::abs(defect[i]));
  }
  EXPECT_NEAR(weighted_mean, 0.0, 1e-10);
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(ConformalFactor, SolvesASliverBesideALargeComponent) {
  // Found by fuzzing: next to a large sphere, a sliver triangle's mass shift (scaled by the
  // total area) is lost in round-off against its cotangent weight of ~2600, and the shifted
  // Laplacian has a zero pivot. The solver then fixes one vertex per component instead.
  Surface_mesh mesh = test::icosphere(10.0, 3);
  const Vertex_index a = mesh.add_vertex(Point_3(-0.45206, -0.0262638, 0.0157332));
  const Vertex_index b = mesh.add_vertex(Point_3(0.467675, -0.0161544, -0.0185318));
  const Vertex_index c = mesh.add_vertex(Point_3(0.474025, -0.0162202, -0.0188821));
  mesh.add_face(a, b, c);
  const auto g = internal::compute_cotangent_geometry(mesh, mesh.points());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> shifted(internal::cotangent_laplacian(g, 1e-9 / g.total_area));
  ASSERT_NE(shifted.info(), Eigen::Success) << "the case no longer shows the round-off";

  const std::vector<double> phi = conformal_factor(mesh);
  for (Vertex_index v : mesh.vertices())
    if (v != a && v != b && v != c) EXPECT_NEAR(phi[v], 0.0, 2e-4);
  // The triangle alone: boundary defects π − angle, mean zero, L φ = K_target − K.
  const double sliver_area = g.mixed_area[a] + g.mixed_area[b] + g.mixed_area[c];
  EXPECT_NEAR(g.mixed_area[a] * phi[a] + g.mixed_area[b] * phi[b] + g.mixed_area[c] * phi[c], 0.0, 1e-9);
  Eigen::VectorXd x(static_cast<Eigen::Index>(phi.size()));
  for (std::size_t i = 0; i < phi.size(); ++i) x[static_cast<Eigen::Index>(i)] = phi[i];
  const Eigen::VectorXd lx = internal::cotangent_laplacian(g) * x;
  const double budget = 3 * M_PI - (g.angle_sum[a] + g.angle_sum[b] + g.angle_sum[c]);
  for (Vertex_index v : {a, b, c}) {
    const double target = g.mixed_area[v] * budget / sliver_area - (M_PI - g.angle_sum[v]);
    EXPECT_NEAR(lx[static_cast<Eigen::Index>(v)], target, 1e-6 * M_PI);
  }
}

TEST(ConformalFactor, DoesNotDependOnScale) {
  Surface_mesh a = test::capsule(0.2, 0.5);
  Surface_mesh b = a;
  for (Vertex_index v : b.vertices()) b.point(v) = CGAL::ORIGIN + (b.point(v) - CGAL::ORIGIN) * 1000.0;
  const std::vector<double> pa = conformal_factor(a), pb = conformal_factor(b);
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_NEAR(pa[i], pb[i], 1e-8);
}

TEST(ConformalFactor, ExtremaOfACapsuleAreItsTips) {
  const Surface_mesh capsule = test::capsule(0.15, 0.6);
  const std::vector<double> phi = conformal_factor(capsule);
  const auto extrema = find_conformal_extrema(capsule, CGAL::make_property_map(phi));
  ASSERT_GE(extrema.size(), 2u);
  // The two strongest extrema are the two ends, where the curvature is concentrated.
  EXPECT_NEAR(std::abs(capsule.point(extrema[0]).x()), 0.75, 1e-9);
  EXPECT_NEAR(std::abs(capsule.point(extrema[1]).x()), 0.75, 1e-9);
  EXPECT_LT(capsule.point(extrema[0]).x() * capsule.point(extrema[1]).x(), 0);
}

TEST(ConformalFactor, ExtremaAreStrictTwoRingExtremaSortedAndBounded) {
  for (const char* name : {"triceratops.off", "bear.off", "stuffedtoy.obj", "elephant.off"}) {
    const Prepared_mesh m = load_mesh(test::data_path(name));
    const Surface_mesh& mesh = m.mesh;
    const std::vector<double> phi = conformal_factor(mesh);
    const auto extrema = find_conformal_extrema(mesh, CGAL::make_property_map(phi));
    const std::size_t bound =
        static_cast<std::size_t>(std::floor(std::sqrt(double(mesh.number_of_vertices()))));
    EXPECT_LE(extrema.size(), bound) << name;
    EXPECT_GE(extrema.size(), 4u) << name;
    for (std::size_t k = 0; k < extrema.size(); ++k) {
      const Vertex_index v = extrema[k];
      bool is_max = true, is_min = true;
      for (Vertex_index w : ring(mesh, v, 2)) {
        is_max = is_max && phi[v] > phi[w];
        is_min = is_min && phi[v] < phi[w];
      }
      EXPECT_TRUE(is_max || is_min) << name << " extremum " << k;
      if (k > 0) EXPECT_GE(std::abs(phi[extrema[k - 1]]), std::abs(phi[v])) << name;
    }
    Extrema_options few;
    few.max_count = 3;
    const auto top = find_conformal_extrema(mesh, CGAL::make_property_map(phi), few);
    ASSERT_EQ(top.size(), 3u);
    EXPECT_TRUE(std::equal(top.begin(), top.end(), extrema.begin())) << name;
  }
}

TEST(ConformalFactor, HandlesSeveralComponents) {
  // Two spheres of different size: each is a sphere, so φ ≈ 0 on both (each component gets
  // its own curvature budget).
  Surface_mesh two = test::icosphere(1.0, 3);
  const Surface_mesh other = test::icosphere(0.3, 3, Point_3(5, 0, 0));
  two.join(other);
  for (double x : conformal_factor(two)) EXPECT_NEAR(x, 0.0, 5e-3);
}
