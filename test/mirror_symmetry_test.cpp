// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/mesh_preparation.h>
#include <plushseg/mirror_halves.h>
#include <plushseg/mirror_symmetry.h>
#include <plushseg/pipeline.h>

#include <CGAL/boost/graph/copy_face_graph.h>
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

// The vertices that are the input's ("v:input_index"), each checked: its "v:input_point" is
// that input point, it lies on `side` (±1) of `plane` (to `tolerance`) and, `at_input_point`,
// where the input point is.
std::size_t count_input_vertices(const Surface_mesh& mesh, const std::vector<Point_3>& input_points,
                                 const Mirror_plane& plane, double side, double tolerance, bool at_input_point) {
  const auto input_index = input_vertex_index_map(mesh);
  const auto input_point = input_point_map(mesh);
  std::size_t count = 0;
  for (Vertex_index v : mesh.vertices()) {
    if (input_index[v] == std::numeric_limits<std::size_t>::max()) continue;
    ++count;
    EXPECT_EQ(input_point[v], input_points[input_index[v]]);
    if (at_input_point) EXPECT_LT(CGAL::squared_distance(mesh.point(v), input_points[input_index[v]]), 1e-24);
    EXPECT_GE(side * plane.signed_distance(mesh.point(v)), -tolerance);
  }
  return count;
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

double face_area(const Surface_mesh& mesh, Face_index f) {
  const Halfedge_index h = mesh.halfedge(f);
  return std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                      mesh.point(mesh.target(mesh.next(h)))));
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
// A ring mirrors onto itself across its own plane and across every plane through its axis;
// the one it is drawn about cuts it along the shortest curve: two small circles through the
// tube, not the ring's outer and inner circles.
TEST(MirrorSymmetry, OfPlanesAsSymmetricTheShortestCutWins) {
  const Surface_mesh mesh = load_mesh(test::data_path("torus.obj")).mesh;
  const Mirror_symmetry s = find_mirror_symmetry(mesh);
  EXPECT_TRUE(s.symmetric);
  ASSERT_GE(s.candidates.size(), 2u);
  // The ring's own plane cuts longest; the plane chosen is the candidate with the shortest cut.
  double longest = 0, shortest = std::numeric_limits<double>::infinity(), chosen = 0, alignment = 0;
  for (const Mirror_candidate& c : s.candidates) {
    EXPECT_LT(c.residual, 1e-6);
    longest = std::max(longest, c.cut_length);
    shortest = std::min(shortest, c.cut_length);
    if (std::abs(c.plane.normal * s.plane.normal) > alignment) {
      alignment = std::abs(c.plane.normal * s.plane.normal);
      chosen = c.cut_length;
    }
  }
  EXPECT_GT(alignment, 1 - 1e-6);
  EXPECT_NEAR(chosen, shortest, 1e-5 * shortest);
  EXPECT_GT(longest, 3 * shortest);  // two circles of the tube against the ring's outer and inner
  // Told to, the smallest residual wins: any plane, as they are all exact.
  Mirror_symmetry_options smallest_residual;
  smallest_residual.tie_residual_share = -1;
  EXPECT_TRUE(find_mirror_symmetry(mesh, smallest_residual).symmetric);
}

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

// ---- A symmetric layout: the mesh made of one half and its image, and the pieces carried ----

namespace {

// Bear cut at its own mirror plane and glued to its mirror image.
struct Bear_halves {
  Prepared_mesh original = load_mesh(test::data_path("bear.off"));
  Mirror_plane plane = find_mirror_symmetry(original.mesh).plane;
  Mirror_half_report report;
  Prepared_mesh symmetric = make_mirror_symmetric(original, plane, {}, &report);
};

const Bear_halves& bear_halves() {
  static const Bear_halves halves;
  return halves;
}

}  // namespace

// The kept half and its image close up along the plane into one manifold surface that mirrors
// onto itself exactly, face by face, and lies where bear's surface does (to its asymmetry).
TEST(MirrorHalves, TheHalvesCloseUpIntoAnExactlySymmetricSurface) {
  const Bear_halves& b = bear_halves();
  const Surface_mesh& mesh = b.symmetric.mesh;
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(mesh));
  EXPECT_TRUE(CGAL::is_closed(mesh));
  ASSERT_EQ(mesh.number_of_faces(), 2 * b.report.kept_faces);
  EXPECT_GT(b.report.plane_vertices, 100u);
  const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
  const std::size_t k = b.report.kept_faces;
  double area = 0, original_area = 0;
  for (Face_index f : mesh.faces()) {
    EXPECT_EQ(side[f], static_cast<std::size_t>(f) < k ? 0 : 1);
    area += face_area(mesh, f);
    if (static_cast<std::size_t>(f) >= k) continue;
    // Face f + k is the image of face f, turned the other way round.
    const Face_index g(static_cast<Surface_mesh::size_type>(static_cast<std::size_t>(f) + k));
    const Halfedge_index h = mesh.halfedge(f), i = mesh.halfedge(g);
    EXPECT_NEAR(CGAL::squared_distance(b.plane.reflect(CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                                                       mesh.point(mesh.target(mesh.next(h))))),
                                       CGAL::centroid(mesh.point(mesh.source(i)), mesh.point(mesh.target(i)),
                                                      mesh.point(mesh.target(mesh.next(i))))),
                0.0, 1e-20);
    EXPECT_GT(b.report.kept_side * b.plane.signed_distance(CGAL::centroid(
                                       mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                       mesh.point(mesh.target(mesh.next(h))))),
              0.0);
  }
  // The larger half is kept.
  double kept_area = 0;
  for (Face_index f : b.original.mesh.faces()) {
    original_area += face_area(b.original.mesh, f);
    if (b.report.kept_side * b.plane.signed_distance(face_centroid(b.original.mesh, f)) > 0)
      kept_area += face_area(b.original.mesh, f);
  }
  EXPECT_GE(kept_area, original_area / 2);
  EXPECT_NEAR(area / original_area, 1.0, 0.02);
  EXPECT_LT(find_mirror_symmetry(mesh).residual, 1e-6);
  // The input's vertices of the kept half keep their numbers; moved and mirrored ones have none.
  const std::size_t from_input =
      count_input_vertices(mesh, b.original.input_points, b.plane, b.report.kept_side, 0.0, false);
  EXPECT_GT(from_input, b.original.mesh.number_of_vertices() / 3);
  const auto input_face = input_face_index_map(mesh);
  for (Face_index f : mesh.faces()) EXPECT_LT(input_face[f], b.original.report.input_faces);
}

