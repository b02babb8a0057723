// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>

#include <CGAL/IO/PLY.h>
#include <Eigen/Geometry>
#include <CGAL/IO/STL.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

using namespace plushseg;
using plushseg::test::Temporary_directory;

namespace {

// The error message of load_mesh(path), or "" when it succeeds.
std::string load_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const Input_error& e) {
    return e.what();
  }
  return "";
}

// A file that must be refused, and a part of the one-line message it must get.
struct Refused_file {
  std::string name, contents, expected;
};

// Writes each file into `dir` and checks its message: it contains the expected part, starts
// with the path and is one line.
void expect_refused_with_one_line(const Temporary_directory& dir, const std::vector<Refused_file>& cases) {
  for (const Refused_file& c : cases) {
    const std::string path = dir.write(c.name, c.contents);
    const std::string message = load_error(path);
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": got \"" << message << "\"";
    EXPECT_EQ(message.rfind(path, 0), 0u) << c.name << ": message must start with the path";
    EXPECT_EQ(message.find('\n'), std::string::npos) << c.name;
  }
}

double bbox_diagonal(const Surface_mesh& mesh) {
  CGAL::Bbox_3 box;
  for (Vertex_index v : mesh.vertices()) box += mesh.point(v).bbox();
  return std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                   CGAL::square(box.zmax() - box.zmin()));
}

}  // namespace

TEST(MeshPreparation, ReadsEveryDataMeshAsAClosedManifold) {
  for (const char* name : {"triceratops.off", "dino.off", "stuffedtoy.obj", "torus.obj"}) {
    const Prepared_mesh m = load_mesh(test::data_path(name));
    EXPECT_TRUE(m.report.closed) << name;
    EXPECT_EQ(m.report.components, 1u) << name;
    EXPECT_EQ(m.report.vertices, m.report.input_vertices) << name;
    EXPECT_EQ(m.report.faces, m.report.input_faces) << name;
    EXPECT_NEAR(bbox_diagonal(m.mesh), 1.0, 1e-9) << name;
    EXPECT_TRUE(CGAL::is_triangle_mesh(m.mesh));
  }
}

TEST(MeshPreparation, ReadsCoffWithColours) {
  const Prepared_mesh m = load_mesh(test::data_path("dino.off"));
  EXPECT_EQ(m.report.input_vertices, 3916u);
  EXPECT_EQ(m.report.input_faces, 7828u);
}

TEST(MeshPreparation, ReadsEveryFormatToTheSameMesh) {
  Temporary_directory dir;
  const Surface_mesh sphere = test::icosphere(1.0, 1);
  const Polygon_soup soup = test::soup_of(sphere);
  const std::string off = dir.write("s.off", test::off_text(soup));
  std::string noff = test::off_text(soup);
  {  // NOFF: a normal after every vertex
    std::ostringstream out;
    out.precision(17);
    out << "NOFF\n" << soup.points.size() << ' ' << soup.polygons.size() << " 0\n";
    for (const Point_3& p : soup.points)
      out << p.x() << ' ' << p.y() << ' ' << p.z() << " 0 0 1\n";
    for (const auto& polygon : soup.polygons)
      out << "3 " << polygon[0] << ' ' << polygon[1] << ' ' << polygon[2] << '\n';
    noff = out.str();
  }
  dir.write("s_normals.off", noff);
  {
    std::ostringstream obj;
    obj.precision(17);
    for (const Point_3& p : soup.points) obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    obj << "vn 0 0 1\n";
    for (const auto& polygon : soup.polygons)
      obj << "f " << polygon[0] + 1 << "//1 " << polygon[1] + 1 << "//1 " << polygon[2] + 1 << "//1\n";
    dir.write("s.obj", obj.str());
  }
  {
    std::ofstream ply(dir.file("s.ply"), std::ios::binary);
    CGAL::IO::set_binary_mode(ply);
    CGAL::IO::write_PLY(ply, soup.points, soup.polygons);
  }
  {
    std::ofstream stl(dir.file("s.stl"), std::ios::binary);
    CGAL::IO::set_binary_mode(stl);
    CGAL::IO::write_STL(stl, soup.points, soup.polygons);
  }
  {
    std::ofstream stl(dir.file("s_ascii.STL"));
    CGAL::IO::set_ascii_mode(stl);
    stl.precision(17);
    CGAL::IO::write_STL(stl, soup.points, soup.polygons);
  }
  for (const char* name : {"s.off", "s_normals.off", "s.obj", "s.ply", "s.stl", "s_ascii.STL"}) {
    const Prepared_mesh m = load_mesh(dir.file(name));
    EXPECT_EQ(m.report.vertices, sphere.number_of_vertices()) << name;
    EXPECT_EQ(m.report.faces, sphere.number_of_faces()) << name;
    EXPECT_TRUE(m.report.closed) << name;
    EXPECT_EQ(m.report.euler_characteristic, 2) << name;
  }
  // STL stores each triangle's corners separately: they merge back into shared vertices.
  EXPECT_EQ(load_mesh(dir.file("s.stl")).report.duplicate_vertices_merged, 0u);  // CGAL merges
}

