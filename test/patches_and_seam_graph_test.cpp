// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/dart_lines.h>
#include <plushseg/patches.h>
#include <plushseg/seam_curves.h>
#include <plushseg/seam_graph.h>

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <cmath>
#include <limits>
#include <queue>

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

// ---- Seam curves (seam_curves.h): seams re-traced off the edges, the mesh refined along them.

namespace {

struct Labelled_sphere {
  Surface_mesh mesh = test::icosphere(1.0, 4);
  Surface_mesh::Property_map<Face_index, std::size_t> piece;
  Surface_mesh::Property_map<Edge_index, bool> kept, seams;
  Surface_mesh::Property_map<Vertex_index, bool> seam_vertices;
  Surface_mesh::Property_map<Vertex_index, std::size_t> input_vertex;
  Surface_mesh::Property_map<Vertex_index, Point_3> input_point;
  Surface_mesh::Property_map<Face_index, std::size_t> input_face;
  std::size_t input_faces = 0;

  template <class Label>
  explicit Labelled_sphere(Label label) {
    piece = mesh.add_property_map<Face_index, std::size_t>("f:patch", 0).first;
    kept = mesh.add_property_map<Edge_index, bool>("e:kept", false).first;
    seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
    seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
    input_vertex = mesh.add_property_map<Vertex_index, std::size_t>("v:input_index", 0).first;
    input_point = mesh.add_property_map<Vertex_index, Point_3>("v:input_point").first;
    input_face = mesh.add_property_map<Face_index, std::size_t>("f:input_index", 0).first;
    for (Vertex_index v : mesh.vertices()) {
      input_vertex[v] = v;
      input_point[v] = mesh.point(v);
    }
    for (Face_index f : mesh.faces()) {
      input_face[f] = f;
      piece[f] = label(centroid(f));
    }
    input_faces = mesh.number_of_faces();
    seams_from_labels(mesh, piece, kept, seams, seam_vertices);
  }
  Point_3 centroid(Face_index f) const {
    Vector_3 c(0, 0, 0);
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) c = c + (mesh.point(v) - CGAL::ORIGIN);
    return CGAL::ORIGIN + c / 3;
  }
  std::vector<Face_index> faces_of(std::size_t p) const {
    std::vector<Face_index> out;
    for (Face_index f : mesh.faces())
      if (piece[f] == p) out.push_back(f);
    return out;
  }
  double area_of(std::size_t p) const {
    double a = 0;
    for (Face_index f : faces_of(p)) a += CGAL::Polygon_mesh_processing::face_area(f, mesh);
    return a;
  }
  double seam_length() const {
    double l = 0;
    for (Edge_index e : mesh.edges())
      if (seams[e]) l += CGAL::Polygon_mesh_processing::edge_length(mesh.halfedge(e), mesh);
    return l;
  }
  bool is_disc(std::size_t p) const { return Patch_view(mesh, seams, seam_vertices, faces_of(p)).is_disc(); }
  std::vector<Vertex_index> junctions() const {
    std::vector<Vertex_index> out;
    for (Vertex_index v : mesh.vertices()) {
      int valence = 0;
      for (Halfedge_index h : CGAL::halfedges_around_source(v, mesh)) valence += seams[mesh.edge(h)];
      if (valence > 2) out.push_back(v);
    }
    return out;
  }
};

}  // namespace