// The cut along the plane makes no sliver: no face with an angle under 1° that bear lacks.
TEST(MirrorHalves, TheCutMakesNoSliver) {
  const Bear_halves& b = bear_halves();
  double before = M_PI, after = M_PI;
  for (Face_index f : b.original.mesh.faces()) before = std::min(before, test::smallest_face_angle(b.original.mesh, f));
  for (Face_index f : b.symmetric.mesh.faces()) after = std::min(after, test::smallest_face_angle(b.symmetric.mesh, f));
  EXPECT_GE(after, std::min(before, M_PI / 180));
}

namespace {

// The pieces labelled 0 … count − 1 (seams, hard on the plane, between different labels),
// each laid out by LSCM; every piece must be a disc.
std::vector<Flattened_patch> pieces_of(Surface_mesh& mesh, const std::vector<std::size_t>& label, std::size_t count) {
  const internal::Seam_maps m(mesh);
  const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
  for (Edge_index e : mesh.edges()) {
    const Face_index f = mesh.face(mesh.halfedge(e, 0)), g = mesh.face(mesh.halfedge(e, 1));
    if (label[f] == label[g]) continue;
    set_seam(mesh, m.seams, m.seam_vertices, e, true);
    m.hard[e] = side[f] != side[g];
  }
  std::vector<Flattened_patch> pieces;
  for (std::size_t l = 0; l < count; ++l) {
    std::vector<Face_index> faces;
    for (Face_index f : mesh.faces())
      if (label[f] == l) faces.push_back(f);
    const Patch_view view(mesh, m.seams, m.seam_vertices, faces);
    EXPECT_TRUE(view.is_disc()) << l;
    const Patch_geometry g(view);
    Developability_result r;
    r.uv = flatten_lscm(view, g).uv;
    measure_flattening(view, g, Developability_options{}, r);
    EXPECT_EQ(r.flipped_faces, 0u) << l;
    pieces.push_back(make_flattened_patch(view, faces, std::move(r)));
  }
  return pieces;
}

// A sphere cut off the centre (x = 0.1) and mirrored: a lens of two caps.
Prepared_mesh lens(Mirror_plane& plane) {
  plane.normal = Vector_3(1, 0, 0);
  plane.offset = 0.1;
  return make_mirror_symmetric(prepare_mesh(test::soup_of(test::icosphere(1, 3)), Preparation_options{false}), plane);
}

// A closed cone (apex (0, 0, 1), base of radius 1 at z = 0), `rings` rings of `segments`
// vertices on its side and on its base: the plane x = 0 runs along two of its generators.
Surface_mesh cone(int rings, int segments) {
  Surface_mesh mesh;
  const Vertex_index apex = mesh.add_vertex(Point_3(0, 0, 1)), centre = mesh.add_vertex(Point_3(0, 0, 0));
  std::vector<std::vector<Vertex_index>> ring(2 * static_cast<std::size_t>(rings));  // side 1 … rings, base
  for (int k = 1; k < 2 * rings; ++k) {
    const double r = k <= rings ? double(k) / rings : double(2 * rings - k) / rings;
    const double z = k <= rings ? 1 - double(k) / rings : 0;
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      ring[static_cast<std::size_t>(k)].push_back(mesh.add_vertex(Point_3(r * std::cos(a), r * std::sin(a), z)));
    }
  }
  const auto n = static_cast<std::size_t>(segments);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    mesh.add_face(apex, ring[1][i], ring[1][j]);
    mesh.add_face(centre, ring.back()[j], ring.back()[i]);
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      mesh.add_face(ring[k][i], ring[k + 1][i], ring[k + 1][j]);
      mesh.add_face(ring[k][i], ring[k + 1][j], ring[k][j]);
    }
  }
  return mesh;
}

// The pieces labelled 0 … count − 1 (pieces_of()), the kept half's carried across with their
// images (mirror_kept_half(), the kept half's layout).
std::vector<Flattened_patch> kept_half_pieces(Prepared_mesh& prepared, const Mirror_plane& plane,
                                              const std::vector<std::size_t>& label, std::size_t count) {
  std::vector<Flattened_patch> pieces = pieces_of(prepared.mesh, label, count);
  Mirror_half_options same_half;
  same_half.layout_from_fewer_pieces = false;
  mirror_kept_half(prepared, plane, pieces, same_half);
  return pieces;
}