TEST(MeshPreparation, TriangulatesPolygons) {
  const Prepared_mesh m = prepare_mesh(test::cube_soup());
  EXPECT_EQ(m.report.polygons_triangulated, 6u);
  EXPECT_EQ(m.report.triangles_from_polygons, 12u);
  EXPECT_EQ(m.report.faces, 12u);
  EXPECT_EQ(m.report.euler_characteristic, 2);
  EXPECT_TRUE(m.report.closed);
  // Each triangle knows its quad.
  std::vector<int> per_quad(6, 0);
  const auto face = input_face_index_map(m.mesh);
  for (Face_index f : m.mesh.faces()) ++per_quad[face[f]];
  for (int n : per_quad) EXPECT_EQ(n, 2);
  // A hexagon (n - 2 = 4 triangles), kept planar and oriented as given.
  Polygon_soup hexagon;
  for (int k = 0; k < 6; ++k)
    hexagon.points.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0);
  hexagon.polygons = {{0, 1, 2, 3, 4, 5}};
  const Prepared_mesh h = prepare_mesh(hexagon);
  EXPECT_EQ(h.report.faces, 4u);
  EXPECT_EQ(h.report.border_edges, 6u);
  for (Face_index f : h.mesh.faces()) {
    const auto c = h.mesh.halfedge(f);
    const Vector_3 n = CGAL::cross_product(
        h.mesh.point(h.mesh.target(c)) - h.mesh.point(h.mesh.source(c)),
        h.mesh.point(h.mesh.target(h.mesh.next(c))) - h.mesh.point(h.mesh.target(c)));
    EXPECT_GT(n.z(), 0);  // counter-clockwise as the input
  }
}

TEST(MeshPreparation, RepairsDuplicatesDegeneraciesAndIsolatedVertices) {
  Polygon_soup soup = test::soup_of(test::icosphere(1.0, 1));
  const std::size_t faces = soup.polygons.size();
  const std::size_t vertices = soup.points.size();
  soup.points.push_back(Point_3(5, 5, 5));                       // isolated
  soup.points.push_back(soup.points[0]);                         // duplicate of vertex 0
  soup.polygons.push_back({0, 1, 1});                            // repeated corner
  soup.polygons.push_back(soup.polygons[3]);                     // duplicate face
  std::rotate(soup.polygons.back().begin(), soup.polygons.back().begin() + 1,
              soup.polygons.back().end());
  const Prepared_mesh m = prepare_mesh(soup);
  EXPECT_EQ(m.report.duplicate_vertices_merged, 1u);
  EXPECT_EQ(m.report.isolated_vertices_removed, 1u);
  EXPECT_EQ(m.report.degenerate_faces_removed, 1u);
  EXPECT_EQ(m.report.duplicate_faces_removed, 1u);
  EXPECT_EQ(m.report.vertices, vertices);
  EXPECT_EQ(m.report.faces, faces);
  EXPECT_TRUE(m.report.closed);
}

