// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/mesh_preparation.h>
#include <plushseg/mirror_symmetry.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

using namespace plushseg;

namespace {

double bbox_diagonal(const Surface_mesh& mesh) {
  CGAL::Bbox_3 box;
  for (Vertex_index v : mesh.vertices()) box += mesh.point(v).bbox();
  return std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                   CGAL::square(box.zmax() - box.zmin()));
}

Point_3 face_centroid(const Surface_mesh& mesh, Face_index f) {
  const Halfedge_index h = mesh.halfedge(f);
  return CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                        mesh.point(mesh.target(mesh.next(h))));
}

// Every face labelled by the side of `plane` its centroid lies on (0: positive).
std::vector<std::size_t> sides_of(const Surface_mesh& mesh, const Mirror_plane& plane) {
  std::vector<std::size_t> label(mesh.number_of_faces());
  for (Face_index f : mesh.faces()) label[f] = plane.signed_distance(face_centroid(mesh, f)) > 0 ? 0 : 1;
  return label;
}

// A unit vector perpendicular to n.
Vector_3 perpendicular(const Vector_3& n) {
  const Vector_3 p = std::abs(n.x()) < 0.9 ? CGAL::cross_product(n, Vector_3(1, 0, 0))
                                           : CGAL::cross_product(n, Vector_3(0, 1, 0));
  return p / std::sqrt(p.squared_length());
}

const Prepared_mesh& triceratops() {
  static const Prepared_mesh mesh = load_mesh(test::data_path("triceratops.off"));
  return mesh;
}

}  // namespace

// The triceratops' vertices mirror onto each other: the plane found must map every vertex
// onto another one.
TEST(MirrorSymmetry, FindsTheExactPlaneOfTheTriceratops) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_symmetry s = find_mirror_symmetry(mesh);
  EXPECT_TRUE(s.symmetric);
  EXPECT_LT(s.residual, 1e-6);
  EXPECT_NEAR(std::sqrt(s.plane.normal.squared_length()), 1.0, 1e-12);
  EXPECT_GE(s.candidates.size(), 3u);
  const double diagonal = bbox_diagonal(mesh);
  double worst = 0;
  for (Vertex_index v : mesh.vertices()) {
    const Point_3 r = s.plane.reflect(mesh.point(v));
    double nearest = std::numeric_limits<double>::infinity();
    for (Vertex_index w : mesh.vertices()) nearest = std::min(nearest, CGAL::squared_distance(r, mesh.point(w)));
    worst = std::max(worst, std::sqrt(nearest));
  }
  EXPECT_LT(worst, 1e-6 * diagonal);
}

// Turned, moved and scaled, the shape has the same plane, turned, moved and scaled.
TEST(MirrorSymmetry, ThePlaneFollowsASimilarity) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_symmetry before = find_mirror_symmetry(mesh);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(4, -2, 7);
  const double scale = 3;
  auto move = [&](const Point_3& p) {
    const Eigen::Vector3d q = scale * (R * Eigen::Vector3d(p.x(), p.y(), p.z())) + t;
    return Point_3(q.x(), q.y(), q.z());
  };
  Surface_mesh moved = mesh;
  for (Vertex_index v : moved.vertices()) moved.point(v) = move(mesh.point(v));
  const Mirror_symmetry after = find_mirror_symmetry(moved);
  EXPECT_LT(after.residual, 1e-6);
  const Eigen::Vector3d n = R * Eigen::Vector3d(before.plane.normal.x(), before.plane.normal.y(), before.plane.normal.z());
  const Vector_3 expected(n.x(), n.y(), n.z());
  EXPECT_GT(std::abs(expected * after.plane.normal), 1 - 1e-9);
  // A point of the old plane, moved, lies on the new one.
  const Point_3 on = move(CGAL::ORIGIN + before.plane.offset * before.plane.normal);
  EXPECT_LT(std::abs(after.plane.signed_distance(on)), 1e-6 * bbox_diagonal(moved));
}

// A box's triangulation is not symmetric (each face is split along one diagonal), its shape is:
// the nearest points on the surface find a plane through its centre across an axis.
TEST(MirrorSymmetry, ABoxMirrorsAcrossAPlaneThroughItsCentre) {
  Polygon_soup soup = test::cube_soup();
  for (Point_3& p : soup.points) p = Point_3(3 * p.x() + 1, 2 * p.y(), p.z() - 5);
  Preparation_options raw;
  raw.normalize = false;
  const Prepared_mesh box = prepare_mesh(soup, raw);
  const Mirror_symmetry s = find_mirror_symmetry(box.mesh);
  EXPECT_TRUE(s.symmetric);
  EXPECT_LT(s.residual, 1e-9);
  const Vector_3& n = s.plane.normal;
  const double largest = std::max({std::abs(n.x()), std::abs(n.y()), std::abs(n.z())});
  EXPECT_GT(largest, 1 - 1e-9);  // an axis
  EXPECT_NEAR(s.plane.signed_distance(Point_3(2.5, 1, -4.5)), 0.0, 1e-9);  // through the centre
}

// The line between symmetric and not: bear is nearly symmetric (a little over 1 % of its size,
// as `eval_symmetry.py` measures it too), elephant, with its trunk turned, is not.
TEST(MirrorSymmetry, BearIsNearlySymmetricElephantIsNot) {
  const Mirror_symmetry bear = find_mirror_symmetry(load_mesh(test::data_path("bear.off")).mesh);
  EXPECT_TRUE(bear.symmetric);
  EXPECT_GT(bear.residual, 0.005);
  EXPECT_LT(bear.residual, 0.02);
  const Mirror_symmetry elephant = find_mirror_symmetry(load_mesh(test::data_path("elephant.off")).mesh);
  EXPECT_FALSE(elephant.symmetric);
  EXPECT_GT(elephant.residual, 0.03);
}