// The closed cone made symmetric about x = 0, its side and its base each a piece per half,
// as kept_half_pieces() leaves them (labels: side 0, base 1, per half).
std::vector<Flattened_patch> cone_side_and_base_pieces(Prepared_mesh& prepared, Mirror_plane& plane, int rings) {
  plane.normal = Vector_3(1, 0, 0);
  prepared = make_mirror_symmetric(prepare_mesh(test::soup_of(cone(rings, 32)), Preparation_options{false}), plane);
  const Surface_mesh& mesh = prepared.mesh;
  const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
  std::vector<std::size_t> label(mesh.number_of_faces());
  for (Face_index f : mesh.faces())
    label[f] = 2 * static_cast<std::size_t>(side[f]) + (face_centroid(mesh, f).z() > 1e-9 ? 0 : 1);
  return kept_half_pieces(prepared, plane, label, 4);
}

}  // namespace

// The pieces of the kept half, each followed by its image with its layout reflected: as large
// in the plane, no face flipped, the mesh rebuilt around them closed; the plane cut through
// faces (0.1 off the sphere's centre) and the lens mirrors onto itself.
TEST(MirrorHalves, TheKeptHalfsPiecesAreCarriedAcross) {
  Mirror_plane plane;
  Prepared_mesh prepared = lens(plane);
  Surface_mesh& mesh = prepared.mesh;
  // Four pieces: the halves of each cap on either side of the plane y = 0.
  Mirror_plane across;
  across.normal = Vector_3(0, 1, 0);
  const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
  std::vector<std::size_t> label(mesh.number_of_faces());
  for (Face_index f : mesh.faces())
    label[f] = 2 * static_cast<std::size_t>(side[f]) + (across.signed_distance(face_centroid(mesh, f)) > 0 ? 0 : 1);
  std::vector<Flattened_patch> pieces = pieces_of(mesh, label, 4);
  EXPECT_LT(find_mirror_symmetry(mesh).residual, 1e-6);
  const std::size_t faces_before = mesh.number_of_faces();
  const Mirror_half_remap remap = mirror_kept_half(prepared, plane, pieces);
  ASSERT_EQ(pieces.size(), 4u);
  EXPECT_TRUE(CGAL::is_closed(prepared.mesh));
  EXPECT_EQ(prepared.mesh.number_of_faces(), faces_before);
  EXPECT_EQ(remap.vertex.size(), remap.mirror_vertex.size());
  const Surface_mesh& rebuilt = prepared.mesh;
  const auto rebuilt_seams = rebuilt.property_map<Edge_index, bool>("e:seam").first;
  const auto rebuilt_seam_vertices = rebuilt.property_map<Vertex_index, bool>("v:seam").first;
  for (std::size_t p = 0; p < 4; p += 2) {
    const Flattened_patch &a = pieces[p], &b = pieces[p + 1];
    ASSERT_EQ(a.faces.size(), b.faces.size());
    const Patch_view va(rebuilt, rebuilt_seams, rebuilt_seam_vertices, a.faces);
    const Patch_view vb(rebuilt, rebuilt_seams, rebuilt_seam_vertices, b.faces);
    double area_a = 0, area_b = 0;
    for (std::size_t f = 0; f < a.faces.size(); ++f) {
      const double fa = flattened_area(va, a.uv, f), fb = flattened_area(vb, b.uv, f);
      EXPECT_GT(fa, 0);
      EXPECT_GT(fb, 0);  // the image's faces turn the other way, its layout too
      EXPECT_NEAR(fa, fb, 1e-12);
      area_a += fa;
      area_b += fb;
    }
    EXPECT_NEAR(area_a, area_b, 1e-12 * area_a);
    EXPECT_EQ(a.delta, b.delta);
  }
}

// The mirrored half cut into fewer pieces than the kept one gives the layout: its piece and
// that piece's image on the kept side, where the input's vertices stay (as many as before,
// each at its input point). Told to, the kept half's pieces are carried instead.
TEST(MirrorHalves, TheHalfWithFewerPiecesGivesTheLayout) {
  for (bool fewer : {true, false}) {
    Mirror_plane plane;
    Prepared_mesh prepared = lens(plane);
    Surface_mesh& mesh = prepared.mesh;
    const auto input_index = input_vertex_index_map(mesh);
    std::size_t input_vertices = 0;
    for (Vertex_index v : mesh.vertices()) input_vertices += input_index[v] != std::numeric_limits<std::size_t>::max();
    // The kept half in two pieces (y > 0, y < 0), the mirrored one whole.
    const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
    std::vector<std::size_t> label(mesh.number_of_faces());
    for (Face_index f : mesh.faces()) label[f] = side[f] == 1 ? 2 : face_centroid(mesh, f).y() > 0 ? 0 : 1;
    std::vector<Flattened_patch> pieces = pieces_of(mesh, label, 3);
    const Point_3 kept_point = mesh.point(CGAL::target(mesh.halfedge(pieces[0].faces.front()), mesh));
    const double kept_side = plane.signed_distance(kept_point) > 0 ? 1 : -1;
    Mirror_half_options options;
    options.layout_from_fewer_pieces = fewer;
    const Mirror_half_remap remap = mirror_kept_half(prepared, plane, pieces, options);
    EXPECT_EQ(remap.layout_side, fewer ? 1 : 0);
    ASSERT_EQ(pieces.size(), fewer ? 2u : 4u);
    const Surface_mesh& rebuilt = prepared.mesh;
    EXPECT_TRUE(CGAL::is_closed(rebuilt));
    const auto new_side = rebuilt.property_map<Face_index, int>("f:mirror_side").first;
    for (std::size_t p = 0; p < pieces.size(); ++p)
      for (Face_index f : pieces[p].faces) {
        EXPECT_EQ(new_side[f], static_cast<int>(p % 2));
        EXPECT_GT(kept_side * (p % 2 == 0 ? 1 : -1) * plane.signed_distance(face_centroid(rebuilt, f)), -1e-12);
      }
    EXPECT_EQ(count_input_vertices(rebuilt, prepared.input_points, plane, kept_side, 1e-12, true), input_vertices);
  }
}

