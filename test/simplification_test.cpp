// SPDX-License-Identifier: GPL-3.0-or-later
//
// Simplification for large inputs: the copy, the nearest-face queries, labels made connected,
// and the pieces carried back onto the original.
#include "test_meshes.h"

#include <plushseg/pipeline.h>
#include <plushseg/simplification.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <gtest/gtest.h>

#include <set>

using namespace plushseg;

namespace {

// Total length of the edges between faces of different input labels.
double label_boundary_length(const Surface_mesh& mesh) {
  const auto label = mesh.property_map<Face_index, int>("f:input_label").first;
  double length = 0;
  for (Edge_index e : mesh.edges()) {
    const Halfedge_index h = mesh.halfedge(e);
    if (!mesh.is_border(e) && label[mesh.face(h)] != label[mesh.face(mesh.opposite(h))])
      length += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
  }
  return length;
}

}  // namespace

TEST(Simplification, ReachesTheTargetAndKeepsTopologyAndFrame) {
  const Prepared_mesh fine = load_mesh(test::data_path("triceratops.off"));
  Simplification_options options;
  options.target_faces = 1500;
  const Prepared_mesh coarse = simplify_mesh(fine, options);
  const Surface_mesh& m = coarse.mesh;
  EXPECT_LE(m.number_of_faces(), 1502u);
  EXPECT_GE(m.number_of_faces(), 1300u);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
  EXPECT_TRUE(CGAL::is_closed(m));
  EXPECT_EQ(coarse.report.faces, m.number_of_faces());
  EXPECT_EQ(coarse.report.euler_characteristic, fine.report.euler_characteristic);
  EXPECT_EQ(coarse.normalization.scale, fine.normalization.scale);
  for (Face_index f : m.faces()) EXPECT_GT(CGAL::Polygon_mesh_processing::face_area(f, m), 0.0);
  // The surface stays close: the areas agree to a few percent.
  const double a = CGAL::Polygon_mesh_processing::area(fine.mesh), b = CGAL::Polygon_mesh_processing::area(m);
  EXPECT_NEAR(b / a, 1.0, 0.05);
}

TEST(Simplification, KeepsLabelBoundariesAndBordersExactly) {
  // A sphere whose upper cap is another material, and a sheet with a border.
  Polygon_soup soup = test::soup_of(test::icosphere(1.0, 3));
  for (const auto& polygon : soup.polygons) {
    double z = 0;
    for (std::size_t v : polygon) z += soup.points[v].z();
    soup.face_labels.push_back(z > 0.9 ? 1 : 0);
  }
  soup.label_names = {"body", "cap"};
  const Prepared_mesh fine = prepare_mesh(soup);
  Simplification_options options;
  options.target_faces = 200;
  const Prepared_mesh coarse = simplify_mesh(fine, options);
  EXPECT_LE(coarse.mesh.number_of_faces(), 202u);
  EXPECT_NEAR(label_boundary_length(coarse.mesh), label_boundary_length(fine.mesh), 1e-12);

  const Prepared_mesh sheet = prepare_mesh(test::soup_of(test::cylinder_strip(1.0, 2.0, 1.0, 40, 20)));
  options.target_faces = 100;
  const Prepared_mesh small = simplify_mesh(sheet, options);
  EXPECT_LT(small.mesh.number_of_faces(), sheet.mesh.number_of_faces() / 4);
  EXPECT_EQ(small.report.border_edges, sheet.report.border_edges);
}

TEST(Simplification, SmallMeshesAreCopiedAndBadTargetsRefused) {
  const Prepared_mesh fine = prepare_mesh(test::cube_soup());
  Simplification_options options;
  options.target_faces = 100;
  EXPECT_EQ(simplify_mesh(fine, options).mesh.number_of_faces(), fine.mesh.number_of_faces());
  options.target_faces = 3;
  EXPECT_THROW(simplify_mesh(fine, options), Invalid_argument);
  EXPECT_THROW(nearest_faces(Surface_mesh(), {Point_3(0, 0, 0)}), Invalid_argument);
}