TEST(SeamCurves, AJaggedCircleBecomesTheCircle) {
  // A plane cut of the unit sphere, labelled by face centroid: the edge seam zig-zags around
  // the circle where the plane meets the sphere.
  const Vector_3 normal(0.2, 0.1, 1.0);
  const double offset = 0.13;
  Labelled_sphere s([&](const Point_3& c) { return (c - CGAL::ORIGIN) * normal > offset ? 1u : 0u; });
  const double distance = offset / std::sqrt(normal.squared_length());
  const double circle = 2 * CGAL_PI * std::sqrt(1 - distance * distance);
  const double edge_length = s.seam_length();
  const double areas[2] = {s.area_of(0), s.area_of(1)};
  ASSERT_GT(edge_length, 1.08 * circle);  // the test means something

  const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices);
  EXPECT_EQ(r.curves, 1u);
  EXPECT_EQ(r.smoothed_curves, 1u);
  EXPECT_GT(r.added_vertices, 0u);
  EXPECT_EQ(r.added_faces, s.mesh.number_of_faces() - s.input_faces);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(s.mesh));
  EXPECT_TRUE(CGAL::is_triangle_mesh(s.mesh));
  EXPECT_TRUE(CGAL::is_closed(s.mesh));
  EXPECT_TRUE(s.is_disc(0));
  EXPECT_TRUE(s.is_disc(1));
  // The seam is now within 2 % of the circle (the chords of a sphere are a little shorter).
  EXPECT_NEAR(s.seam_length() / circle, 1.0, 0.02) << "edges: " << edge_length / circle;
  for (int p = 0; p < 2; ++p) EXPECT_NEAR(s.area_of(static_cast<std::size_t>(p)) / areas[p], 1.0, 0.03);
  // Every piece of a cut face lies in its input face; new vertices name no input vertex and
  // carry their input position; the refinement made no needle.
  std::size_t new_vertices = 0;
  for (Vertex_index v : s.mesh.vertices())
    if (s.input_vertex[v] == std::numeric_limits<std::size_t>::max()) {
      ++new_vertices;
      EXPECT_EQ(s.input_point[v], s.mesh.point(v));
    }
  EXPECT_EQ(new_vertices, r.added_vertices);
  Surface_mesh input = test::icosphere(1.0, 4);
  for (Face_index f : s.mesh.faces()) {
    const Face_index parent(static_cast<Surface_mesh::size_type>(s.input_face[f]));
    Point_3 corner[3];
    int i = 0;
    for (Vertex_index v : CGAL::vertices_around_face(input.halfedge(parent), input)) corner[i++] = input.point(v);
    const Kernel::Triangle_3 triangle(corner[0], corner[1], corner[2]);
    EXPECT_LT(CGAL::squared_distance(triangle, s.centroid(f)), 1e-20);
    if (static_cast<std::size_t>(f) >= s.input_faces || s.mesh.degree(f) != 3)
      EXPECT_GT(test::smallest_face_angle(s.mesh, f), CGAL_PI / 180);
  }
}

TEST(SeamCurves, MovedFacesNameTheirCurvePartInOrderAlongTheCurve) {
  const Vector_3 normal(0.2, 0.1, 1.0);
  const auto label = [&](const Point_3& c) { return (c - CGAL::ORIGIN) * normal > 0.13 ? 1u : 0u; };
  {  // Whole curves (the default): one part.
    Labelled_sphere s(label);
    auto moved = s.mesh.add_property_map<Face_index, int>("f:moved", -1).first;
    const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices, {}, &moved);
    EXPECT_EQ(r.curve_parts, 1u);
    std::size_t count = 0;
    for (Face_index f : s.mesh.faces())
      if (moved[f] >= 0) {
        EXPECT_EQ(moved[f], 0);
        ++count;
      }
    EXPECT_GT(count, 0u);
  }
  Labelled_sphere s(label);
  const std::size_t edges = static_cast<std::size_t>(std::count_if(
      s.mesh.edges().begin(), s.mesh.edges().end(), [&](Edge_index e) { return s.seams[e]; }));
  auto moved = s.mesh.add_property_map<Face_index, int>("f:moved", -1).first;
  Seam_curve_options options;
  options.part_edges = 12;
  const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices, options, &moved);
  EXPECT_EQ(r.curve_parts, (edges + 6) / 12);
  ASSERT_GE(r.curve_parts, 3u);
  // Each part's faces lie together, and the parts follow each other around the circle.
  const Vector_3 z = normal / std::sqrt(normal.squared_length());
  const Vector_3 x = CGAL::cross_product(z, Vector_3(0, 1, 0)), y = CGAL::cross_product(z, x);
  std::vector<Vector_3> sum(r.curve_parts, CGAL::NULL_VECTOR);
  for (Face_index f : s.mesh.faces())
    if (moved[f] >= 0) {
      ASSERT_LT(static_cast<std::size_t>(moved[f]), r.curve_parts);
      sum[static_cast<std::size_t>(moved[f])] = sum[static_cast<std::size_t>(moved[f])] + (s.centroid(f) - CGAL::ORIGIN);
    }
  std::vector<double> angle;
  for (const Vector_3& v : sum) {
    ASSERT_GT(v.squared_length(), 0);  // every part moved faces
    angle.push_back(std::atan2(v * y, v * x));
  }
  // Steps between consecutive parts all turn the same way, by about a part's share of 2π.
  int forward = 0;
  for (std::size_t k = 0; k < angle.size(); ++k) {
    double step = angle[(k + 1) % angle.size()] - angle[k];
    step = std::remainder(step, 2 * CGAL_PI);
    EXPECT_NEAR(std::abs(step), 2 * CGAL_PI / static_cast<double>(angle.size()), 0.5 * 2 * CGAL_PI / static_cast<double>(angle.size())) << k;
    forward += step > 0 ? 1 : -1;
  }
  EXPECT_EQ(std::abs(forward), static_cast<int>(angle.size()));
}

