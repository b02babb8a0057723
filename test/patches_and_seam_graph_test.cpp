// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/patches.h>
#include <plushseg/seam_graph.h>

#include <gtest/gtest.h>

using namespace plushseg;

namespace {

// Marks the edges whose both ends satisfy `inside`.
template <class Predicate>
std::size_t mark(Surface_mesh& mesh, Surface_mesh::Property_map<Edge_index, bool> seams,
                 Predicate inside) {
  std::size_t n = 0;
  for (Edge_index e : mesh.edges())
    if (inside(mesh.point(mesh.vertex(e, 0))) && inside(mesh.point(mesh.vertex(e, 1)))) {
      seams[e] = true;
      ++n;
    }
  return n;
}

}  // namespace

TEST(Patches, AnEquatorCutsASphereInTwo) {
  Surface_mesh capsule = test::capsule(0.2, 0.5, 16, 10, 6);
  auto seams = capsule.add_property_map<Edge_index, bool>("e:seam", false).first;
  auto patch = capsule.add_property_map<Face_index, std::size_t>("f:patch", 0).first;
  EXPECT_EQ(label_patches(capsule, seams, patch), 1u);
  // The ring at x = 0 (the cylinder's middle ring).
  const std::size_t n = mark(capsule, seams, [](const Point_3& p) { return std::abs(p.x()) < 1e-9; });
  EXPECT_EQ(n, 16u);
  EXPECT_EQ(label_patches(capsule, seams, patch), 2u);
  for (Face_index f : capsule.faces()) {
    double x = 0;
    for (Vertex_index v : CGAL::vertices_around_face(capsule.halfedge(f), capsule)) x += capsule.point(v).x();
    EXPECT_EQ(patch[f], x < 0 ? patch[*capsule.faces().begin()] : 1 - patch[*capsule.faces().begin()]);
  }
  const auto segments = extract_seam_segments(capsule, seams);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_TRUE(segments[0].closed);
  EXPECT_EQ(segments[0].halfedges.size(), 16u);
  for (std::size_t k = 0; k < 16; ++k)  // consecutive and closing
    EXPECT_EQ(capsule.target(segments[0].halfedges[k]), capsule.source(segments[0].halfedges[(k + 1) % 16]));
}

TEST(SeamGraph, DartsAndJunctions) {
  Surface_mesh capsule = test::capsule(0.2, 0.5, 16, 10, 6);
  auto seams = capsule.add_property_map<Edge_index, bool>("e:seam", false).first;
  auto patch = capsule.add_property_map<Face_index, std::size_t>("f:patch", 0).first;
  // A dart: part of the middle ring, an open chain. It does not separate anything.
  mark(capsule, seams, [](const Point_3& p) { return std::abs(p.x()) < 1e-9 && p.y() > 0.05; });
  EXPECT_EQ(label_patches(capsule, seams, patch), 1u);
  auto valence = seam_valence(capsule, seams);
  int tips = 0;
  for (std::size_t d : valence) tips += d == 1;
  EXPECT_EQ(tips, 2);
  auto segments = extract_seam_segments(capsule, seams);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_FALSE(segments[0].closed);
  // Add a second ring: with the first it makes junction-free loops and a band between.
  mark(capsule, seams, [](const Point_3& p) { return std::abs(p.x() - 0.3) < 1e-9; });
  EXPECT_EQ(label_patches(capsule, seams, patch), 2u);
  segments = extract_seam_segments(capsule, seams);
  EXPECT_EQ(segments.size(), 2u);
}

// Paths of S that run side by side leave a sliver between them; it is merged into a neighbour
// across the removable seam it shares. A patch that is thick stays, and so do hard seams.
TEST(Patches, ASliverBetweenTwoSeamsIsMergedAcrossOne) {
  for (int hard_lines = 0; hard_lines < 3; ++hard_lines) {
    SCOPED_TRACE(hard_lines);
    Surface_mesh grid;
    CGAL::make_grid(20, 20, grid, [](std::size_t i, std::size_t j) { return Point_3(double(i), double(j), 0); }, true);
    auto seams = grid.add_property_map<Edge_index, bool>("e:seam", false).first;
    auto seam_vertices = grid.add_property_map<Vertex_index, bool>("v:seam", false).first;
    auto hard = grid.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    // Columns x = 5 and x = 6: a sliver one cell wide between two thick patches.
    mark(grid, seams, [](const Point_3& p) { return p.x() == 5; });
    mark(grid, seams, [](const Point_3& p) { return p.x() == 6; });
    if (hard_lines >= 1) mark(grid, hard, [](const Point_3& p) { return p.x() == 5; });
    if (hard_lines >= 2) mark(grid, hard, [](const Point_3& p) { return p.x() == 6; });
    update_seam_vertices(grid, seams, seam_vertices);
    std::vector<std::size_t> patch(grid.number_of_faces());
    ASSERT_EQ(label_patches(grid, seams, CGAL::make_property_map(patch)), 3u);
    const std::size_t removed = merge_sliver_patches(grid, seams, seam_vertices, hard);
    EXPECT_EQ(removed, hard_lines < 2 ? 20u : 0u);
    EXPECT_EQ(label_patches(grid, seams, CGAL::make_property_map(patch)), hard_lines < 2 ? 2u : 3u);
    std::size_t left = 0, right = 0;
    for (Edge_index e : grid.edges()) {
      if (!seams[e]) continue;
      const double x = grid.point(grid.vertex(e, 0)).x();
      (x == 5 ? left : right) += 1;
      EXPECT_TRUE(x == 5 || x == 6);
    }
    // The sliver shares as much with either side; the lower patch takes it, unless that seam
    // is hard.
    EXPECT_EQ(left, hard_lines == 0 ? 0u : 20u);
    EXPECT_EQ(right, hard_lines == 1 ? 0u : 20u);
    for (Vertex_index v : grid.vertices()) {
      bool any = false;
      for (Halfedge_index h : CGAL::halfedges_around_target(grid.halfedge(v), grid)) any = any || seams[grid.edge(h)];
      EXPECT_EQ(seam_vertices[v], any);
    }
  }
}
