// SPDX-License-Identifier: GPL-3.0-or-later
//
// The definitions of mirror_symmetry.h (compiled once in src/instances/mirror_symmetry.cpp
// with PLUSHSEG_SEPARATE_COMPILATION, else inline).
#pragma once

#include <plushseg/internal/mesh_checks.h>
#include <plushseg/mirror_symmetry.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace plushseg {
namespace internal {

using Mirror_tree =
    CGAL::AABB_tree<CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<Surface_mesh>>>;

struct Mirror_samples {
  std::vector<Point_3> point;
  std::vector<double> weight;
};

inline double triangle_area(const Surface_mesh& mesh, Face_index f) {
  const Halfedge_index h = mesh.halfedge(f);
  return std::sqrt(CGAL::squared_area(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                      mesh.point(mesh.target(mesh.next(h)))));
}

// A third of the area of the faces around each vertex (by vertex index).
inline std::vector<double> vertex_areas(const Surface_mesh& mesh) {
  std::vector<double> area(mesh.number_of_vertices(), 0.0);
  for (Face_index f : mesh.faces()) {
    const double a = triangle_area(mesh, f) / 3;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) area[v] += a;
  }
  return area;
}

// Every k-th vertex with area, at most `count` of them: the same whatever runs beside it.
inline Mirror_samples sample_vertices(const Surface_mesh& mesh, const std::vector<double>& area,
                                      std::size_t count) {
  std::size_t with_area = 0;
  for (Vertex_index v : mesh.vertices()) with_area += area[v] > 0;
  const std::size_t step = std::max<std::size_t>(1, (with_area + count - 1) / count);
  Mirror_samples s;
  std::size_t k = 0;
  for (Vertex_index v : mesh.vertices()) {
    if (!(area[v] > 0)) continue;
    if (k++ % step == 0) {
      s.point.push_back(mesh.point(v));
      s.weight.push_back(area[v]);
    }
  }
  return s;
}

inline double mirror_residual(const Mirror_tree& tree, const Mirror_plane& plane, const Mirror_samples& s,
                              double diagonal) {
  double sum = 0, weight = 0;
  for (std::size_t i = 0; i < s.point.size(); ++i) {
    const Point_3 r = plane.reflect(s.point[i]);
    sum += s.weight[i] * CGAL::squared_distance(r, tree.closest_point(r));
    weight += s.weight[i];
  }
  return std::sqrt(sum / weight) / diagonal;
}

// The normal's largest component positive, so that equal planes compare equal.
inline Mirror_plane canonical_plane(Mirror_plane p) {
  const double x = p.normal.x(), y = p.normal.y(), z = p.normal.z();
  const double largest = std::abs(x) >= std::abs(y) && std::abs(x) >= std::abs(z) ? x
                         : std::abs(y) >= std::abs(z)                            ? y
                                                                                  : z;
  if (largest < 0) {
    p.normal = -p.normal;
    p.offset = -p.offset;
  }
  return p;
}