TEST(SeamCurves, JunctionsStayAndThreeSectorsStayDiscs) {
  // Three sectors around the z axis: three seams from pole to pole, meeting at two junctions.
  Labelled_sphere s([](const Point_3& c) {
    const double a = std::atan2(c.y(), c.x()) + CGAL_PI + 0.3;  // in (0.3, 2π + 0.3]
    return static_cast<std::size_t>(std::fmod(a, 2 * CGAL_PI) / (2 * CGAL_PI / 3)) % 3;
  });
  const std::vector<Vertex_index> junctions = s.junctions();
  ASSERT_EQ(junctions.size(), 2u);
  const double edge_length = s.seam_length();
  const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices);
  EXPECT_EQ(r.curves, 3u);
  EXPECT_EQ(r.smoothed_curves, 3u);
  EXPECT_EQ(s.junctions(), junctions);
  for (std::size_t p = 0; p < 3; ++p) EXPECT_TRUE(s.is_disc(p)) << p;
  // Three half great circles, 3π in all, against the zig-zag.
  EXPECT_LT(s.seam_length(), edge_length);
  EXPECT_NEAR(s.seam_length() / (3 * CGAL_PI), 1.0, 0.03) << "edges: " << edge_length / (3 * CGAL_PI);
}

TEST(SeamCurves, KeptSeamsAndCreasesKeepTheirEdges) {
  const auto label = [](const Point_3& c) { return c.z() > 0.1 + 0.2 * c.x() ? 1u : 0u; };
  {  // A crease threshold of 0 makes every seam vertex a crease: nothing moves.
    Labelled_sphere s(label);
    const std::size_t faces = s.mesh.number_of_faces();
    Seam_curve_options options;
    options.crease_angle = 0;
    const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices, options);
    EXPECT_EQ(r.curves, 1u);
    EXPECT_EQ(r.hard_curves, 1u);
    EXPECT_EQ(r.added_vertices, 0u);
    EXPECT_EQ(s.mesh.number_of_faces(), faces);
  }
  {  // A kept (hard) seam stays on its edges.
    Labelled_sphere s(label);
    std::vector<Edge_index> seam;
    for (Edge_index e : s.mesh.edges())
      if (s.seams[e]) {
        s.kept[e] = true;
        seam.push_back(e);
      }
    const Seam_curve_result r = smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices);
    EXPECT_EQ(r.hard_curves, 1u);
    EXPECT_EQ(r.added_vertices, 0u);
    for (Edge_index e : seam) EXPECT_TRUE(s.seams[e]);
  }
  Labelled_sphere s(label);
  Seam_curve_options bad;
  bad.smoothing_length = 0;
  EXPECT_THROW(smooth_seam_curves(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices, bad), Invalid_argument);
}

// ---- Dart lines (dart_lines.h): darts re-traced as straight lines.