TEST(MeshPreparation, ZeroAreaTriangleInAClosedMeshIsRemoved) {
  // A closed mesh with a needle cap: vertex 4 lies exactly on edge (0, 1).
  Polygon_soup soup;
  soup.points = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 0, 0}};
  // Faces around 4: split the faces (0,1,3) and (1,0,2) at 4 on one side only, and close the
  // other side with the degenerate triangle (0, 4, 1).
  soup.polygons = {{0, 4, 3}, {4, 1, 3}, {1, 2, 3}, {2, 0, 3}, {1, 0, 2}, {0, 1, 4}};
  Prepared_mesh m;
  ASSERT_NO_THROW(m = prepare_mesh(soup));
  EXPECT_GE(m.report.degenerate_faces_removed, 1u);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m.mesh));
  EXPECT_TRUE(m.report.closed);
  EXPECT_EQ(m.report.euler_characteristic, 2);
}

TEST(MeshPreparation, SplitsNonManifoldVertices) {
  // Two tetrahedra touching at one vertex.
  Polygon_soup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  soup.polygons = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                   {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}};
  const Prepared_mesh m = prepare_mesh(soup);
  EXPECT_EQ(m.report.non_manifold_vertices_split, 1u);
  EXPECT_EQ(m.report.vertices, 8u);
  EXPECT_EQ(m.report.components, 2u);
  EXPECT_TRUE(m.report.closed);
  // Both copies map back to input vertex 0 at its input position.
  const auto index = input_vertex_index_map(m.mesh);
  int copies = 0;
  for (Vertex_index v : m.mesh.vertices()) copies += index[v] == 0;
  EXPECT_EQ(copies, 2);
}

TEST(MeshPreparation, OrientsInconsistentFacesOutward) {
  Polygon_soup soup = test::soup_of(test::icosphere(1.0, 1));
  for (std::size_t f = 0; f < soup.polygons.size(); f += 3)
    std::reverse(soup.polygons[f].begin(), soup.polygons[f].end());
  const Prepared_mesh m = prepare_mesh(soup);
  EXPECT_GT(m.report.faces_reoriented, 0u);
  EXPECT_TRUE(m.report.closed);
  double volume = 0;  // positive when outward
  for (Face_index f : m.mesh.faces()) {
    const auto h = m.mesh.halfedge(f);
    const Point_3 &a = m.mesh.point(m.mesh.source(h)), &b = m.mesh.point(m.mesh.target(h)),
                  &c = m.mesh.point(m.mesh.target(m.mesh.next(h)));
    volume += CGAL::scalar_product(a - CGAL::ORIGIN, CGAL::cross_product(b - CGAL::ORIGIN, c - CGAL::ORIGIN)) / 6;
  }
  EXPECT_GT(volume, 0);
}

TEST(MeshPreparation, NormalisesAndMapsBackExactly) {
  Polygon_soup soup = test::soup_of(test::icosphere(3.0, 2, Point_3(100, -20, 7)));
  const Prepared_mesh m = prepare_mesh(soup);
  EXPECT_NEAR(bbox_diagonal(m.mesh), 1.0, 1e-9);
  const auto index = input_vertex_index_map(m.mesh);
  const auto point = input_point_map(m.mesh);
  for (Vertex_index v : m.mesh.vertices()) {
    EXPECT_EQ(point[v], soup.points[index[v]]);  // bit for bit
    // The working copy is rounded to 2^-32 of the diagonal (about 10.4 here).
    const Point_3 back = m.normalization.to_input(m.mesh.point(v));
    EXPECT_NEAR(back.x(), point[v].x(), 1e-8);
    EXPECT_NEAR(back.y(), point[v].y(), 1e-8);
    EXPECT_NEAR(back.z(), point[v].z(), 1e-8);
  }
}

