// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/input_order.h>

#include <algorithm>

namespace plushseg::io {

Input_order input_order(const Prepared_mesh& prepared) {
  const Surface_mesh& mesh = prepared.mesh;
  const auto input_vertex = input_vertex_index_map(mesh);
  const auto input_point = input_point_map(mesh);
  const std::size_t n_input = prepared.report.input_vertices;
  if (prepared.input_points.size() != n_input)
    throw Invalid_argument("input_order: the prepared mesh has no input points");
  Input_order order;
  order.points = prepared.input_points;
  order.output_index.resize(mesh.number_of_vertices());
  std::vector<char> taken(n_input, 0);
  for (Vertex_index v : mesh.vertices()) {
    const std::size_t i = input_vertex[v];
    if (i < n_input && !taken[i]) {
      taken[i] = 1;
      order.output_index[v] = i;
    } else {  // a copy of a split non-manifold vertex, or a vertex a seam curve added
      order.output_index[v] = order.points.size();
      order.points.push_back(input_point[v]);
    }
  }
  return order;
}

std::vector<Face_index> faces_in_input_order(const Prepared_mesh& prepared) {
  const auto input_face = input_face_index_map(prepared.mesh);
  std::vector<Face_index> order(prepared.mesh.faces().begin(), prepared.mesh.faces().end());
  std::stable_sort(order.begin(), order.end(),
                   [&](Face_index a, Face_index b) { return input_face[a] < input_face[b]; });
  return order;
}

}  // namespace plushseg::io