namespace {

// A cap of the sphere (z > 0.3) with a dart from its rim to the vertex nearest the pole: the
// cheapest edge path under a weight that grows away from the x–z plane, so that it wanders.
struct Darted_cap {
  Labelled_sphere s{[](const Point_3& c) { return c.z() > 0.3 ? 1u : 0u; }};
  Vertex_index mouth, tip;
  std::vector<Edge_index> dart;
  double dart_length = 0;
  Surface_mesh::Property_map<Edge_index, std::size_t> old_dart, new_dart;

  Darted_cap() {
    Surface_mesh& mesh = s.mesh;
    double best_tip = -1, best_mouth = -1;
    for (Vertex_index v : mesh.vertices()) {
      const Point_3& p = mesh.point(v);
      if (!s.seam_vertices[v] && p.z() > best_tip) best_tip = p.z(), tip = v;
      if (s.seam_vertices[v] && p.x() + 0.3 * p.y() > best_mouth) best_mouth = p.x() + 0.3 * p.y(), mouth = v;
    }
    std::vector<double> cost(mesh.number_of_vertices(), std::numeric_limits<double>::infinity());
    std::vector<Halfedge_index> via(mesh.number_of_vertices());
    using Item = std::pair<double, Vertex_index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    cost[tip] = 0;
    queue.push({0.0, tip});
    while (!queue.empty()) {
      const auto [c, v] = queue.top();
      queue.pop();
      if (c > cost[v] || v == mouth) continue;
      for (Halfedge_index h : CGAL::halfedges_around_source(v, mesh)) {
        const Vertex_index w = mesh.target(h);
        if (s.seam_vertices[w] && w != mouth) continue;
        const Point_3 m = CGAL::midpoint(mesh.point(v), mesh.point(w));
        const double l = CGAL::Polygon_mesh_processing::edge_length(h, mesh) * (1 + 40 * m.y() * m.y());
        if (c + l < cost[w]) {
          cost[w] = c + l;
          via[w] = h;
          queue.push({c + l, w});
        }
      }
    }
    for (Vertex_index v = mouth; v != tip; v = mesh.source(via[v])) {
      dart.push_back(mesh.edge(via[v]));
      dart_length += CGAL::Polygon_mesh_processing::edge_length(via[v], mesh);
      s.kept[mesh.edge(via[v])] = true;
    }
    seams_from_labels(mesh, s.piece, s.kept, s.seams, s.seam_vertices);
    old_dart = mesh.add_property_map<Edge_index, std::size_t>("e:old_dart", no_dart).first;
    new_dart = mesh.add_property_map<Edge_index, std::size_t>("e:new_dart", no_dart).first;
  }
  double kept_length() const {
    double l = 0;
    for (Edge_index e : s.mesh.edges())
      if (s.kept[e]) l += CGAL::Polygon_mesh_processing::edge_length(s.mesh.halfedge(e), s.mesh);
    return l;
  }
};

}  // namespace