TEST(MeshPreparation, WorkingMeshIgnoresRotationScaleAndPlacement) {
  Polygon_soup soup = read_polygon_soup_file(test::data_path("cow.off"));
  Polygon_soup moved = soup;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(-1, 0.5, 3).normalized()).toRotationMatrix();
  for (Point_3& p : moved.points) {
    const Eigen::Vector3d q = 13.0 * (rotation * Eigen::Vector3d(p.x(), p.y(), p.z())) +
                              Eigen::Vector3d(-4, 7, 10);
    p = Point_3(q.x(), q.y(), q.z());
  }
  const Prepared_mesh a = prepare_mesh(soup), b = prepare_mesh(moved);
  std::size_t identical = 0;
  for (Vertex_index v : a.mesh.vertices()) identical += a.mesh.point(v) == b.mesh.point(v);
  // Bit for bit, but for a coordinate that falls within rounding noise of a grid tie (the
  // input's own precision limits this: far from the origin, fewer digits describe the shape).
  EXPECT_GE(identical + 2, a.mesh.number_of_vertices());
  EXPECT_EQ(input_vertex_index_map(a.mesh)[Vertex_index(0)],
            input_vertex_index_map(b.mesh)[Vertex_index(0)]);
}

TEST(MeshPreparation, CanonicalOrderIgnoresTheInputNumbering) {
  Polygon_soup soup = test::soup_of(test::icosphere(1.0, 2));
  for (Point_3& p : soup.points) p = Point_3(p.x() * 2, p.y(), p.z() * 0.5);  // break symmetry
  Polygon_soup shuffled = soup;
  std::vector<std::size_t> permutation(soup.points.size());
  for (std::size_t i = 0; i < permutation.size(); ++i)
    permutation[i] = (i * 7919) % permutation.size();  // 7919 is prime: a bijection
  for (std::size_t i = 0; i < permutation.size(); ++i) shuffled.points[permutation[i]] = soup.points[i];
  for (auto& polygon : shuffled.polygons)
    for (std::size_t& v : polygon) v = permutation[v];
  std::reverse(shuffled.polygons.begin(), shuffled.polygons.end());
  const Prepared_mesh a = prepare_mesh(soup), b = prepare_mesh(shuffled);
  ASSERT_EQ(a.mesh.number_of_vertices(), b.mesh.number_of_vertices());
  for (Vertex_index v : a.mesh.vertices()) EXPECT_EQ(a.mesh.point(v), b.mesh.point(v));
  for (Face_index f : a.mesh.faces())
    EXPECT_EQ(a.mesh.target(a.mesh.halfedge(f)), b.mesh.target(b.mesh.halfedge(f)));
}

TEST(MeshPreparation, ReadsObjMaterialsAndGroupsAsLabels) {
  Temporary_directory dir;
  std::string obj = "mtllib x.mtl\n";
  const Polygon_soup cube = test::cube_soup();
  for (const Point_3& p : cube.points) obj += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  for (std::size_t f = 0; f < cube.polygons.size(); ++f) {
    obj += f == 0 ? "g top\nusemtl red\n" : (f == 1 ? "g rest\nusemtl blue\n" : "");
    obj += "f";
    for (std::size_t v : cube.polygons[f]) obj += " " + std::to_string(v + 1);
    obj += "\n";
  }
  const std::string path = dir.write("cube.obj", obj);
  const Prepared_mesh m = load_mesh(path);
  ASSERT_EQ(m.label_names.size(), 2u);
  EXPECT_EQ(m.label_names[0], "red");
  auto [labels, found] = m.mesh.property_map<Face_index, int>("f:input_label");
  ASSERT_TRUE(found);
  int red = 0;
  for (Face_index f : m.mesh.faces()) red += labels[f] == 0;
  EXPECT_EQ(red, 2);  // the first quad's two triangles
  Read_options groups;
  groups.labels = Face_label_source::obj_group;
  EXPECT_EQ(load_mesh(path, groups).label_names.at(0), "top");
  Read_options none;
  none.labels = Face_label_source::none;
  const Prepared_mesh unlabelled = load_mesh(path, none);
  EXPECT_FALSE((unlabelled.mesh.property_map<Face_index, int>("f:input_label").second));
}