// From a start a few degrees off, ICP finds the plane; only the start given is tried.
TEST(MirrorSymmetry, RefinesTheStartNormalItIsGiven) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_symmetry exact = find_mirror_symmetry(mesh);
  const Vector_3 n = exact.plane.normal;
  Mirror_symmetry_options options;
  options.start_normals = {n + std::tan(5 * M_PI / 180) * perpendicular(n)};
  const Mirror_symmetry s = find_mirror_symmetry(mesh, options);
  ASSERT_EQ(s.candidates.size(), 1u);
  EXPECT_GT(std::abs(s.plane.normal * n), 1 - 1e-9);
  EXPECT_LT(s.residual, 1e-6);
}

TEST(MirrorSymmetry, RejectsBadInput) {
  EXPECT_THROW(find_mirror_symmetry(Surface_mesh()), Invalid_argument);
  Surface_mesh quads;
  CGAL::make_hexahedron(Point_3(0, 0, 0), Point_3(1, 0, 0), Point_3(1, 1, 0), Point_3(0, 1, 0), Point_3(0, 1, 1),
                        Point_3(0, 0, 1), Point_3(1, 0, 1), Point_3(1, 1, 1), quads);
  EXPECT_THROW(find_mirror_symmetry(quads), Topology_error);
  EXPECT_THROW(mirror_faces(quads, Mirror_plane{}), Topology_error);
  const Surface_mesh& mesh = triceratops().mesh;
  Mirror_symmetry_options zero_normal;
  zero_normal.start_normals = {Vector_3(0, 0, 0)};
  EXPECT_THROW(find_mirror_symmetry(mesh, zero_normal), Invalid_argument);
  Mirror_symmetry_options no_trim;
  no_trim.trim_share = 0;
  EXPECT_THROW(find_mirror_symmetry(mesh, no_trim), Invalid_argument);
  Mirror_symmetry_options no_samples;
  no_samples.screen_samples = 0;
  EXPECT_THROW(find_mirror_symmetry(mesh, no_samples), Invalid_argument);
}

// The two halves on either side of the plane are one mirror pair: one piece to draw. The
// triangles that are their own mirror images (a vertex on the plane, the other two mirroring
// each other: 2 % of the triceratops) cannot be in both halves.
TEST(LayoutSymmetry, TheTwoHalvesAreAMirrorPair) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_plane plane = find_mirror_symmetry(mesh).plane;
  const Layout_symmetry s = measure_layout_symmetry(mesh, mirror_faces(mesh, plane), sides_of(mesh, plane), 2);
  EXPECT_EQ(s.mirror_pairs, 1u);
  EXPECT_EQ(s.self_mirrored, 0u);
  EXPECT_EQ(s.pieces_to_draw, 1u);
  EXPECT_EQ(s.partner, (std::vector<std::size_t>{1, 0}));
  EXPECT_GT(s.mirrored_area_fraction, 0.95);
}

// Cut across the plane instead, each piece is its own mirror image.
TEST(LayoutSymmetry, PiecesAcrossThePlaneMirrorOntoThemselves) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_plane plane = find_mirror_symmetry(mesh).plane;
  Mirror_plane across;
  across.normal = perpendicular(plane.normal);
  across.offset = 0;
  const Layout_symmetry s = measure_layout_symmetry(mesh, mirror_faces(mesh, plane), sides_of(mesh, across), 2);
  EXPECT_EQ(s.mirror_pairs, 0u);
  EXPECT_EQ(s.self_mirrored, 2u);
  EXPECT_EQ(s.pieces_to_draw, 2u);
  EXPECT_GT(s.mirrored_area_fraction, 0.99);
}

// A cut beside the plane, parallel to it: the smaller side mirrors into the larger and as much
// of the larger into the smaller, so they are partners, but the band between the cut and its
// mirror image mirrors onto its own piece and does not count.
TEST(LayoutSymmetry, ACutBesideThePlaneIsNotSymmetric) {
  const Surface_mesh& mesh = triceratops().mesh;
  const Mirror_plane plane = find_mirror_symmetry(mesh).plane;
  double lowest = 0, highest = 0;
  for (Vertex_index v : mesh.vertices()) {
    lowest = std::min(lowest, plane.signed_distance(mesh.point(v)));
    highest = std::max(highest, plane.signed_distance(mesh.point(v)));
  }
  Mirror_plane beside = plane;
  beside.offset += (highest - lowest) / 8;
  const Layout_symmetry s = measure_layout_symmetry(mesh, mirror_faces(mesh, plane), sides_of(mesh, beside), 2);
  EXPECT_EQ(s.partner, (std::vector<std::size_t>{1, 0}));
  EXPECT_LT(s.mirrored_area_fraction, 0.9);
  EXPECT_GT(s.mirrored_area_fraction, 0.1);
}

TEST(LayoutSymmetry, RejectsLabelsThatDoNotFit) {
  const Surface_mesh& mesh = triceratops().mesh;
  const std::vector<Face_index> mirror = mirror_faces(mesh, Mirror_plane{});
  EXPECT_THROW(measure_layout_symmetry(mesh, mirror, std::vector<std::size_t>(3, 0), 1), Invalid_argument);
  EXPECT_THROW(measure_layout_symmetry(mesh, {}, std::vector<std::size_t>(mesh.number_of_faces(), 0), 1),
               Invalid_argument);
  EXPECT_THROW(measure_layout_symmetry(mesh, mirror, std::vector<std::size_t>(mesh.number_of_faces(), 1), 1),
               Invalid_argument);
}