// Reflective ICP: match every sample's mirror image with the nearest point of the surface,
// keep the closest `trim_share` of the matches, and move the plane by a Gauss–Newton step on
// the matches' distances along the surface normal there (point-to-plane): the mirror image
// may slide along the surface, so the step converges in a few rounds where refitting the
// pairs' bisector (point-to-point) creeps.
inline Mirror_candidate refine_mirror_plane(const Surface_mesh& mesh, const Mirror_tree& tree,
                                            const Mirror_samples& s, Mirror_plane plane,
                                            const Mirror_symmetry_options& options, double diagonal) {
  Mirror_candidate c;
  c.start_normal = plane.normal;
  const std::size_t n = s.point.size();
  // Offsets measured from the samples' centroid, so that turning the normal does not move
  // the plane far from them.
  Vector_3 centre = CGAL::NULL_VECTOR;
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    centre = centre + s.weight[i] * (s.point[i] - CGAL::ORIGIN);
    total += s.weight[i];
  }
  centre = centre / total;
  std::vector<Point_3> match(n);
  std::vector<Mirror_tree::Point_and_primitive_id> hint(n);
  std::vector<Vector_3> match_normal(n);
  std::size_t stalled = 0;
  std::vector<double> distance(n), sorted;
  // The plane of the round whose matches were closest (RMS over every sample): trimming may
  // make the last rounds circle about the optimum of a shape that is only nearly symmetric.
  c.plane = plane;
  for (std::size_t it = 0; it <= options.iterations; ++it) {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Point_3 r = plane.reflect(s.point[i]);
      // Last round's match is a close hint: the tree skips most of its search.
      hint[i] = it == 0 ? tree.closest_point_and_primitive(r) : tree.closest_point_and_primitive(r, hint[i]);
      const auto& [q, f] = hint[i];
      match[i] = q;
      distance[i] = CGAL::squared_distance(r, q);
      const Halfedge_index fh = mesh.halfedge(f);
      const Vector_3 cross = CGAL::cross_product(mesh.point(mesh.target(fh)) - mesh.point(mesh.source(fh)),
                                                 mesh.point(mesh.target(mesh.next(fh))) - mesh.point(mesh.source(fh)));
      const double length = std::sqrt(cross.squared_length());
      match_normal[i] = length > 0 ? cross / length : CGAL::NULL_VECTOR;
      sum += s.weight[i] * distance[i];
    }
    const double rms = std::sqrt(sum / total) / diagonal;
    // Rounds that gain under a thousandth end the search after three (a nearly symmetric
    // shape's trimmed matches can keep the plane circling).
    stalled = rms < c.residual * (1 - 1e-3) ? 0 : stalled + 1;
    if (rms < c.residual) {
      c.residual = rms;
      c.plane = plane;
    }
    if (it == options.iterations || stalled >= 3) break;
    sorted = distance;
    const std::size_t keep = std::min(n - 1, static_cast<std::size_t>(options.trim_share * static_cast<double>(n)));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(keep), sorted.end());
    const double limit = sorted[keep];
    // Unknowns: turns of the normal towards e1 and e2, and the offset's change.
    const Vector_3& normal = plane.normal;
    Vector_3 e1 = std::abs(normal.x()) < 0.9 ? CGAL::cross_product(normal, Vector_3(1, 0, 0))
                                             : CGAL::cross_product(normal, Vector_3(0, 1, 0));
    e1 = e1 / std::sqrt(e1.squared_length());
    const Vector_3 e2 = CGAL::cross_product(normal, e1);
    const double offset = plane.offset - normal * centre;  // of the plane, from the centre
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (distance[i] > limit) continue;
      const Vector_3 p = s.point[i] - CGAL::ORIGIN - centre;
      const Vector_3& m = match_normal[i];
      const double sd = normal * p - offset;
      const Vector_3 mirrored = p - 2 * sd * normal;
      const double residual = (mirrored - (match[i] - CGAL::ORIGIN - centre)) * m;
      const double nm = normal * m;
      const Eigen::Vector3d J(-2 * (e1 * p) * nm - 2 * sd * (e1 * m), -2 * (e2 * p) * nm - 2 * sd * (e2 * m),
                              2 * nm);
      A += s.weight[i] * J * J.transpose();
      b -= s.weight[i] * residual * J;
    }
    A.diagonal().array() += 1e-12 * (A.trace() + 1e-300);  // a sphere leaves the turn free
    const Eigen::Vector3d x = A.ldlt().solve(b);
    if (!x.allFinite()) break;
    Vector_3 turned = normal + x[0] * e1 + x[1] * e2;
    turned = turned / std::sqrt(turned.squared_length());
    const double moved = std::sqrt((turned - normal).squared_length()) + std::abs(x[2]) / diagonal;
    plane.normal = turned;
    plane.offset = offset + x[2] + turned * centre;
    c.iterations = it + 1;
    if (moved < options.tolerance) break;
  }
  c.plane = canonical_plane(c.plane);
  return c;
}