// The two halves of a cone's side, split along its generators, cannot lie flat as one piece:
// the apex needs a cut. Their union passes with a centre dart from the base to the apex, and
// no shorter one; the two halves of the base, flat, join whole.
TEST(MirrorHalves, MirrorPairsJoinWithACentreDartWhereTheyMustOnly) {
  constexpr int rings = 8;
  Mirror_plane plane;
  Prepared_mesh prepared;
  std::vector<Flattened_patch> pieces = cone_side_and_base_pieces(prepared, plane, rings);
  ASSERT_EQ(pieces.size(), 4u);
  Developable_patch_options test;
  test.local.test.threshold = 0.05;
  Mirror_pair_merge_options merge;
  merge.split_gain = std::numeric_limits<double>::infinity();  // the joined side stays whole
  const Mirror_pair_merge_result merged = merge_mirror_pairs(prepared, pieces, test, {}, merge);
  EXPECT_EQ(merged.merged, 2u);
  EXPECT_EQ(merged.darted, 1u);
  ASSERT_EQ(pieces.size(), 2u);
  // The seams left on the plane: one generator, base to apex.
  const Surface_mesh& joined = prepared.mesh;
  const auto seams = joined.property_map<Edge_index, bool>("e:seam").first;
  const auto hard = joined.property_map<Edge_index, bool>("e:hard_seam").first;
  std::size_t on_plane = 0;
  for (Edge_index e : joined.edges()) {
    const Halfedge_index h = joined.halfedge(e);
    const bool in_plane = std::abs(plane.signed_distance(joined.point(joined.source(h)))) < 1e-12 &&
                          std::abs(plane.signed_distance(joined.point(joined.target(h)))) < 1e-12;
    if (!in_plane || !seams[e]) continue;
    const bool side_edge = joined.point(joined.source(h)).z() > 1e-9 || joined.point(joined.target(h)).z() > 1e-9;
    if (!side_edge) continue;  // the base's rim: the seam between the side and the base
    ++on_plane;
    EXPECT_TRUE(hard[e]);
  }
  EXPECT_EQ(on_plane, static_cast<std::size_t>(rings));
  for (const Flattened_patch& p : pieces) {
    EXPECT_LE(p.delta, 0.05);
    EXPECT_EQ(p.flipped_faces, 0u);
  }
}

// The cone's base cut into a strip across the plane and the two sides of that strip: the
// strip's halves join across the plane, and the strip then takes in the pair beside it (the
// base is flat: the union passes, its own mirror image, convex); the side and the base do not
// join (the closed cone does not lie flat). Told not to, the pair stays.
TEST(MirrorHalves, APieceItsOwnMirrorImageTakesInThePairBesideIt) {
  constexpr int rings = 8;
  for (bool absorb : {true, false}) {
    Mirror_plane plane;
    plane.normal = Vector_3(1, 0, 0);
    Prepared_mesh prepared =
        make_mirror_symmetric(prepare_mesh(test::soup_of(cone(rings, 32)), Preparation_options{false}), plane);
    Surface_mesh& mesh = prepared.mesh;
    const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
    std::vector<std::size_t> label(mesh.number_of_faces());
    std::size_t base_faces = 0;
    for (Face_index f : mesh.faces()) {
      const Point_3 c = face_centroid(mesh, f);
      const std::size_t part = c.z() > 1e-9 ? 0 : std::abs(c.x()) < 0.3 ? 1 : 2;  // side, strip, rest
      label[f] = 3 * static_cast<std::size_t>(side[f]) + part;
      base_faces += part != 0;
    }
    std::vector<Flattened_patch> pieces = kept_half_pieces(prepared, plane, label, 6);
    ASSERT_EQ(pieces.size(), 6u);
    Developable_patch_options test;
    test.local.test.threshold = 0.05;
    Mirror_pair_merge_options merge;
    merge.absorb_into_symmetric_pieces = absorb;
    merge.split_gain = std::numeric_limits<double>::infinity();  // the darted side stays whole
    const Mirror_pair_merge_result merged = merge_mirror_pairs(prepared, pieces, test, {}, merge);
    EXPECT_EQ(merged.merged, 2u);  // the side with its centre dart, the strip whole
    EXPECT_EQ(merged.darted, 1u);
    EXPECT_EQ(merged.absorbed, absorb ? 1u : 0u);
    ASSERT_EQ(pieces.size(), absorb ? 2u : 4u);
    const Surface_mesh& joined = prepared.mesh;
    const auto seams = joined.property_map<Edge_index, bool>("e:seam").first;
    const auto seam_vertices = joined.property_map<Vertex_index, bool>("v:seam").first;
    const auto hard = joined.property_map<Edge_index, bool>("e:hard_seam").first;
    bool whole_base = false;
    for (const Flattened_patch& p : pieces) {
      const Patch_view view(joined, seams, seam_vertices, p.faces);
      EXPECT_TRUE(view.is_disc());
      EXPECT_LE(p.delta, 0.05);
      EXPECT_EQ(p.flipped_faces, 0u);
      std::size_t in_base = 0;
      for (Face_index f : p.faces) in_base += face_centroid(joined, f).z() < 1e-9;
      whole_base = whole_base || (in_base == base_faces && p.faces.size() == base_faces);
      // A piece its own mirror image is laid out so: each face as large as its image.
      const auto mirror = joined.property_map<Vertex_index, Vertex_index>("v:mirror_vertex").first;
      const auto joined_side = joined.property_map<Face_index, int>("f:mirror_side").first;
      const bool across_plane = std::any_of(p.faces.begin(), p.faces.end(), [&](Face_index f) { return joined_side[f] == 1; }) &&
                                std::any_of(p.faces.begin(), p.faces.end(), [&](Face_index f) { return joined_side[f] == 0; });
      for (std::size_t f = 0; across_plane && f < p.faces.size(); ++f) {
        const Halfedge_index h = joined.halfedge(p.faces[f]);
        const Halfedge_index across = joined.halfedge(mirror[joined.target(h)], mirror[joined.source(h)]);
        ASSERT_NE(across, Halfedge_index());
        const int image = view.local_face(joined.face(across));
        ASSERT_GE(image, 0);
        EXPECT_NEAR(flattened_area(view, p.uv, f), flattened_area(view, p.uv, static_cast<std::size_t>(image)),
                    1e-9 * std::abs(flattened_area(view, p.uv, f)));
      }
    }
    EXPECT_EQ(whole_base, absorb);
    // No seam inside the base once it is one piece; the plane a hard seam only where it stays one.
    std::size_t base_seams = 0;
    for (Edge_index e : joined.edges()) {
      EXPECT_TRUE(!hard[e] || seams[e]);
      const Halfedge_index h = joined.halfedge(e);
      const bool in_base = joined.point(joined.source(h)).z() < 1e-9 && joined.point(joined.target(h)).z() < 1e-9 &&
                           std::hypot(joined.point(joined.source(h)).x(), joined.point(joined.source(h)).y()) < 1 - 1e-9;
      base_seams += in_base && seams[e];
    }
    if (absorb) EXPECT_EQ(base_seams, 0u);
    else EXPECT_GT(base_seams, 0u);
  }
}