TEST(DartLines, AWanderingDartBecomesStraightAndComesBack) {
  Darted_cap cap;
  Surface_mesh& mesh = cap.s.mesh;
  ASSERT_GE(cap.dart.size(), 4u);
  const double arc = std::acos((mesh.point(cap.mouth) - CGAL::ORIGIN) * (mesh.point(cap.tip) - CGAL::ORIGIN));
  ASSERT_GT(cap.dart_length, 1.1 * arc) << "the test's dart should wander";
  const std::size_t faces = mesh.number_of_faces();

  const Dart_line_result r =
      straighten_darts(mesh, cap.s.piece, cap.s.kept, cap.s.seams, cap.s.seam_vertices, cap.old_dart, cap.new_dart);
  EXPECT_EQ(r.darts, 1u);
  EXPECT_EQ(r.straightened, 1u);
  EXPECT_GT(r.added_vertices, 0u);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(mesh));
  EXPECT_TRUE(CGAL::is_triangle_mesh(mesh));
  EXPECT_GT(mesh.number_of_faces(), faces);
  // The new dart: the only kept seam, from the mouth to the tip, as long as the plane section
  // through them (a great circle's arc on the unit sphere, for a dart this short, to 1 %, and
  // the polyhedron lies inside it).
  std::vector<int> valence(mesh.number_of_vertices(), 0);
  double length = 0;
  for (Edge_index e : mesh.edges())
    if (cap.s.kept[e]) {
      EXPECT_EQ(cap.new_dart[e], 0u);
      EXPECT_TRUE(cap.s.seams[e]);
      ++valence[mesh.vertex(e, 0)];
      ++valence[mesh.vertex(e, 1)];
      length += CGAL::Polygon_mesh_processing::edge_length(mesh.halfedge(e), mesh);
    }
  EXPECT_EQ(valence[cap.tip], 1);
  EXPECT_EQ(valence[cap.mouth], 1);
  for (Vertex_index v : mesh.vertices()) EXPECT_TRUE(valence[v] == 0 || valence[v] == 1 || valence[v] == 2);
  EXPECT_LT(length, 1.01 * arc) << "old path " << cap.dart_length;
  for (Edge_index e : mesh.edges())  // and every edge the new dart names is kept
    if (cap.new_dart[e] == 0u) EXPECT_TRUE(cap.s.kept[e]) << e;
  // Pieces unchanged in number, both discs; no sliver made.
  for (std::size_t p = 0; p < 2; ++p) EXPECT_TRUE(cap.s.is_disc(p)) << p;
  for (Face_index f : mesh.faces()) EXPECT_GT(test::smallest_face_angle(mesh, f), CGAL_PI / 180) << f;
  // Given back: the old path (split where the line crossed it) is the dart again.
  restore_dart(mesh, cap.s.kept, cap.old_dart, cap.new_dart, 0);
  seams_from_labels(mesh, cap.s.piece, cap.s.kept, cap.s.seams, cap.s.seam_vertices);
  EXPECT_NEAR(cap.kept_length(), cap.dart_length, 1e-12);
  for (Edge_index e : mesh.edges()) EXPECT_EQ(cap.s.kept[e], cap.old_dart[e] == 0u) << e;
  EXPECT_TRUE(cap.s.is_disc(1));
}