inline void check_mirror_options(const Mirror_symmetry_options& o) {
  if (!(o.trim_share > 0 && o.trim_share <= 1))
    throw Invalid_argument("find_mirror_symmetry: trim_share must lie in (0, 1]");
  if (o.screen_samples == 0 || o.icp_samples == 0 || o.residual_samples == 0)
    throw Invalid_argument("find_mirror_symmetry: screen_samples, icp_samples and residual_samples must be positive");
  if (!(o.max_residual >= 0)) throw Invalid_argument("find_mirror_symmetry: max_residual must be non-negative");
  for (const Vector_3& n : o.start_normals)
    if (!(n.squared_length() > 0) || !std::isfinite(n.squared_length()))
      throw Invalid_argument("find_mirror_symmetry: a start normal is zero or not finite");
}

// Length of the curve where `plane` cuts the surface: per face, the segment between the
// points where its edges cross the plane.
inline double plane_cut_length(const Surface_mesh& mesh, const Mirror_plane& plane) {
  double length = 0;
  for (Face_index f : mesh.faces()) {
    std::vector<Point_3> crossing;
    for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Point_3 &p = mesh.point(mesh.source(h)), &q = mesh.point(mesh.target(h));
      const double dp = plane.signed_distance(p), dq = plane.signed_distance(q);
      if ((dp < 0) != (dq < 0)) crossing.push_back(p + (dp / (dp - dq)) * (q - p));
    }
    if (crossing.size() == 2) length += std::sqrt(CGAL::squared_distance(crossing[0], crossing[1]));
  }
  return length;
}

}  // namespace internal

PLUSHSEG_DECL Mirror_symmetry find_mirror_symmetry(const Surface_mesh& mesh, const Mirror_symmetry_options& options) {
  internal::require_triangle_mesh(mesh, "find_mirror_symmetry");
  internal::check_mirror_options(options);
  const std::vector<double> area = internal::vertex_areas(mesh);
  double total = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    centroid += area[v] * Eigen::Vector3d(p.x(), p.y(), p.z());
    total += area[v];
  }
  if (!(total > 0)) throw Invalid_argument("find_mirror_symmetry: the mesh has no area");
  centroid /= total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  CGAL::Bbox_3 box;
  for (Vertex_index v : mesh.vertices()) {
    const Point_3& p = mesh.point(v);
    const Eigen::Vector3d d = Eigen::Vector3d(p.x(), p.y(), p.z()) - centroid;
    covariance += area[v] * d * d.transpose();
    box += p.bbox();
  }
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  std::vector<Vector_3> starts;
  for (const Vector_3& n : options.start_normals) starts.push_back(n / std::sqrt(n.squared_length()));
  if (starts.empty()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
    for (int k = 2; k >= 0; --k) {  // largest spread first
      const Eigen::Vector3d a = eigen.eigenvectors().col(k);
      starts.emplace_back(a.x(), a.y(), a.z());
    }
    const double near = std::cos(5 * M_PI / 180);
    for (const Vector_3& axis : {Vector_3(1, 0, 0), Vector_3(0, 1, 0), Vector_3(0, 0, 1)}) {
      bool distinct = true;
      for (int k = 0; k < 3; ++k) distinct = distinct && std::abs(axis * starts[static_cast<std::size_t>(k)]) < near;
      if (distinct) starts.push_back(axis);
    }
  }
  internal::Mirror_tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  const internal::Mirror_samples screen = internal::sample_vertices(mesh, area, options.screen_samples);
  const internal::Mirror_samples icp = internal::sample_vertices(mesh, area, options.icp_samples);
  const internal::Mirror_samples all = internal::sample_vertices(mesh, area, options.residual_samples);
  if (screen.point.empty()) throw Invalid_argument("find_mirror_symmetry: no vertex has area");
  const Vector_3 c(centroid.x(), centroid.y(), centroid.z());
  Mirror_symmetry result;
  for (const Vector_3& n : starts) {
    Mirror_candidate candidate =
        internal::refine_mirror_plane(mesh, tree, screen, Mirror_plane{n, n * c}, options, diagonal);
    candidate.start_normal = n;
    candidate.cut_length = internal::plane_cut_length(mesh, candidate.plane) / diagonal;
    if (candidate.residual < result.residual) {
      result.residual = candidate.residual;
      result.plane = candidate.plane;
    }
    result.candidates.push_back(candidate);
  }
  if (options.tie_residual_share >= 0 && result.residual <= options.max_residual) {
    const double tied = std::min(options.max_residual, result.residual + options.tie_residual_share * options.max_residual);
    double shortest = std::numeric_limits<double>::infinity();
    for (const Mirror_candidate& candidate : result.candidates)
      if (candidate.residual <= tied && candidate.cut_length < shortest * (1 - 1e-6)) {
        shortest = candidate.cut_length;
        result.plane = candidate.plane;
      }
  }
  // The winner refined on more of the surface, and measured on more again.
  result.plane = internal::refine_mirror_plane(mesh, tree, icp, result.plane, options, diagonal).plane;
  result.residual = internal::mirror_residual(tree, result.plane, all, diagonal);
  result.symmetric = result.residual <= options.max_residual;
  return result;
}