// Seam chains of input vertices on the symmetric mesh: a vertex of the kept half is itself, one
// of the half the image replaced the image vertex at its place (the triceratops is exactly
// symmetric), and every chain comes with its mirror image.
TEST(MirrorHalves, SeamChainsFindTheirVerticesAndTheirMirrorImages) {
  const Prepared_mesh& input = triceratops();
  const Mirror_plane plane = find_mirror_symmetry(input.mesh).plane;
  const Prepared_mesh sym = make_mirror_symmetric(input, plane);
  const std::vector<std::vector<std::size_t>> chains{{0, 1500}, {200, 2500}};  // data/triceratops_seams.txt
  const std::vector<std::vector<Vertex_index>> working = working_vertex_chains(sym, chains);
  ASSERT_EQ(working.size(), 4u);
  const auto input_point = input_point_map(sym.mesh);
  const auto mirror = sym.mesh.property_map<Vertex_index, Vertex_index>("v:mirror_vertex").first;
  const double diagonal = bbox_diagonal(sym.mesh);
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t k = 0; k < chains[c].size(); ++k) {
      const Vertex_index v = working[c][k];
      EXPECT_LT(std::sqrt(CGAL::squared_distance(input_point[v], sym.input_points[chains[c][k]])), 1e-6 * diagonal);
      EXPECT_EQ(working[2 + c][k], mirror[v]);
      EXPECT_LT(std::sqrt(CGAL::squared_distance(sym.mesh.point(mirror[v]), plane.reflect(sym.mesh.point(v)))),
                1e-9 * diagonal);
    }
  // Some of them lie on the half the image replaced.
  const auto input_index = input_vertex_index_map(sym.mesh);
  std::size_t replaced = 0;
  for (std::size_t c = 0; c < 2; ++c)
    for (Vertex_index v : working[c]) replaced += input_index[v] == std::numeric_limits<std::size_t>::max();
  EXPECT_GT(replaced, 0u);
}

// Edges put in order along the path they make, from one end; a loop, a branch or two paths
// apart make none.
TEST(MirrorHalves, EdgesAsOpenPath) {
  const Surface_mesh mesh = cone(4, 8);
  // Vertices: apex 0, centre 1, then the rings of 8 from 2 (side 1 … 4, base 3 … 1).
  auto vertex = [](int ring, int i) { return Vertex_index(static_cast<Surface_mesh::size_type>(2 + 8 * (ring - 1) + i)); };
  auto edge = [&](Vertex_index a, Vertex_index b) { return mesh.edge(mesh.halfedge(a, b)); };
  const std::vector<Edge_index> generator{edge(Vertex_index(0), vertex(1, 0)), edge(vertex(1, 0), vertex(2, 0)),
                                          edge(vertex(2, 0), vertex(3, 0)), edge(vertex(3, 0), vertex(4, 0))};
  const std::vector<Edge_index> path =
      internal::edges_as_open_path(mesh, {generator[2], generator[0], generator[3], generator[1]});
  ASSERT_EQ(path.size(), 4u);
  EXPECT_TRUE(path == generator || path == std::vector<Edge_index>(generator.rbegin(), generator.rend()));
  // From a given end: from the apex, the generator as it runs; from its other end, reversed.
  const std::vector<Edge_index> shuffled{generator[2], generator[0], generator[3], generator[1]};
  EXPECT_EQ(internal::edges_as_open_path(mesh, shuffled, Vertex_index(0)), generator);
  EXPECT_EQ(internal::edges_as_open_path(mesh, shuffled, vertex(4, 0)),
            std::vector<Edge_index>(generator.rbegin(), generator.rend()));
  std::vector<Edge_index> ring;
  for (int i = 0; i < 8; ++i) ring.push_back(edge(vertex(1, i), vertex(1, (i + 1) % 8)));
  EXPECT_TRUE(internal::edges_as_open_path(mesh, ring).empty());
  std::vector<Edge_index> branch = generator;
  branch.push_back(edge(vertex(2, 0), vertex(2, 1)));
  EXPECT_TRUE(internal::edges_as_open_path(mesh, branch).empty());
  EXPECT_TRUE(internal::edges_as_open_path(mesh, {generator[0], generator[2]}).empty());
  EXPECT_TRUE(internal::edges_as_open_path(mesh, {}).empty());
}

