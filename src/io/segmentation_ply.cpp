// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/input_order.h>
#include <plushseg_io/segmentation_ply.h>

#include <CGAL/IO/Color.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace plushseg::io {

CGAL::IO::Color patch_color(std::size_t patch) {
  // Hues stepped by the golden angle; two lightness levels alternate.
  const double hue = std::fmod(static_cast<double>(patch) * 0.618033988749895, 1.0) * 6.0;
  const double s = 0.55, v = patch % 2 ? 0.80 : 0.95;
  const int sector = static_cast<int>(hue) % 6;
  const double f = hue - std::floor(hue);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  auto byte = [](double x) { return static_cast<unsigned char>(std::lround(x * 255)); };
  return CGAL::IO::Color(byte(r), byte(g), byte(b));
}

Surface_mesh input_ordered_mesh(const Prepared_mesh& prepared,
                                Surface_mesh::Property_map<Face_index, std::size_t> face_patch) {
  const Surface_mesh& mesh = prepared.mesh;
  const Input_order order = input_order(prepared);
  Surface_mesh out;
  for (const Point_3& p : order.points) out.add_vertex(p);
  auto patch = out.add_property_map<Face_index, std::int32_t>("f:patch", 0).first;
  auto color = out.add_property_map<Face_index, CGAL::IO::Color>("f:color").first;
  // The input face each face lies in: seam curves cut input faces into several.
  auto input_face = out.add_property_map<Face_index, std::int32_t>("f:input_face", 0).first;
  const auto working_input_face = input_face_index_map(mesh);
  for (Face_index f : faces_in_input_order(prepared)) {
    std::vector<Vertex_index> corners;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      corners.push_back(Vertex_index(static_cast<Surface_mesh::size_type>(order.output_index[v])));
    const Face_index g = out.add_face(corners);
    if (g == Surface_mesh::null_face())
      throw Invalid_argument("input_ordered_mesh: the working mesh is not manifold");
    patch[g] = static_cast<std::int32_t>(face_patch[f]);
    color[g] = patch_color(face_patch[f]);
    input_face[g] = static_cast<std::int32_t>(working_input_face[f]);
  }
  return out;
}

void write_segmentation_ply(std::ostream& out, const Prepared_mesh& prepared,
                            Surface_mesh::Property_map<Face_index, std::size_t> face_patch) {
  const Surface_mesh ordered = input_ordered_mesh(prepared, face_patch);
  CGAL::IO::set_ascii_mode(out);
  if (!CGAL::IO::write_PLY(out, ordered, "plushseg segmentation: per-face patch id",
                           CGAL::parameters::stream_precision(std::numeric_limits<double>::max_digits10)))
    throw Invalid_argument("write_segmentation_ply: the stream refused the mesh");
}

}  // namespace plushseg::io