TEST(MeshPreparation, ReadsPlyFaceLabels) {
  Temporary_directory dir;
  const Polygon_soup soup = test::soup_of(test::icosphere(1.0, 1));
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex " << soup.points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << soup.polygons.size() << "\nproperty list uchar int vertex_indices\nproperty int label\nend_header\n";
  ply.precision(17);
  for (const Point_3& p : soup.points) ply << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (std::size_t f = 0; f < soup.polygons.size(); ++f)
    ply << "3 " << soup.polygons[f][0] << ' ' << soup.polygons[f][1] << ' ' << soup.polygons[f][2]
        << ' ' << (soup.points[soup.polygons[f][0]].z() > 0 ? 1 : 0) << '\n';
  Read_options options;
  options.labels = Face_label_source::ply_property;
  const Prepared_mesh m = load_mesh(dir.write("labels.ply", ply.str()), options);
  auto [labels, found] = m.mesh.property_map<Face_index, int>("f:input_label");
  ASSERT_TRUE(found);
  std::size_t ones = 0;
  for (Face_index f : m.mesh.faces()) ones += labels[f] == 1;
  EXPECT_GT(ones, 0u);
  EXPECT_LT(ones, m.mesh.number_of_faces());
}

namespace {

// `value` as `size` bytes of the given endianness (host is little-endian on every CI machine,
// checked below).
template <class T>
void put_binary(std::string& out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

// A tetrahedron as PLY with what real files carry besides positions and corners: an element
// before the vertices, normals and colours, a face label, and 16-bit corner indices.
std::string tetrahedron_ply(const std::string& format) {
  const double points[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, 1}};
  const unsigned short faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  std::string out = "ply\r\nformat " + format + " 1.0\ncomment made by the test\nelement camera 1\n"
                    "property list uchar float view\nelement vertex 4\nproperty double x\nproperty float nx\n"
                    "property double y\nproperty double z\nproperty uchar red\nelement face 4\n"
                    "property uchar label\nproperty list ushort ushort vertex_indices\nend_header\n";
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  if (ascii) {
    out += "2 0.5 0.25\n";
    for (const auto& p : points) out += std::to_string(p[0]) + " 0 " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " 255\n";
    for (int f = 0; f < 4; ++f)
      out += std::to_string(f == 3 ? 7 : 2) + " 3 " + std::to_string(faces[f][0]) + " " + std::to_string(faces[f][1]) + " " +
             std::to_string(faces[f][2]) + "\n";
    return out;
  }
  put_binary<unsigned char>(out, 2, big);
  put_binary<float>(out, 0.5f, big);
  put_binary<float>(out, 0.25f, big);
  for (const auto& p : points) {
    put_binary<double>(out, p[0], big);
    put_binary<float>(out, 0.0f, big);
    put_binary<double>(out, p[1], big);
    put_binary<double>(out, p[2], big);
    put_binary<unsigned char>(out, 255, big);
  }
  for (int f = 0; f < 4; ++f) {
    put_binary<unsigned char>(out, f == 3 ? 7 : 2, big);
    put_binary<unsigned short>(out, 3, big);
    for (unsigned short v : faces[f]) put_binary<unsigned short>(out, v, big);
  }
  return out;
}

}  // namespace