// A part of the toy on one side only (a small ball beside a big one) would be lost or
// doubled: the halves are refused.
TEST(MirrorHalves, KeepsEveryPartOfTheToyOrRefuses) {
  Surface_mesh two = test::icosphere(1, 2);
  const Surface_mesh small = test::icosphere(0.1, 1, Point_3(3, 0, 0));
  CGAL::copy_face_graph(small, two);
  const Prepared_mesh prepared = prepare_mesh(test::soup_of(two), Preparation_options{false});
  Mirror_plane plane;  // x = 0: the small ball lies on the positive side
  for (bool larger : {true, false}) {
    Mirror_half_options options;
    options.keep_larger_half = larger;
    plane.normal = larger ? Vector_3(1, 0, 0) : Vector_3(-1, 0, 0);  // kept: with it, without it
    EXPECT_THROW(make_mirror_symmetric(prepared, plane, options), Topology_error) << larger;
  }
}

namespace {

// The cone's base on the symmetric mesh, cut off its side: the faces, and its layout as it
// lies (z = 0: the layout is the base itself, exactly symmetric about x = 0).
struct Flat_base {
  Prepared_mesh prepared;
  std::vector<Face_index> faces;
};

Flat_base flat_base(const Mirror_plane& plane) {
  Flat_base base{make_mirror_symmetric(prepare_mesh(test::soup_of(cone(8, 32)), Preparation_options{false}), plane), {}};
  Surface_mesh& mesh = base.prepared.mesh;
  const internal::Seam_maps m(mesh);
  for (Face_index f : mesh.faces())
    if (face_centroid(mesh, f).z() < 1e-9) base.faces.push_back(f);
  for (Edge_index e : mesh.edges())
    if ((face_centroid(mesh, mesh.face(mesh.halfedge(e, 0))).z() < 1e-9) !=
        (face_centroid(mesh, mesh.face(mesh.halfedge(e, 1))).z() < 1e-9))
      set_seam(mesh, m.seams, m.seam_vertices, e, true);
  return base;
}

}  // namespace

// A flat disc across the plane folds along its diameter; a centre dart up the diameter leaves
// the fold shorter, and one that leaves less than min_fold_share of it is no fold; a layout
// that does not mirror exactly does not fold.
TEST(MirrorHalves, AFoldIsStraightAndLongEnough) {
  Mirror_plane plane;
  plane.normal = Vector_3(1, 0, 0);
  for (double dart_end : {-2.0, 0.0, 0.6}) {  // y where a dart from the rim at y = −1 ends (none)
    Flat_base base = flat_base(plane);
    Surface_mesh& mesh = base.prepared.mesh;
    const internal::Seam_maps m(mesh);
    for (Edge_index e : mesh.edges()) {
      const Point_3 p = mesh.point(mesh.vertex(e, 0)), q = mesh.point(mesh.vertex(e, 1));
      if (std::abs(p.x()) < 1e-12 && std::abs(q.x()) < 1e-12 && p.z() < 1e-9 && q.z() < 1e-9 &&
          std::max(p.y(), q.y()) <= dart_end + 1e-9)
        set_seam(mesh, m.seams, m.seam_vertices, e, true);
    }
    const Patch_view view(mesh, m.seams, m.seam_vertices, base.faces);
    ASSERT_TRUE(view.is_disc());
    std::vector<Eigen::Vector2d> uv;
    for (std::size_t w = 0; w < view.number_of_wedges(); ++w)
      uv.emplace_back(mesh.point(view.vertex(w)).x(), mesh.point(view.vertex(w)).y());
    const auto mirror = mesh.property_map<Vertex_index, Vertex_index>("v:mirror_vertex").first;
    const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
    // The fold: the whole diameter (2), from the dart's end up (1, or 0.5 from the ring at
    // y = 0.5): a share of 1, ½ or ¼.
    EXPECT_TRUE(internal::foldable_layout(view, mirror, side, uv, 0.1)) << dart_end;
    EXPECT_EQ(internal::foldable_layout(view, mirror, side, uv, 0.3), dart_end < 0.5) << dart_end;
    EXPECT_EQ(internal::foldable_layout(view, mirror, side, uv, 0.8), dart_end < -1) << dart_end;
    if (dart_end > -1) continue;
    // One point off its mirror image's: no fold.
    std::vector<Eigen::Vector2d> moved = uv;
    for (std::size_t w = 0; w < moved.size(); ++w)
      if (std::abs(moved[w].x()) > 0.3) {
        moved[w].x() += 0.01;
        break;
      }
    EXPECT_FALSE(internal::foldable_layout(view, mirror, side, moved, 0.3));
    // The far end of each half turned across the line (the layout still mirrors exactly, but
    // the halves overlap): no fold.
    std::vector<Eigen::Vector2d> crossed = uv;
    for (Eigen::Vector2d& q : crossed)
      if (q.y() > 0.5) q.x() = -q.x();
    EXPECT_TRUE(internal::foldable_layout(view, mirror, side, uv, 0.3));
    EXPECT_FALSE(internal::foldable_layout(view, mirror, side, crossed, 0.3));
  }
}

