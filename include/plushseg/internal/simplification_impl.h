// SPDX-License-Identifier: GPL-3.0-or-later
//
// Implementation of simplification.h. Included by that header in header-only mode, and
// compiled once by src/instances/ in separate-compilation mode.
#pragma once

#include <plushseg/simplification.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

namespace plushseg {

PLUSHSEG_DECL Prepared_mesh simplify_mesh(const Prepared_mesh& prepared, const Simplification_options& options) {
  namespace SMS = CGAL::Surface_mesh_simplification;
  if (options.target_faces < 4) throw Invalid_argument("simplify_mesh: target_faces must be at least 4");
  Prepared_mesh coarse = prepared;
  Surface_mesh& mesh = coarse.mesh;
  if (mesh.number_of_faces() <= options.target_faces) return coarse;

  // Borders and the boundaries between input labels stay where they are.
  auto constrained = mesh.add_property_map<Edge_index, bool>("e:simplification_constrained", false).first;
  const auto [label, has_label] = mesh.property_map<Face_index, int>("f:input_label");
  for (Edge_index e : mesh.edges()) {
    if (mesh.is_border(e)) {
      constrained[e] = true;
    } else if (has_label) {
      const Halfedge_index h = mesh.halfedge(e);
      constrained[e] = label[mesh.face(h)] != label[mesh.face(mesh.opposite(h))];
    }
  }
  // Edges, not faces, are what the stop predicate counts: E ≈ 3F/2 on a closed mesh.
  const std::size_t target_edges = options.target_faces * 3 / 2;
  SMS::Count_stop_predicate<Surface_mesh> stop(target_edges);
  SMS::Bounded_normal_change_filter<> filter;
  SMS::Constrained_placement<SMS::LindstromTurk_placement<Surface_mesh>, decltype(constrained)> placement(constrained);
  SMS::edge_collapse(mesh, stop,
                     CGAL::parameters::get_cost(SMS::LindstromTurk_cost<Surface_mesh>())
                         .get_placement(placement)
                         .filter(filter)
                         .edge_is_constrained_map(constrained));
  mesh.remove_property_map(constrained);
  mesh.collect_garbage();

  Preparation_report& report = coarse.report;
  report.vertices = mesh.number_of_vertices();
  report.faces = mesh.number_of_faces();
  report.edges = mesh.number_of_edges();
  report.border_edges = 0;
  for (Edge_index e : mesh.edges()) report.border_edges += mesh.is_border(e);
  report.euler_characteristic = static_cast<long>(report.vertices) - static_cast<long>(report.edges) +
                                static_cast<long>(report.faces);
  return coarse;
}

PLUSHSEG_DECL std::vector<Face_index> nearest_faces(const Surface_mesh& mesh, const std::vector<Point_3>& points) {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Surface_mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  if (mesh.number_of_faces() == 0) throw Invalid_argument("nearest_faces: the mesh has no faces");
  Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  std::vector<Face_index> nearest;
  nearest.reserve(points.size());
  for (const Point_3& p : points) nearest.push_back(tree.closest_point_and_primitive(p).second);
  return nearest;
}

}  // namespace plushseg
