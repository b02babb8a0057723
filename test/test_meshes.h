// SPDX-License-Identifier: GPL-3.0-or-later
//
// Procedural meshes whose answers are known in closed form, and access to data/.
#pragma once

#include <plushseg/mesh_preparation.h>
#include <plushseg/seam_curves.h>
#include <plushseg/types.h>

#include <CGAL/boost/graph/generators.h>
#include <Eigen/Dense>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <array>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace plushseg::test {

inline std::string data_path(const std::string& name) {
  return std::string(PLUSHSEG_DATA_DIR) + "/" + name;
}

/// A fresh temporary directory, removed when the object goes away.
class Temporary_directory {
 public:
  Temporary_directory() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("plushseg-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~Temporary_directory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& contents) const {
    std::ofstream out(file(name), std::ios::binary);
    out << contents;
    return file(name);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// An icosahedron refined `levels` times by Loop-free midpoint subdivision, projected onto the
/// sphere of radius `radius` around `center`.
inline Surface_mesh icosphere(double radius, int levels, Point_3 center = CGAL::ORIGIN) {
  Surface_mesh mesh;
  CGAL::make_icosahedron(mesh, Point_3(0, 0, 0), 1.0);
  for (int k = 0; k < levels; ++k) {
    // Split every edge at its midpoint, then each triangle into four.
    Surface_mesh refined;
    std::map<std::pair<std::size_t, std::size_t>, Vertex_index> midpoint;
    std::vector<Vertex_index> old_to_new(mesh.number_of_vertices());
    for (Vertex_index v : mesh.vertices()) old_to_new[v] = refined.add_vertex(mesh.point(v));
    auto mid = [&](Vertex_index a, Vertex_index b) {
      const std::size_t ia = a, ib = b;
      const std::pair<std::size_t, std::size_t> key(std::min(ia, ib), std::max(ia, ib));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const Point_3 m = CGAL::midpoint(mesh.point(a), mesh.point(b));
      return midpoint[key] = refined.add_vertex(m);
    };
    for (Face_index f : mesh.faces()) {
      Vertex_index c[3];
      int i = 0;
      for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) c[i++] = v;
      const Vertex_index ab = mid(c[0], c[1]), bc = mid(c[1], c[2]), ca = mid(c[2], c[0]);
      refined.add_face(old_to_new[c[0]], ab, ca);
      refined.add_face(old_to_new[c[1]], bc, ab);
      refined.add_face(old_to_new[c[2]], ca, bc);
      refined.add_face(ab, bc, ca);
    }
    mesh = std::move(refined);
  }
  for (Vertex_index v : mesh.vertices()) {
    const Vector_3 d = mesh.point(v) - CGAL::ORIGIN;
    mesh.point(v) = center + d * (radius / std::sqrt(d.squared_length()));
  }
  return mesh;
}

/// A closed capsule along the x axis: a cylinder of `radius` from x = -half_length to
/// +half_length with hemispherical caps. `around` vertices per ring.
inline Surface_mesh capsule(double radius, double half_length, int around = 24,
                            int along = 16, int cap_rings = 8) {
  Surface_mesh mesh;
  std::vector<std::vector<Vertex_index>> rings;
  auto ring = [&](double x, double r) {
    std::vector<Vertex_index> out;
    for (int k = 0; k < around; ++k) {
      const double t = 2 * M_PI * k / around;
      out.push_back(mesh.add_vertex(Point_3(x, r * std::cos(t), r * std::sin(t))));
    }
    rings.push_back(out);
  };
  for (int i = cap_rings - 1; i >= 1; --i) {  // left cap
    const double a = M_PI / 2 * i / cap_rings;
    ring(-half_length - radius * std::sin(a), radius * std::cos(a));
  }
  for (int i = 0; i <= along; ++i) ring(-half_length + 2 * half_length * i / along, radius);
  for (int i = 1; i < cap_rings; ++i) {  // right cap
    const double a = M_PI / 2 * i / cap_rings;
    ring(half_length + radius * std::sin(a), radius * std::cos(a));
  }
  const Vertex_index left = mesh.add_vertex(Point_3(-half_length - radius, 0, 0));
  const Vertex_index right = mesh.add_vertex(Point_3(half_length + radius, 0, 0));
  for (std::size_t r = 0; r + 1 < rings.size(); ++r)
    for (int k = 0; k < around; ++k) {
      const int k1 = (k + 1) % around;
      mesh.add_face(rings[r][k], rings[r][k1], rings[r + 1][k1]);
      mesh.add_face(rings[r][k], rings[r + 1][k1], rings[r + 1][k]);
    }
  for (int k = 0; k < around; ++k) {
    const int k1 = (k + 1) % around;
    mesh.add_face(left, rings.front()[k1], rings.front()[k]);
    mesh.add_face(right, rings.back()[k], rings.back()[k1]);
  }
  return mesh;
}

/// A disc-like patch on a polar grid: `rings` rings of `sectors` vertices around a centre
/// vertex, at position(s, t) for s = ring / rings in (0, 1] and angle t; the centre at
/// position(0, 0). Without the centre (`with_center` false) the innermost ring is a border:
/// an annulus. Faces are counter-clockwise seen from +z for a z-up position().
/// With `staggered`, odd rings are turned by half a sector (better triangles); without, the
/// vertices of a ray lie on one ruling, so that a triangulated cone is exactly developable.
template <class Position>
Surface_mesh polar_patch(int rings, int sectors, Position position, bool with_center = true,
                         bool staggered = true) {
  Surface_mesh mesh;
  std::vector<std::vector<Vertex_index>> ring(rings + 1);
  if (with_center) ring[0].push_back(mesh.add_vertex(position(0.0, 0.0)));
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < sectors; ++k)
      ring[r].push_back(mesh.add_vertex(
          position(static_cast<double>(r) / rings,
                   2 * M_PI * (k + (staggered ? 0.5 * (r % 2) : 0.0)) / sectors)));
  for (int k = 0; k < sectors && with_center; ++k)
    mesh.add_face(ring[0][0], ring[1][k], ring[1][(k + 1) % sectors]);
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < sectors; ++k) {
      const int k1 = (k + 1) % sectors;
      if (r % 2) {  // staggered rings: alternate the diagonal
        mesh.add_face(ring[r][k], ring[r + 1][k1], ring[r][k1]);
        mesh.add_face(ring[r][k], ring[r + 1][k], ring[r + 1][k1]);
      } else {
        mesh.add_face(ring[r][k], ring[r + 1][k], ring[r][k1]);
        mesh.add_face(ring[r][k1], ring[r + 1][k], ring[r + 1][k1]);
      }
    }
  return mesh;
}