// The cone's side and base each joined across the plane (MirrorPairsJoinWithACentreDart…), then
// told that no fold is long enough: both are cut in two along the plane again, each into a
// mirror pair whose halves lie flat as mirror images, the plane a hard seam. Told not to,
// they stay whole.
TEST(MirrorHalves, APieceThatCannotBeFoldedIsCutInTwoAlongThePlane) {
  for (bool split : {true, false}) {
    Mirror_plane plane;
    Prepared_mesh prepared;
    std::vector<Flattened_patch> pieces = cone_side_and_base_pieces(prepared, plane, 8);
    Developable_patch_options test;
    test.local.test.threshold = 0.05;
    Mirror_pair_merge_options merge;
    merge.min_fold_share = 1.5;
    merge.split_unfoldable = split;
    const Mirror_pair_merge_result merged = merge_mirror_pairs(prepared, pieces, test, {}, merge);
    EXPECT_EQ(merged.merged, 2u);
    EXPECT_EQ(merged.split, split ? 2u : 0u);
    ASSERT_EQ(pieces.size(), split ? 4u : 2u);
    if (!split) continue;
    const Surface_mesh& joined = prepared.mesh;
    const auto seams = joined.property_map<Edge_index, bool>("e:seam").first;
    const auto seam_vertices = joined.property_map<Vertex_index, bool>("v:seam").first;
    const auto hard = joined.property_map<Edge_index, bool>("e:hard_seam").first;
    const auto joined_side = joined.property_map<Face_index, int>("f:mirror_side").first;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const Flattened_patch& p = pieces[k];
      for (Face_index f : p.faces) EXPECT_EQ(joined_side[f], static_cast<int>(k % 2)) << k;
      const Patch_view view(joined, seams, seam_vertices, p.faces);
      EXPECT_TRUE(view.is_disc()) << k;
      EXPECT_LE(p.delta, 0.05) << k;
      EXPECT_EQ(p.flipped_faces, 0u) << k;
    }
    // Each pair: as many faces, laid out as large.
    for (std::size_t k = 0; k < pieces.size(); k += 2) {
      ASSERT_EQ(pieces[k].faces.size(), pieces[k + 1].faces.size());
      double area[2] = {0, 0};
      for (std::size_t i : {k, k + 1}) {
        const Patch_view view(joined, seams, seam_vertices, pieces[i].faces);
        for (std::size_t f = 0; f < view.number_of_faces(); ++f) area[i - k] += flattened_area(view, pieces[i].uv, f);
      }
      EXPECT_GT(area[0], 0);
      EXPECT_NEAR(area[0], area[1], 1e-9 * area[0]);
    }
    // Every edge between the halves a hard seam.
    for (Edge_index e : joined.edges()) {
      const Halfedge_index h = joined.halfedge(e);
      if (joined.is_border(h) || joined.is_border(joined.opposite(h))) continue;
      if (joined_side[joined.face(h)] == joined_side[joined.face(joined.opposite(h))]) continue;
      EXPECT_TRUE(seams[e]);
      EXPECT_TRUE(hard[e]);
    }
  }
}