TEST(Simplification, NearestFaceOfACentroidIsItsOwnFace) {
  const Surface_mesh mesh = test::icosphere(1.0, 2);
  std::vector<Point_3> centroids;
  for (Face_index f : mesh.faces()) {
    const Halfedge_index h = mesh.halfedge(f);
    centroids.push_back(CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                       mesh.point(mesh.target(mesh.next(h)))));
  }
  const std::vector<Face_index> nearest = nearest_faces(mesh, centroids);
  for (Face_index f : mesh.faces()) EXPECT_EQ(nearest[f], f);
}

TEST(Simplification, LabelsAreMadeConnectedWithoutCrossingBarriers) {
  const Surface_mesh mesh = test::icosphere(1.0, 2);  // 320 faces
  auto barrier = const_cast<Surface_mesh&>(mesh).add_property_map<Edge_index, bool>("e:barrier", false).first;
  // Label 1: a patch of a face and its three neighbours, plus one stray face far away.
  std::vector<std::size_t> label(mesh.number_of_faces(), 0);
  const Face_index centre(0);
  label[centre] = 1;
  for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(centre), mesh)) label[mesh.face(mesh.opposite(h))] = 1;
  Face_index far = centre;
  double farthest = 0;
  const Point_3 c = mesh.point(mesh.target(mesh.halfedge(centre)));
  for (Face_index f : mesh.faces())
    if (const double d = CGAL::squared_distance(mesh.point(mesh.target(mesh.halfedge(f))), c); d > farthest)
      farthest = d, far = f;
  label[far] = 1;
  std::vector<std::size_t> joined = label;
  EXPECT_EQ(make_labels_connected(mesh, barrier, joined), 1u);
  EXPECT_EQ(joined[far], 0u);
  EXPECT_EQ(std::count(joined.begin(), joined.end(), 1u), 4);

  // Walled off by barriers, the stray face is a region of its own and keeps its label.
  for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(far), mesh)) barrier[mesh.edge(h)] = true;
  joined = label;
  EXPECT_EQ(make_labels_connected(mesh, barrier, joined), 0u);
  EXPECT_EQ(joined, label);
  std::vector<std::size_t> wrong(3);
  EXPECT_THROW(make_labels_connected(mesh, barrier, wrong), Invalid_argument);
}

TEST(Simplification, PiecesFoundOnTheCopyAreCarriedBackAndPassThere) {
  Prepared_mesh fine = load_mesh(test::data_path("triceratops.off"));
  Simplification_options options;
  options.target_faces = 2000;
  Prepared_mesh coarse = simplify_mesh(fine, options);
  Structural_seams structural = generate_structural_seams(coarse);
  const Developable_patch_options test;
  Local_seam_result local = generate_developable_patches(coarse, structural, test);
  const std::size_t copy_pieces = remove_unneeded_seams(coarse, structural, std::move(local), test).pieces.size();

  Structural_seams carried = transfer_seams(fine, coarse, structural);
  EXPECT_EQ(carried.extrema.size(), structural.extrema.size());
  EXPECT_EQ(carried.skeleton.bones.size(), structural.skeleton.bones.size());
  EXPECT_GT(carried.path_seam_edges, 0u);
  Surface_mesh& mesh = fine.mesh;
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  auto patch = mesh.add_property_map<Face_index, std::size_t>("f:carried", 0).first;
  const std::size_t carried_pieces = label_patches(mesh, seams, patch);
  EXPECT_GE(carried_pieces, copy_pieces / 2);
  EXPECT_LE(carried_pieces, copy_pieces + copy_pieces / 4 + 2);

  // On the original, every piece passes after local seams, and removal merges again.
  Local_seam_result developable = generate_developable_patches(fine, carried, test);
  for (const Flattened_patch& p : developable.patches) EXPECT_LE(p.delta, test.local.test.threshold);
  const std::vector<Flattened_patch> pieces =
      remove_unneeded_seams(fine, carried, std::move(developable), test).pieces;
  std::size_t faces = 0;
  for (const Flattened_patch& p : pieces) {
    faces += p.faces.size();
    EXPECT_LE(p.delta, test.local.test.threshold);
  }
  EXPECT_EQ(faces, mesh.number_of_faces());
  EXPECT_LE(pieces.size(), 2 * copy_pieces + 4);

  // A copy without pieces cannot be carried over.
  Prepared_mesh bare = simplify_mesh(load_mesh(test::data_path("triceratops.off")), options);
  EXPECT_THROW(transfer_seams(fine, bare, structural), Invalid_argument);
}