TEST(MeshPreparation, ReadsPlyInEveryEncodingWithExtraElementsAndProperties) {
  const std::uint16_t probe = 1;
  ASSERT_EQ(*reinterpret_cast<const unsigned char*>(&probe), 1) << "the test writes little-endian by memcpy";
  Temporary_directory dir;
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const std::string path = dir.write(format + ".ply", tetrahedron_ply(format));
    Read_options options;
    options.labels = Face_label_source::ply_property;
    const Polygon_soup soup = read_polygon_soup_file(path, options);
    ASSERT_EQ(soup.points.size(), 4u) << format;
    EXPECT_EQ(soup.points[3], Point_3(0.25, 0.25, 1)) << format;
    ASSERT_EQ(soup.polygons.size(), 4u) << format;
    EXPECT_EQ(soup.polygons[2], (std::vector<std::size_t>{1, 2, 3})) << format;
    // Label values 2 and 7 become labels 0 and 1.
    EXPECT_EQ(soup.face_labels, (std::vector<int>{0, 0, 0, 1})) << format;
    EXPECT_EQ(soup.label_names, (std::vector<std::string>{"label 2", "label 7"})) << format;
    const Prepared_mesh m = load_mesh(path, options);
    EXPECT_TRUE(m.report.closed) << format;
    EXPECT_EQ(m.report.faces, 4u) << format;
    options.labels = Face_label_source::none;
    EXPECT_TRUE(read_polygon_soup_file(path, options).face_labels.empty()) << format;
  }
}

TEST(MeshPreparation, RejectsMalformedPlyWithOneClearLine) {
  Temporary_directory dir;
  const std::string good = tetrahedron_ply("binary_little_endian");
  const std::string header_end = "end_header\n";
  const std::size_t data = good.find(header_end) + header_end.size();
  std::string huge_list = good.substr(0, data + 9 + 4 * 29 + 1);  // camera, vertices, a label
  put_binary<unsigned short>(huge_list, 60000, false);
  expect_refused_with_one_line(dir, {
      {"magic.ply", "plx\nformat ascii 1.0\nend_header\n", "does not start with 'ply'"},
      {"no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header"},
      {"no_format.ply", "ply\nelement vertex 0\nend_header\n", "no format line"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
      {"property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "a property before any element"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "unknown property type"},
      {"list_count.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n",
       "integer count type"},
      {"huge_count.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nend_header\n", "cannot hold"},
      {"no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 0\n"
                 "property list uchar int vertex_indices\nend_header\n0\n", "no x, y and z"},
      {"truncated.ply", good.substr(0, good.size() - 3), "truncated or malformed: element 'face' 3"},
      {"huge_list.ply", huge_list, "the length of list 'vertex_indices'"},
      {"negative.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       "has a corner that is not a vertex index"},
      {"word_for_number.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 zero 0\n",
       "element 'vertex' 0, property 'y'"},
  });
}

TEST(MeshPreparation, RejectsWhatCannotBeUsedWithOneClearLine) {
  Temporary_directory dir;
  const std::string tetra = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  expect_refused_with_one_line(dir, {
      {"empty.off", "", "the file is empty"},
      {"text.off", "this is not a mesh\n", "not a"},
      {"truncated.off", tetra.substr(0, tetra.size() - 20), "truncated"},
      {"truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0 0", "not a valid obj file"},
      {"short_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", "nothing is left"},
      {"mesh.xyz", tetra, "unsupported file type '.xyz'"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "not a finite"},
      {"inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "is not a finite coordinate"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "refers to vertex 7"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "refers to vertex 3"},
      {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
      {"degenerate.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n3 0 0 1\n",
       "nothing is left"},
      {"binary.stl", std::string(30, '\0'), "not a"},
      {"garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n", "no faces"},
      // Found by fuzzing: CGAL 5.5's OFF scanner has undefined behaviour on these.
      {"negative_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n",
       "face 0 does not start with a vertex count from 0 to 3"},
      {"negative_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "face 0 has a corner that is not"},
      {"huge_counts.off", "OFF\n2000000000 1 0\n0 0 0\n", "do not fit a file of"},
      {"short_colours.off", "COFF\n4 55 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n3 0 1 2\n",
       "truncated: the file ends at face 1"},
  });
  EXPECT_NE(load_error(dir.file("missing.off")).find("no such file"), std::string::npos);
  EXPECT_NE(load_error(dir.path().string()).find("is a directory"), std::string::npos);
}