// A half annulus in the cone's base, from the rim inwards, centred on the plane: its halves
// are quarter annuli, nearly convex, and they join (the base is flat) into an arch whose
// solidity is far below theirs. The arch could go on the fold, but a piece more buys more
// shape than it costs: it is cut in two along the plane again, each half laid out as before,
// the plane a hard seam. With no gain asked for it is cut too; with an infinite price it stays
// one piece.
TEST(MirrorHalves, APieceWhoseHalvesAreBetterShapedIsCutInTwoAlongThePlane) {
  const auto in_arch = [](const Point_3& c) { return c.z() < 1e-9 && c.y() < 0 && std::hypot(c.x(), c.y()) > 0.375; };
  for (double gain : {0.003, 0.0, std::numeric_limits<double>::infinity()}) {
    Mirror_plane plane;
    plane.normal = Vector_3(1, 0, 0);
    Prepared_mesh prepared =
        make_mirror_symmetric(prepare_mesh(test::soup_of(cone(8, 32)), Preparation_options{false}), plane);
    Surface_mesh& mesh = prepared.mesh;
    const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
    std::vector<std::size_t> label(mesh.number_of_faces());
    for (Face_index f : mesh.faces()) {
      const Point_3 c = face_centroid(mesh, f);
      const std::size_t part = c.z() > 1e-9 ? 0 : in_arch(c) ? 1 : 2;  // side, arch, the rest of the base
      label[f] = 3 * static_cast<std::size_t>(side[f]) + part;
    }
    std::vector<Flattened_patch> pieces = kept_half_pieces(prepared, plane, label, 6);
    ASSERT_EQ(pieces.size(), 6u);
    const std::vector<Face_index> half_faces = pieces[2].faces;  // the arch's half on the kept side
    Developable_patch_options test;
    test.local.test.threshold = 0.05;
    Mirror_pair_merge_options merge;
    merge.absorb_into_symmetric_pieces = false;  // else the base takes the arch back in
    merge.split_gain = gain;
    const Mirror_pair_merge_result merged = merge_mirror_pairs(prepared, pieces, test, {}, merge);
    const bool cut = gain < std::numeric_limits<double>::infinity();
    EXPECT_GE(merged.merged, 1u) << gain;
    if (cut) EXPECT_GE(merged.split_for_shape, 1u) << gain;  // the cone's side may be cut too
    else EXPECT_EQ(merged.split_for_shape, 0u) << gain;
    const Surface_mesh& joined = prepared.mesh;
    const auto seams = joined.property_map<Edge_index, bool>("e:seam").first;
    const auto seam_vertices = joined.property_map<Vertex_index, bool>("v:seam").first;
    const auto hard = joined.property_map<Edge_index, bool>("e:hard_seam").first;
    std::vector<const Flattened_patch*> arch;
    for (const Flattened_patch& p : pieces)
      if (in_arch(face_centroid(joined, p.faces.front()))) arch.push_back(&p);
    ASSERT_EQ(arch.size(), cut ? 2u : 1u) << gain;
    Compact_shape judge;
    for (const Flattened_patch* p : arch) {
      const Patch_view view(joined, seams, seam_vertices, p->faces);
      EXPECT_TRUE(view.is_disc());
      EXPECT_LE(p->delta, 0.05);
      EXPECT_EQ(p->flipped_faces, 0u);
      const Piece_shape shape = judge(view, p->uv);
      // A quarter annulus of radii 3/8 and 1: solidity 0.94; the half annulus 0.86 (less on
      // the mesh, whose outline is a polygon).
      if (cut) EXPECT_GT(shape.solidity, 0.88) << gain;
      else EXPECT_LT(shape.solidity, 0.88) << gain;
    }
    if (!cut) continue;
    // The kept half: the faces it had before the merge.
    std::vector<Face_index> expected = half_faces, got = arch[0]->faces;
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, expected);
    // Every edge between the arch's halves a hard seam.
    const auto joined_side = joined.property_map<Face_index, int>("f:mirror_side").first;
    std::size_t plane_edges = 0;
    for (Face_index f : arch[0]->faces)
      for (Halfedge_index h : CGAL::halfedges_around_face(joined.halfedge(f), joined)) {
        const Face_index g = joined.face(joined.opposite(h));
        if (g == Surface_mesh::null_face() || joined_side[g] == joined_side[f]) continue;
        ++plane_edges;
        EXPECT_TRUE(seams[joined.edge(h)]);
        EXPECT_TRUE(hard[joined.edge(h)]);
      }
    EXPECT_GT(plane_edges, 0u);
  }
}

// A band round a capsule's middle, cut by the plane through its axis: its halves meet along
// two runs, and their union is a ring. Joined along one run, the other staying a seam (a
// centre-back seam), it unrolls flat: one piece, a disc within h.
TEST(MirrorHalves, APairMeetingAlongTwoRunsJoinsAlongOne) {
  Mirror_plane plane;
  plane.normal = Vector_3(0, 0, 1);
  Prepared_mesh prepared =
      make_mirror_symmetric(prepare_mesh(test::soup_of(test::capsule(0.5, 1.0)), Preparation_options{false}), plane);
  Surface_mesh& mesh = prepared.mesh;
  const auto side = mesh.property_map<Face_index, int>("f:mirror_side").first;
  std::vector<std::size_t> label(mesh.number_of_faces());
  std::size_t band_faces = 0;
  for (Face_index f : mesh.faces()) {
    const double x = face_centroid(mesh, f).x();
    const std::size_t part = x < -0.5 ? 0 : x < 0.5 ? 1 : 2;
    label[f] = 3 * static_cast<std::size_t>(side[f]) + part;
    band_faces += part == 1;
  }
  std::vector<Flattened_patch> pieces = kept_half_pieces(prepared, plane, label, 6);
  Developable_patch_options test;
  test.local.test.threshold = 0.05;
  merge_mirror_pairs(prepared, pieces, test);
  const Surface_mesh& joined = prepared.mesh;
  const auto seams = joined.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = joined.property_map<Vertex_index, bool>("v:seam").first;
  const auto band = std::find_if(pieces.begin(), pieces.end(), [&](const Flattened_patch& p) {
    return std::abs(face_centroid(joined, p.faces.front()).x()) < 0.5;
  });
  ASSERT_NE(band, pieces.end());
  ASSERT_EQ(band->faces.size(), band_faces);
  for (Face_index f : band->faces) EXPECT_LT(std::abs(face_centroid(joined, f).x()), 0.5);
  const Patch_view view(joined, seams, seam_vertices, band->faces);
  EXPECT_TRUE(view.is_disc());
  EXPECT_LE(band->delta, 0.05);
  EXPECT_EQ(band->flipped_faces, 0u);
  // The plane's edges inside the band: those of one run seams, the other's not.
  std::array<std::size_t, 2> run_seams{0, 0}, run_edges{0, 0};
  for (Edge_index e : joined.edges()) {
    const Point_3 p = joined.point(joined.vertex(e, 0)), q = joined.point(joined.vertex(e, 1));
    if (std::abs(p.z()) > 1e-12 || std::abs(q.z()) > 1e-12 || std::abs(p.x() - q.x()) < 1e-12) continue;
    if (std::max(std::abs(p.x()), std::abs(q.x())) > 0.5 + 1e-9) continue;
    const std::size_t run = p.y() > 0 ? 0 : 1;
    ++run_edges[run];
    run_seams[run] += seams[e];
  }
  EXPECT_GT(run_edges[0], 0u);
  EXPECT_EQ(run_edges[0], run_edges[1]);
  EXPECT_TRUE((run_seams[0] == run_edges[0] && run_seams[1] == 0) || (run_seams[1] == run_edges[1] && run_seams[0] == 0))
      << run_seams[0] << " " << run_seams[1];
}