/// Part of a cylinder of `radius` around the z axis: angle in [0, sweep], z in [0, height].
inline Surface_mesh cylinder_strip(double radius, double sweep, double height, int around,
                                   int along) {
  Surface_mesh mesh;
  std::vector<Vertex_index> v;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i <= around; ++i) {
      const double t = sweep * i / around;
      v.push_back(mesh.add_vertex(
          Point_3(radius * std::cos(t), radius * std::sin(t), height * j / along)));
    }
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const auto a = v[j * (around + 1) + i], b = v[j * (around + 1) + i + 1],
                 c = v[(j + 1) * (around + 1) + i], d = v[(j + 1) * (around + 1) + i + 1];
      if ((i + j) % 2) {
        mesh.add_face(a, b, d);
        mesh.add_face(a, d, c);
      } else {
        mesh.add_face(a, b, c);
        mesh.add_face(b, d, c);
      }
    }
  return mesh;
}

/// A cube with rounded edges: the Minkowski sum of the box [-a, a]³ and a ball of radius r,
/// from a cube grid of n × n quads per face (each split in two triangles).
inline Surface_mesh rounded_cube(double a, double r, int n) {
  Surface_mesh mesh;
  std::map<std::array<int, 3>, Vertex_index> index;
  auto vertex = [&](std::array<int, 3> g) {  // grid point in [0, n]³ on the cube surface
    auto it = index.find(g);
    if (it != index.end()) return it->second;
    Eigen::Vector3d p(2.0 * g[0] / n - 1, 2.0 * g[1] / n - 1, 2.0 * g[2] / n - 1);
    const Eigen::Vector3d box = p.cwiseMax(Eigen::Vector3d::Constant(-1)).cwiseMin(Eigen::Vector3d::Constant(1));
    // Push the point out from the inner box along the direction from its nearest point.
    const Eigen::Vector3d inner = (a + r) * p;
    const Eigen::Vector3d q = inner.cwiseMax(Eigen::Vector3d::Constant(-a)).cwiseMin(Eigen::Vector3d::Constant(a));
    Eigen::Vector3d d = inner - q;
    if (d.norm() < 1e-12) d = box;  // cannot happen on the surface grid
    const Eigen::Vector3d x = q + r * d.normalized();
    return index[g] = mesh.add_vertex(Point_3(x.x(), x.y(), x.z()));
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto corner = [&](int di, int dj) {
            std::array<int, 3> g;
            g[axis] = side * n;
            g[(axis + 1) % 3] = i + di;
            g[(axis + 2) % 3] = j + dj;
            return vertex(g);
          };
          const Vertex_index v00 = corner(0, 0), v10 = corner(1, 0), v01 = corner(0, 1), v11 = corner(1, 1);
          if (side == 1) {
            mesh.add_face(v00, v10, v11);
            mesh.add_face(v00, v11, v01);
          } else {
            mesh.add_face(v00, v11, v10);
            mesh.add_face(v00, v01, v11);
          }
        }
  return mesh;
}

/// The soup of a Surface_mesh (for prepare_mesh).
inline Polygon_soup soup_of(const Surface_mesh& mesh) {
  Polygon_soup soup;
  for (Vertex_index v : mesh.vertices()) soup.points.push_back(mesh.point(v));
  for (Face_index f : mesh.faces()) {
    auto& polygon = soup.polygons.emplace_back();
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) polygon.push_back(v);
  }
  return soup;
}

/// A unit cube [0,1]³ as six quads, outward.
inline Polygon_soup cube_soup() {
  Polygon_soup soup;
  for (int i = 0; i < 8; ++i) soup.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  soup.polygons = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return soup;
}

/// OFF text of a soup.
inline std::string off_text(const Polygon_soup& soup) {
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n" << soup.points.size() << ' ' << soup.polygons.size() << " 0\n";
  for (const Point_3& p : soup.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& polygon : soup.polygons) {
    out << polygon.size();
    for (std::size_t v : polygon) out << ' ' << v;
    out << '\n';
  }
  return out.str();
}

/// The smallest angle of triangle `f`, in radians.
inline double smallest_face_angle(const Surface_mesh& mesh, Face_index f) {
  Point_3 p[3];
  int i = 0;
  for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) p[i++] = mesh.point(v);
  return internal::smallest_angle(p[0], p[1], p[2]);
}

}  // namespace plushseg::test