PLUSHSEG_DECL std::vector<Face_index> mirror_faces(const Surface_mesh& mesh, const Mirror_plane& plane) {
  internal::require_triangle_mesh(mesh, "mirror_faces");
  internal::Mirror_tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  std::vector<Face_index> mirror(mesh.number_of_faces());
  for (Face_index f : mesh.faces()) {
    const Halfedge_index h = mesh.halfedge(f);
    const Point_3 centroid = CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                            mesh.point(mesh.target(mesh.next(h))));
    mirror[f] = tree.closest_point_and_primitive(plane.reflect(centroid)).second;
  }
  return mirror;
}

PLUSHSEG_DECL Layout_symmetry measure_layout_symmetry(const Surface_mesh& mesh, const std::vector<Face_index>& mirror,
                                                      const std::vector<std::size_t>& face_piece,
                                                      std::size_t pieces) {
  const std::size_t nf = mesh.number_of_faces();
  if (mirror.size() != nf || face_piece.size() != nf)
    throw Invalid_argument("measure_layout_symmetry: " + std::to_string(mirror.size()) + " mirror faces and " +
                           std::to_string(face_piece.size()) + " piece labels for " + std::to_string(nf) +
                           " faces");
  for (std::size_t f = 0; f < nf; ++f)
    if (face_piece[f] >= pieces || static_cast<std::size_t>(mirror[f]) >= nf)
      throw Invalid_argument("measure_layout_symmetry: face " + std::to_string(f) +
                             " has a piece label or mirror face out of range");
  std::vector<std::map<std::size_t, double>> received(pieces);  // piece → mirror's piece → area
  std::vector<double> face_area(nf), piece_area(pieces, 0.0);
  double total = 0;
  for (Face_index f : mesh.faces()) {
    face_area[f] = internal::triangle_area(mesh, f);
    received[face_piece[f]][face_piece[mirror[f]]] += face_area[f];
    piece_area[face_piece[f]] += face_area[f];
    total += face_area[f];
  }
  Layout_symmetry out;
  out.partner.resize(pieces);
  for (std::size_t p = 0; p < pieces; ++p) {
    out.partner[p] = p;
    double best = 0;
    for (const auto& [q, a] : received[p])  // ascending q: ties go to the lower index
      if (a > best) {
        best = a;
        out.partner[p] = q;
      }
  }
  const auto mutual = [&out](std::size_t p) { return out.partner[out.partner[p]] == p; };
  double mirrored = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t p = face_piece[f];
    if (mutual(p) && face_piece[mirror[f]] == out.partner[p]) mirrored += face_area[f];
  }
  out.mirrored_area_fraction = total > 0 ? mirrored / total : 0;
  for (std::size_t p = 0; p < pieces; ++p) {
    if (out.partner[p] > p && mutual(p)) ++out.mirror_pairs;
    if (out.partner[p] == p && piece_area[p] > 0) ++out.self_mirrored;
  }
  out.pieces_to_draw = pieces - out.mirror_pairs;
  return out;
}

}  // namespace plushseg