// A tree of slits: the cap's wandering dart with a branch of one edge from a vertex J halfway
// along it. J is a junction, so the dart is three seam segments: mouth → J, which ends at no
// tip, J → tip and J → the branch's tip. The slit from the mouth to J is drawn straight too
// (Dart_line_options::slit_segments), and only then.
TEST(DartLines, ASlitBetweenTwoJunctionsIsDrawnStraightToo) {
  for (const bool slits : {true, false}) {
    Darted_cap cap;
    Surface_mesh& mesh = cap.s.mesh;
    ASSERT_GE(cap.dart.size(), 6u);
    // The dart's vertices from the mouth; J the one halfway.
    std::vector<Vertex_index> path{cap.mouth};
    for (Edge_index e : cap.dart) {
      const Vertex_index a = mesh.vertex(e, 0), b = mesh.vertex(e, 1);
      path.push_back(a == path.back() ? b : a);
    }
    ASSERT_EQ(path.back(), cap.tip);
    const std::size_t j = path.size() / 2;
    const Vertex_index junction = path[j];
    Vertex_index branch_tip;
    for (Halfedge_index h : CGAL::halfedges_around_source(junction, mesh))
      if (!cap.s.seam_vertices[mesh.target(h)]) {
        bool beside = false;  // not next to the dart elsewhere, so that the branch stays a tip
        for (Halfedge_index g : CGAL::halfedges_around_source(mesh.target(h), mesh))
          beside = beside || (mesh.target(g) != junction && cap.s.seam_vertices[mesh.target(g)]);
        if (beside) continue;
        branch_tip = mesh.target(h);
        cap.s.kept[mesh.edge(h)] = true;
        break;
      }
    ASSERT_NE(branch_tip, Vertex_index()) << "no free neighbour for the branch";
    seams_from_labels(mesh, cap.s.piece, cap.s.kept, cap.s.seams, cap.s.seam_vertices);
    double to_junction = 0;  // the wandering slit's length
    for (std::size_t k = 0; k < j; ++k)
      to_junction += std::sqrt(CGAL::squared_distance(mesh.point(path[k]), mesh.point(path[k + 1])));
    const double before = cap.kept_length();
    const double chord = std::sqrt(CGAL::squared_distance(mesh.point(cap.mouth), mesh.point(junction)));
    ASSERT_GT(to_junction, 1.05 * chord) << "the slit to J should wander";

    Dart_line_options options;
    options.slit_segments = slits;
    const Dart_line_result r = straighten_darts(mesh, cap.s.piece, cap.s.kept, cap.s.seams, cap.s.seam_vertices,
                                                cap.old_dart, cap.new_dart, options);
    EXPECT_EQ(r.darts, 2u) << slits;
    EXPECT_EQ(r.slit_segments, slits ? 1u : 0u);
    EXPECT_EQ(r.straightened_slits, slits ? 1u : 0u);
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(mesh));
    // The tree keeps its ends and its junction: one seam edge at the mouth (the rim's two
    // besides), three at J, one at each tip.
    std::vector<int> valence(mesh.number_of_vertices(), 0);
    for (Edge_index e : mesh.edges())
      if (cap.s.kept[e]) ++valence[mesh.vertex(e, 0)], ++valence[mesh.vertex(e, 1)];
    EXPECT_EQ(valence[cap.mouth], 1) << slits;
    EXPECT_EQ(valence[junction], 3) << slits;
    EXPECT_EQ(valence[cap.tip], 1) << slits;
    EXPECT_EQ(valence[branch_tip], 1) << slits;
    if (slits) {
      // Straight from the mouth to J: at least half of the wandering slit's excess over the
      // chord is gone (the line follows the sphere, a little longer than the chord).
      EXPECT_LT(cap.kept_length(), before - 0.5 * (to_junction - chord)) << "wandering part " << to_junction << " chord " << chord;
      for (Edge_index e : mesh.edges())
        if (cap.new_dart[e] != no_dart) EXPECT_TRUE(cap.s.kept[e]);
    }
    for (std::size_t p = 0; p < 2; ++p) EXPECT_TRUE(cap.s.is_disc(p)) << p << " " << slits;
    for (Face_index f : mesh.faces()) EXPECT_GT(test::smallest_face_angle(mesh, f), CGAL_PI / 180) << f;
  }
}

TEST(DartLines, ADartKeepsItsConePointsAndItsEdgesWhereItMust) {
  {  // Every vertex a cone point: the dart keeps its edges.
    Darted_cap cap;
    const std::size_t faces = cap.s.mesh.number_of_faces();
    Dart_line_options options;
    options.pinned_angle_defect = 0;
    const Dart_line_result r = straighten_darts(cap.s.mesh, cap.s.piece, cap.s.kept, cap.s.seams,
                                                cap.s.seam_vertices, cap.old_dart, cap.new_dart, options);
    EXPECT_EQ(r.darts, 1u);
    EXPECT_EQ(r.straightened, 0u);
    EXPECT_EQ(cap.s.mesh.number_of_faces(), faces);
    EXPECT_NEAR(cap.kept_length(), cap.dart_length, 1e-12);
  }
  {  // A seam that is no dart (between two pieces, or not kept) is left alone.
    Labelled_sphere s([](const Point_3& c) { return c.z() > 0.3 ? 1u : 0u; });
    auto old_dart = s.mesh.add_property_map<Edge_index, std::size_t>("e:old_dart", no_dart).first;
    auto new_dart = s.mesh.add_property_map<Edge_index, std::size_t>("e:new_dart", no_dart).first;
    const double before = s.seam_length();
    const Dart_line_result r = straighten_darts(s.mesh, s.piece, s.kept, s.seams, s.seam_vertices, old_dart, new_dart);
    EXPECT_EQ(r.darts, 0u);
    EXPECT_EQ(s.seam_length(), before);
  }
  Darted_cap cap;
  Dart_line_options bad;
  bad.snap_fraction = 0.5;
  EXPECT_THROW(straighten_darts(cap.s.mesh, cap.s.piece, cap.s.kept, cap.s.seams, cap.s.seam_vertices, cap.old_dart,
                                cap.new_dart, bad),
               Invalid_argument);
}
