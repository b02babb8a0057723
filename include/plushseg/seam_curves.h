// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9e: the seams between pieces taken off the mesh's edges. A seam made of mesh edges can
// be no smoother than the triangulation; a sewn seam is a smooth curve. Each seam segment
// between two pieces (junction to junction, or a closed loop) is replaced by the zero level set
// of a smoothed signed distance to it: in a corridor of faces around the segment, u solves the
// screened Poisson problem (L + M/ℓ²) u = M/ℓ² d, d the distance to the segment, positive on
// one piece's side and negative on the other's, with u = 0 at the segment's junctions and where
// the seam runs along a crease, and u = d on the corridor's edge and on every other seam. The
// screening is a low-pass filter of length ℓ: a zig-zag of wavelength λ keeps about
// 1 / (1 + (2πℓ/λ)²) of its amplitude (λ = 2.5 edges, ℓ = 2 edges: 4 %), while the seam's course
// stays. The mesh is then refined along the level set: the edges it crosses are split, the faces
// it runs through are cut, and a crossing within `snap_fraction` of an edge's end moves onto
// that vertex, so that no sliver faces appear. Every other seam keeps its edges and its pieces.
// A segment whose pieces would not stay discs keeps its edges.
//
// New vertices take interpolated values of the mesh's double and Point_3 vertex maps (so
// "v:input_point" stays the input position) and the largest size_t for size_t maps (so
// "v:input_index" names no input vertex); new faces copy their parent face's maps ("f:input_index"
// stays the input face they lie in); split edges copy their parent edge's maps.
#pragma once

#include <plushseg/curvature.h>
#include <plushseg/errors.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>
#include <plushseg/seam_graph.h>
#include <plushseg/types.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/iterator.h>

#include <Eigen/Geometry>
#include <Eigen/Sparse>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace plushseg {

struct Seam_curve_options {
  /// The corridor: faces of the two pieces within this many vertex rings of the segment.
  std::size_t corridor_rings = 4;
  /// ℓ, in mean edge lengths of the corridor: the shortest wavelength kept.
  double smoothing_length = 2;
  /// A crossing closer than this (fraction of the edge) to a free vertex moves onto it.
  double snap_fraction = 0.2;
  /// A seam vertex whose seam edge has a dihedral angle (between the face normals, radians)
  /// above this stays on the curve: a seam in a crease keeps following it.
  double crease_angle = 0.6;
  /// A seam vertex whose angle defect |2π − Σθ| exceeds this (radians) stays on the curve:
  /// the seams pass through the surface's cone and saddle points on purpose (their curvature
  /// goes into the cut), and a piece that took such a point inside would no longer flatten.
  double pinned_angle_defect = 0.05;
  /// `moved_by` numbers parts of a curve of about this many edges of its old path, so that a
  /// caller can undo a curve where it hurts and keep the rest; 0: whole curves. With 12,
  /// smooth_piece_seams() leaves bear's longest seam (60 edges) at jaggedness 1.25 instead of
  /// 1.30, but gives back more parts in more rounds: the whole pipeline 1.38 times the edge
  /// seams' time instead of 1.27, over issue 17's 1.3.
  std::size_t part_edges = 0;
  /// smooth_piece_seams(): Arap_options::reweight_rounds for the pieces' new layouts. The
  /// refinement's small corner faces are where those layouts fail; re-weighting them keeps
  /// most curves (bear: 58 of 178 given back without, 23 with 4 rounds; 11 with the blends
  /// of equalising too, Final_flattening_options::blend_steps).
  std::size_t arap_reweight_rounds = 4;
  /// smooth_piece_seams(): the darts re-traced as straight lines too (dart_lines.h), each
  /// given back where its piece no longer passes.
  bool straight_darts = true;
  /// With straight_darts, the other slits inside a piece too (Dart_line_options::slit_segments).
  bool straight_slits = false;
};

struct Seam_curve_result {
  std::size_t curves = 0;           ///< seam segments between two pieces
  std::size_t smoothed_curves = 0;  ///< re-traced off the edges
  std::size_t hard_curves = 0;      ///< kept: a hard seam, or a crease all along
  std::size_t kept_curves = 0;      ///< kept: a piece would not have stayed a disc
  /// smooth_piece_seams(): pieces that failed the developability test on their new outline
  /// and gave back curve parts (each time the one that moved most of their area) until they
  /// passed.
  std::size_t restored_pieces = 0;
  std::size_t undone_curves = 0;  ///< smooth_piece_seams(): curve parts given back to their edges
  std::size_t curve_parts = 0;    ///< parts `moved_by` numbers (Seam_curve_options::part_edges)
  std::size_t added_vertices = 0;
  std::size_t added_faces = 0;
  /// smooth_piece_seams(): darts found, re-traced as straight lines (straighten_darts()), and
  /// given back to their edges because their piece failed the test on the new outline.
  std::size_t darts = 0, straight_darts = 0, restored_darts = 0;
  /// smooth_piece_seams(): the other slits inside a piece (Dart_line_options::slit_segments),
  /// and those re-traced as straight lines; those given back count in restored_darts.
  std::size_t slit_segments = 0, straight_slits = 0;
};

namespace internal {

// The maps of new elements, filled from the elements they came from (see the file comment).
class Element_maps {
 public:
  explicit Element_maps(Surface_mesh& mesh) {
    for (const std::string& name : mesh.properties<Vertex_index>()) {
      if (auto d = mesh.property_map<Vertex_index, double>(name); d.second) vertex_double_.push_back(d.first);
      if (auto p = mesh.property_map<Vertex_index, Point_3>(name); p.second) vertex_point_.push_back(p.first);
      if (auto s = mesh.property_map<Vertex_index, std::size_t>(name); s.second) vertex_index_.push_back(s.first);
    }
    for (const std::string& name : mesh.properties<Face_index>()) {
      if (name == "f:removed") continue;
      if (auto m = mesh.property_map<Face_index, std::size_t>(name); m.second) face_size_.push_back(m.first);
      if (auto m = mesh.property_map<Face_index, int>(name); m.second) face_int_.push_back(m.first);
      if (auto m = mesh.property_map<Face_index, std::int32_t>(name); m.second) face_int32_.push_back(m.first);
      if (auto m = mesh.property_map<Face_index, bool>(name); m.second) face_bool_.push_back(m.first);
      if (auto m = mesh.property_map<Face_index, double>(name); m.second) face_double_.push_back(m.first);
    }
    for (const std::string& name : mesh.properties<Edge_index>()) {
      if (name == "e:removed") continue;
      if (auto m = mesh.property_map<Edge_index, bool>(name); m.second) edge_bool_.push_back(m.first);
      if (auto m = mesh.property_map<Edge_index, double>(name); m.second) edge_double_.push_back(m.first);
      if (auto m = mesh.property_map<Edge_index, std::size_t>(name); m.second) edge_size_.push_back(m.first);
    }
  }
  void vertex_between(Vertex_index v, Vertex_index a, Vertex_index b, double t) const {
    for (auto m : vertex_double_) m[v] = (1 - t) * m[a] + t * m[b];
    for (auto m : vertex_point_) m[v] = m[a] + t * (m[b] - m[a]);
    for (auto m : vertex_index_) m[v] = std::numeric_limits<std::size_t>::max();
  }
  void face_from(Face_index f, Face_index parent) const {
    copy(face_size_, f, parent);
    copy(face_int_, f, parent);
    copy(face_int32_, f, parent);
    copy(face_bool_, f, parent);
    copy(face_double_, f, parent);
  }
  void edge_from(Edge_index e, Edge_index parent) const {
    copy(edge_bool_, e, parent);
    copy(edge_double_, e, parent);
    copy(edge_size_, e, parent);
  }

 private:
  template <class Maps, class Index>
  static void copy(const Maps& maps, Index to, Index from) {
    for (auto m : maps) m[to] = m[from];
  }
  std::vector<Surface_mesh::Property_map<Vertex_index, double>> vertex_double_;
  std::vector<Surface_mesh::Property_map<Vertex_index, Point_3>> vertex_point_;
  std::vector<Surface_mesh::Property_map<Vertex_index, std::size_t>> vertex_index_;
  std::vector<Surface_mesh::Property_map<Face_index, std::size_t>> face_size_;
  std::vector<Surface_mesh::Property_map<Face_index, int>> face_int_;
  std::vector<Surface_mesh::Property_map<Face_index, std::int32_t>> face_int32_;
  std::vector<Surface_mesh::Property_map<Face_index, bool>> face_bool_;
  std::vector<Surface_mesh::Property_map<Face_index, double>> face_double_;
  std::vector<Surface_mesh::Property_map<Edge_index, bool>> edge_bool_;
  std::vector<Surface_mesh::Property_map<Edge_index, double>> edge_double_;
  std::vector<Surface_mesh::Property_map<Edge_index, std::size_t>> edge_size_;
};

// The face of halfedge g: its normal, as long as twice its area.
inline Vector_3 triangle_normal(const Surface_mesh& mesh, Halfedge_index g) {
  const Point_3& a = mesh.point(mesh.source(g));
  const Point_3& b = mesh.point(mesh.target(g));
  const Point_3& c = mesh.point(mesh.target(mesh.next(g)));
  return CGAL::cross_product(b - a, c - a);
}

inline double dihedral_angle(const Surface_mesh& mesh, Halfedge_index h) {
  if (mesh.is_border(mesh.edge(h))) return 0;
  const Vector_3 n1 = triangle_normal(mesh, h), n2 = triangle_normal(mesh, mesh.opposite(h));
  const double l = std::sqrt(n1.squared_length() * n2.squared_length());
  if (!(l > 0)) return 0;
  return std::acos(std::clamp(n1 * n2 / l, -1.0, 1.0));
}

inline double face_area(const Surface_mesh& mesh, Face_index f) {
  return std::sqrt(triangle_normal(mesh, mesh.halfedge(f)).squared_length()) / 2;
}

// The smallest angle of triangle (a, b, c), for choosing a quad's diagonal.
inline double smallest_angle(const Point_3& a, const Point_3& b, const Point_3& c) {
  auto angle = [](const Point_3& p, const Point_3& q, const Point_3& r) {
    const Vector_3 u = q - p, v = r - p;
    const double l = std::sqrt(u.squared_length() * v.squared_length());
    return l > 0 ? std::acos(std::clamp(u * v / l, -1.0, 1.0)) : 0.0;
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Cuts a quad face into two triangles along the diagonal with the larger smallest angle.
inline Face_index triangulate_quad(Surface_mesh& mesh, Face_index f, const Element_maps& maps) {
  const Halfedge_index h0 = mesh.halfedge(f);
  const Halfedge_index h1 = mesh.next(h0), h2 = mesh.next(h1), h3 = mesh.next(h2);
  const Point_3& p0 = mesh.point(mesh.target(h0));
  const Point_3& p1 = mesh.point(mesh.target(h1));
  const Point_3& p2 = mesh.point(mesh.target(h2));
  const Point_3& p3 = mesh.point(mesh.target(h3));
  const double via02 = std::min(smallest_angle(p0, p1, p2), smallest_angle(p0, p2, p3));
  const double via13 = std::min(smallest_angle(p1, p2, p3), smallest_angle(p1, p3, p0));
  const Halfedge_index diagonal =
      via02 >= via13 ? CGAL::Euler::split_face(h0, h2, mesh) : CGAL::Euler::split_face(h1, h3, mesh);
  const Face_index g = mesh.face(mesh.opposite(diagonal)) == f ? mesh.face(diagonal)
                                                               : mesh.face(mesh.opposite(diagonal));
  maps.face_from(g, f);
  return g;
}

// Splits edge e at t (from its halfedge's source to its target); the new vertex takes the
// interpolated maps, the new edge its parent's. Returns the new vertex.
inline Vertex_index split_edge_at(Surface_mesh& mesh, Edge_index e, double t, const Element_maps& maps) {
  const Halfedge_index h = mesh.halfedge(e);
  const Vertex_index a = mesh.source(h), b = mesh.target(h);
  const Halfedge_index hn = CGAL::Euler::split_edge(h, mesh);  // a → x, then h: x → b
  const Vertex_index x = mesh.target(hn);
  mesh.point(x) = mesh.point(a) + t * (mesh.point(b) - mesh.point(a));
  maps.vertex_between(x, a, b, t);
  maps.edge_from(mesh.edge(hn), e);
  return x;
}

// Cuts each face through its two zero corners that lie between a positive and a negative run
// of its polygon (`sign_of` a vertex: −1, 0 or 1), quads into triangles. Returns the new faces.
template <class SignOf>
std::vector<Face_index> cut_faces_at_zero(Surface_mesh& mesh, const std::vector<Face_index>& faces, SignOf sign_of,
                                          const Element_maps& maps) {
  std::vector<Face_index> new_faces;
  for (Face_index f : faces) {
    std::vector<Halfedge_index> around;
    for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) around.push_back(h);
    const std::size_t m = around.size();
    std::vector<Halfedge_index> cuts;
    for (std::size_t k = 0; k < m; ++k) {
      if (sign_of(mesh.target(around[k])) != 0) continue;
      int before = 0, after = 0;
      for (std::size_t s = 0; s < m && !before; ++s) before = sign_of(mesh.target(around[(k + m - s) % m]));
      for (std::size_t s = 1; s < m && !after; ++s) after = sign_of(mesh.target(around[(k + s) % m]));
      if (before * after < 0) cuts.push_back(around[k]);
    }
    if (cuts.size() != 2) throw Topology_error("seam curves: a face is crossed more than once");
    const Halfedge_index chord = CGAL::Euler::split_face(cuts[0], cuts[1], mesh);
    const Face_index g = mesh.face(chord) == f ? mesh.face(mesh.opposite(chord)) : mesh.face(chord);
    maps.face_from(g, f);
    new_faces.push_back(g);
    for (Face_index part : {f, g})
      if (CGAL::halfedges_around_face(mesh.halfedge(part), mesh).size() == 4)
        new_faces.push_back(triangulate_quad(mesh, part, maps));
      else if (CGAL::halfedges_around_face(mesh.halfedge(part), mesh).size() != 3)
        throw Topology_error("seam curves: a cut face is neither a triangle nor a quad");
  }
  return new_faces;
}

// One seam segment between pieces `positive` and `negative` re-traced (see the file comment).
// Returns whether the mesh changed; `added` gains the new vertices and faces.
template <class FacePieceMap>
bool retrace_segment(Surface_mesh& mesh, FacePieceMap piece, Seam_edge_map seams,
                     const std::vector<Halfedge_index>& segment, std::size_t positive,
                     std::size_t negative, const Seam_curve_options& options,
                     const Element_maps& maps, Surface_mesh::Property_map<Vertex_index, double> angle_defect,
                     std::vector<Face_index>& touched_faces,
                     std::size_t& added_vertices) {
  const std::size_t nv = mesh.number_of_vertices() + mesh.number_of_removed_vertices();
  constexpr int none = -1;
  std::vector<int> local(nv, none);  // corridor vertex number
  std::vector<Vertex_index> vertices;
  auto add_vertex = [&](Vertex_index v) {
    if (local[v] == none) {
      local[v] = static_cast<int>(vertices.size());
      vertices.push_back(v);
    }
  };
  // The segment's vertices, and which are its ends.
  std::vector<char> on_segment_edge(mesh.number_of_edges() + mesh.number_of_removed_edges(), 0);
  for (Halfedge_index h : segment) {
    add_vertex(mesh.source(h));
    add_vertex(mesh.target(h));
    on_segment_edge[mesh.edge(h)] = 1;
  }
  const std::size_t segment_vertices = vertices.size();
  // Corridor faces: rings of faces of the two pieces around the segment.
  std::vector<Face_index> corridor;
  std::vector<char> in_corridor(mesh.number_of_faces() + mesh.number_of_removed_faces(), 0);
  std::size_t ring_begin = 0, ring_end = segment_vertices;
  for (std::size_t ring = 0; ring < options.corridor_rings; ++ring) {
    for (std::size_t i = ring_begin; i < ring_end; ++i)
      for (Face_index f : CGAL::faces_around_target(mesh.halfedge(vertices[i]), mesh)) {
        if (f == Surface_mesh::null_face() || in_corridor[f]) continue;
        if (piece[f] != positive && piece[f] != negative) continue;
        in_corridor[f] = 1;
        corridor.push_back(f);
        for (Vertex_index w : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) add_vertex(w);
      }
    ring_begin = ring_end;
    ring_end = vertices.size();
  }
  const std::size_t n = vertices.size();

  // d: distance to the segment along corridor edges, signed by side.
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t i = 0; i < segment_vertices; ++i) {
    distance[i] = 0;
    queue.push({0.0, static_cast<int>(i)});
  }
  while (!queue.empty()) {
    const auto [dv, i] = queue.top();
    queue.pop();
    if (dv > distance[static_cast<std::size_t>(i)]) continue;
    const Vertex_index v = vertices[static_cast<std::size_t>(i)];
    for (Halfedge_index h : CGAL::halfedges_around_source(v, mesh)) {
      const int j = local[mesh.target(h)];
      if (j == none) continue;
      const bool corridor_edge = (!mesh.is_border(h) && in_corridor[mesh.face(h)]) ||
                                 (!mesh.is_border(mesh.opposite(h)) && in_corridor[mesh.face(mesh.opposite(h))]);
      if (!corridor_edge) continue;
      const double l = std::sqrt(CGAL::squared_distance(mesh.point(v), mesh.point(mesh.target(h))));
      if (dv + l < distance[static_cast<std::size_t>(j)]) {
        distance[static_cast<std::size_t>(j)] = dv + l;
        queue.push({dv + l, j});
      }
    }
  }
  // Side of each corridor vertex, from its corridor faces: +1, −1 or 0 (both).
  std::vector<int> side(n, 0);
  std::vector<char> outer(n, 0), has_positive(n, 0), has_negative(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (Face_index f : CGAL::faces_around_target(mesh.halfedge(vertices[i]), mesh)) {
      if (f == Surface_mesh::null_face() || !in_corridor[f]) {
        outer[i] = 1;
        continue;
      }
      (piece[f] == positive ? has_positive : has_negative)[i] = 1;
    }
    side[i] = has_positive[i] && !has_negative[i] ? 1 : has_negative[i] && !has_positive[i] ? -1 : 0;
  }
  // Fixed values: the segment's ends and creases at 0; the corridor's edge and other seams at d.
  std::vector<char> fixed(n, 0);
  std::vector<double> u(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < segment_vertices) continue;
    u[i] = side[i] * distance[i];
    const bool other_seam = [&] {
      for (Halfedge_index h : CGAL::halfedges_around_source(vertices[i], mesh))
        if (seams[mesh.edge(h)] && !on_segment_edge[mesh.edge(h)]) return true;
      return false;
    }();
    if (outer[i] || other_seam || side[i] == 0) fixed[i] = 1;
  }
  std::size_t creases = 0;
  for (std::size_t i = 0; i < segment_vertices; ++i) {
    const Vertex_index v = vertices[i];
    bool crease = false, end = false;
    for (Halfedge_index h : CGAL::halfedges_around_source(v, mesh)) {
      if (!seams[mesh.edge(h)]) continue;
      if (!on_segment_edge[mesh.edge(h)]) end = true;  // a junction (or another seam touches)
      else if (dihedral_angle(mesh, h) > options.crease_angle) crease = true;
    }
    if (outer[i]) end = true;
    if (std::abs(angle_defect[v]) > options.pinned_angle_defect) crease = true;
    if (end || crease) fixed[i] = 1;
    creases += crease;
  }
  if (creases == segment_vertices) return false;
  double edge_length_sum = 0;
  for (Halfedge_index h : segment)
    edge_length_sum += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
  const double ell = options.smoothing_length * edge_length_sum / static_cast<double>(segment.size());

  // Screened Poisson on the free vertices: cotangent weights (clamped positive) and lumped
  // vertex areas, over the corridor faces.
  std::vector<int> unknown(n, none);
  int unknowns = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed[i]) unknown[i] = unknowns++;
  if (unknowns == 0) return false;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  std::vector<double> area(n, 0);
  auto couple = [&](int i, int j, double w) {
    const int a = unknown[static_cast<std::size_t>(i)], b = unknown[static_cast<std::size_t>(j)];
    if (a != none) {
      triplets.emplace_back(a, a, w);
      if (b != none) triplets.emplace_back(a, b, -w);
      else rhs[a] += w * u[static_cast<std::size_t>(j)];
    }
  };
  for (Face_index f : corridor) {
    int c[3];
    Point_3 p[3];
    Halfedge_index h = mesh.halfedge(f);
    for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
      c[k] = local[mesh.target(h)];
      p[k] = mesh.point(mesh.target(h));
    }
    const double face_area = std::sqrt(CGAL::cross_product(p[1] - p[0], p[2] - p[0]).squared_length()) / 2;
    for (int k = 0; k < 3; ++k) {
      area[static_cast<std::size_t>(c[k])] += face_area / 3;
      const int i = c[(k + 1) % 3], j = c[(k + 2) % 3];  // the edge opposite corner k
      const Vector_3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double cross = std::sqrt(CGAL::cross_product(a, b).squared_length());
      const double cot = cross > 0 ? (a * b) / cross : 0;
      const double w = std::max(0.5 * cot, 0.01);
      couple(i, j, w);
      couple(j, i, w);
    }
  }
  const double screen = 1 / (ell * ell);
  for (std::size_t i = 0; i < n; ++i) {
    const int a = unknown[i];
    if (a == none) continue;
    triplets.emplace_back(a, a, screen * area[i]);
    rhs[a] += screen * area[i] * side[i] * (i < segment_vertices ? 0 : distance[i]);
  }
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(system);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd solution = solver.solve(rhs);
  if (solver.info() != Eigen::Success) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] != none) u[i] = solution[unknown[i]];

  // Crossings of the corridor's edges; those near a free vertex move onto it.
  std::vector<Edge_index> crossing;
  auto value = [&](Vertex_index v) { return u[static_cast<std::size_t>(local[v])]; };
  std::vector<Edge_index> corridor_edges;
  for (Face_index f : corridor)
    for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Face_index g = mesh.face(mesh.opposite(h));
      if (g == Surface_mesh::null_face() || !in_corridor[g]) continue;  // the corridor's edge: fixed, same sign
      if (h < mesh.opposite(h)) corridor_edges.push_back(mesh.edge(h));
    }
  for (Edge_index e : corridor_edges) {
    const Vertex_index a = mesh.vertex(e, 0), b = mesh.vertex(e, 1);
    const double ua = value(a), ub = value(b);
    if (!(ua * ub < 0)) continue;
    const double t = ua / (ua - ub);
    const std::size_t ia = static_cast<std::size_t>(local[a]), ib = static_cast<std::size_t>(local[b]);
    if (t < options.snap_fraction && !fixed[ia]) u[ia] = 0;
    else if (t > 1 - options.snap_fraction && !fixed[ib]) u[ib] = 0;
  }
  for (Edge_index e : corridor_edges)
    if (value(mesh.vertex(e, 0)) * value(mesh.vertex(e, 1)) < 0) crossing.push_back(e);

  // Refinement: split the crossed edges, then cut each face through its two zero points.
  std::vector<Face_index> cut_faces;
  for (Edge_index e : crossing) {
    const Halfedge_index h = mesh.halfedge(e);
    const double t = value(mesh.source(h)) / (value(mesh.source(h)) - value(mesh.target(h)));
    const Face_index f1 = mesh.face(h), f2 = mesh.face(mesh.opposite(h));
    const Vertex_index x = split_edge_at(mesh, e, t, maps);
    if (local.size() <= x) local.resize(static_cast<std::size_t>(x) + 1, none);
    local[x] = static_cast<int>(u.size());
    u.push_back(0);
    fixed.push_back(1);
    ++added_vertices;
    cut_faces.push_back(f1);
    cut_faces.push_back(f2);
  }
  for (Face_index f : corridor) {  // faces cut through a zero corner, without a crossing of their own
    int positives = 0, negatives = 0;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      positives += value(v) > 0;
      negatives += value(v) < 0;
    }
    if (positives && negatives) cut_faces.push_back(f);
  }
  std::sort(cut_faces.begin(), cut_faces.end());
  cut_faces.erase(std::unique(cut_faces.begin(), cut_faces.end()), cut_faces.end());
  auto sign_of = [&](Vertex_index v) {
    const double x = value(v);
    return x > 0 ? 1 : x < 0 ? -1 : 0;
  };
  const std::vector<Face_index> new_faces = cut_faces_at_zero(mesh, cut_faces, sign_of, maps);
  // Labels from the signs; faces with only zero corners keep theirs.
  touched_faces = corridor;
  touched_faces.insert(touched_faces.end(), new_faces.begin(), new_faces.end());
  for (Face_index f : touched_faces) {
    int s = 0;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      if (sign_of(v) != 0) s = sign_of(v);
    if (s > 0) piece[f] = positive;
    else if (s < 0) piece[f] = negative;
  }
  return true;
}

// The pieces' layouts from before the refinement, carried onto the refined faces: every new
// vertex lies in an old face, so the old layout, affine on that face, gives it a place. A
// piece whose outline did not change gets exactly its old layout; a piece that gained faces
// from a neighbour gets the neighbour's layout there, turned and moved onto its own over the
// vertices the two share (least squares). A warm start for the tester.
class Layout_transfer {
 public:
  // `pieces`: layouts of the faces of `mesh` as they are now; "f:face_before_curves" must
  // then be each face's own index (new faces copy it from their parent).
  Layout_transfer(const Surface_mesh& mesh, const std::vector<Flattened_patch>& pieces)
      : mesh_(mesh), piece_uv_(pieces.size()) {
    const std::size_t nf = mesh.number_of_faces() + mesh.number_of_removed_faces();
    old_piece_.assign(nf, -1);
    corners_.resize(nf);
    for (std::size_t p = 0; p < pieces.size(); ++p) {
      const Flattened_patch& piece = pieces[p];
      for (std::size_t i = 0; i < piece.faces.size(); ++i) {
        const Face_index f = piece.faces[i];
        old_piece_[f] = static_cast<int>(p);
        for (int c = 0; c < 3; ++c) {
          const int w = piece.corner_wedges[i][c];
          corners_[f][c] = {piece.wedge_vertices[static_cast<std::size_t>(w)], piece.uv[static_cast<std::size_t>(w)]};
          piece_uv_[p].emplace(piece.wedge_vertices[static_cast<std::size_t>(w)], piece.uv[static_cast<std::size_t>(w)]);
        }
      }
    }
  }

  // A start for piece `p` on `view`, or empty when part of it has no place.
  std::vector<Eigen::Vector2d> start(const Patch_view& view, std::size_t p,
                                     Surface_mesh::Property_map<Face_index, std::size_t> before) const {
    std::vector<Eigen::Vector2d> uv(view.number_of_wedges(), Eigen::Vector2d::Zero());
    std::vector<int> from(view.number_of_wedges(), -2);  // the old piece whose layout placed it
    for (std::size_t i = 0; i < view.number_of_faces(); ++i) {
      const Face_index old = Face_index(static_cast<Surface_mesh::size_type>(before[view.faces()[i]]));
      if (static_cast<std::size_t>(old) >= old_piece_.size() || old_piece_[old] < 0) return {};
      for (int w : view.wedges(i)) {
        const std::size_t k = static_cast<std::size_t>(w);
        if (from[k] == static_cast<int>(p)) continue;
        if (from[k] != -2 && old_piece_[old] != static_cast<int>(p)) continue;
        uv[k] = place(old, mesh_.point(view.vertex(k)));
        from[k] = old_piece_[old];
      }
    }
    // Wedges p's old layout placed stay; the rest is unfolded, then relaxed by ARAP.
    std::vector<char> held(from.size());
    for (std::size_t k = 0; k < from.size(); ++k) held[k] = from[k] == static_cast<int>(p);
    unfold_gained_faces(view, p, uv, from);
    // What unfolding did not reach: each neighbour's part turned and moved onto p's layout,
    // wedge by wedge, so that the old seam edge nearest it lands on itself: layouts cut apart
    // disagree along their seam by a fraction of an edge, so a fit over several shared
    // vertices would not do.
    std::map<int, std::vector<std::size_t>> foreign;
    for (std::size_t k = 0; k < from.size(); ++k)
      if (from[k] != static_cast<int>(p)) foreign[from[k]].push_back(k);
    for (const auto& [q, wedges] : foreign) {
      const auto& in_q = piece_uv_[static_cast<std::size_t>(q)];
      const auto& in_p = piece_uv_[p];
      std::vector<Vertex_index> shared;
      for (const auto& entry : in_q)
        if (in_p.count(entry.first)) shared.push_back(entry.first);
      if (shared.empty()) return {};
      for (std::size_t k : wedges) {
        const Point_3& x = mesh_.point(view.vertex(k));
        Vertex_index a = shared.front();
        for (Vertex_index v : shared)
          if (CGAL::squared_distance(x, mesh_.point(v)) < CGAL::squared_distance(x, mesh_.point(a))) a = v;
        Vertex_index b = a;
        for (Vertex_index w : CGAL::vertices_around_target(mesh_.halfedge(a), mesh_))
          if (w != a && in_q.count(w) && in_p.count(w) &&
              (b == a || CGAL::squared_distance(x, mesh_.point(w)) < CGAL::squared_distance(x, mesh_.point(b))))
            b = w;
        const Eigen::Vector2d qa = in_q.at(a), pa = in_p.at(a);
        double angle = 0;
        if (b != a) {
          const Eigen::Vector2d dq = in_q.at(b) - qa, dp = in_p.at(b) - pa;
          angle = std::atan2(dq.x() * dp.y() - dq.y() * dp.x(), dq.dot(dp));
        }
        uv[k] = pa + Eigen::Rotation2Dd(angle) * (uv[k] - qa);
      }
    }
    const Patch_geometry g(view);
    std::vector<Eigen::Vector2d> filled = uv;
    if (arap_fill(view, g, filled, held, 8)) uv = std::move(filled);
    return uv;
  }

 private:
  // The faces p gained from its neighbours laid out one by one across an edge already in
  // place, each with its own 3D shape: the strip a curve gains is a few faces wide, and the
  // neighbour's layout, turned onto p's, fits it only to a fraction of an edge (bear: start δ
  // up to 0.9, seam lengths off by up to 20 %).
  void unfold_gained_faces(const Patch_view& view, std::size_t p, std::vector<Eigen::Vector2d>& uv,
                           std::vector<int>& from) const {
    const int own = static_cast<int>(p);
    double orientation = 0;
    const std::size_t nf = view.number_of_faces();
    for (std::size_t i = 0; i < nf; ++i) {
      const auto& w = view.wedges(i);
      const std::size_t a = static_cast<std::size_t>(w[0]), b = static_cast<std::size_t>(w[1]),
                        c = static_cast<std::size_t>(w[2]);
      if (from[a] != own || from[b] != own || from[c] != own) continue;
      const Eigen::Vector2d e1 = uv[b] - uv[a], e2 = uv[c] - uv[a];
      orientation += e1.x() * e2.y() - e1.y() * e2.x();
    }
    const double sign = orientation < 0 ? -1.0 : 1.0;
    std::vector<char> placed(from.size());
    for (std::size_t k = 0; k < from.size(); ++k) placed[k] = from[k] == own;
    for (bool progress = true; progress;) {
      progress = false;
      for (std::size_t i = 0; i < nf; ++i) {
        const auto& w = view.wedges(i);
        int missing = -1, count = 0;
        for (int c = 0; c < 3; ++c)
          if (!placed[static_cast<std::size_t>(w[c])]) missing = c, ++count;
        if (count != 1) continue;
        // Corners a, b placed, in the face's order; c goes where the 3D triangle puts it.
        const std::size_t a = static_cast<std::size_t>(w[(missing + 1) % 3]),
                          b = static_cast<std::size_t>(w[(missing + 2) % 3]),
                          c = static_cast<std::size_t>(w[missing]);
        const Point_3 &pa = mesh_.point(view.vertex(a)), &pb = mesh_.point(view.vertex(b)),
                      &pc = mesh_.point(view.vertex(c));
        const Vector_3 ab = pb - pa, ac = pc - pa;
        const double lab = std::sqrt(ab.squared_length());
        if (!(lab > 0)) continue;
        const double along = (ab * ac) / lab, across = std::sqrt(CGAL::cross_product(ab, ac).squared_length()) / lab;
        const Eigen::Vector2d d = uv[b] - uv[a];
        const double scale = d.norm() / lab;
        if (!(scale > 0)) continue;
        const Eigen::Vector2d x = d / d.norm(), y(-x.y() * sign, x.x() * sign);
        // The face runs a → b → c, counter-clockwise when the layout is.
        uv[c] = uv[a] + scale * (along * x + across * y);
        placed[c] = 1;
        from[c] = own;
        progress = true;
      }
    }
  }

  // Where point x of old face f goes in its piece's old layout (barycentric in 3D).
  Eigen::Vector2d place(Face_index f, const Point_3& x) const {
    const auto& c = corners_[f];
    const Point_3 &a = mesh_.point(c[0].first), &b = mesh_.point(c[1].first), &d = mesh_.point(c[2].first);
    const Vector_3 v0 = b - a, v1 = d - a, v2 = x - a;
    const double d00 = v0 * v0, d01 = v0 * v1, d11 = v1 * v1, d20 = v2 * v0, d21 = v2 * v1;
    const double denom = d00 * d11 - d01 * d01;
    if (!(std::abs(denom) > 0)) return c[0].second;
    const double l1 = (d11 * d20 - d01 * d21) / denom, l2 = (d00 * d21 - d01 * d20) / denom;
    return (1 - l1 - l2) * c[0].second + l1 * c[1].second + l2 * c[2].second;
  }

  const Surface_mesh& mesh_;
  std::vector<int> old_piece_;
  std::vector<std::array<std::pair<Vertex_index, Eigen::Vector2d>, 3>> corners_;
  std::vector<std::map<Vertex_index, Eigen::Vector2d>> piece_uv_;
};

}  // namespace internal

/// "e:seam" and "v:seam" from face labels: an edge is a seam where its faces' labels differ,
/// or where `kept` says so (hard seams, darts and the cuts inside a piece).
template <class FacePieceMap, class KeptEdgeMap>
void seams_from_labels(const Surface_mesh& mesh, FacePieceMap piece, KeptEdgeMap kept, Seam_edge_map seams,
                       Seam_vertex_map seam_vertices) {
  for (Vertex_index v : mesh.vertices()) seam_vertices[v] = false;
  for (Edge_index e : mesh.edges()) {
    const Halfedge_index h = mesh.halfedge(e);
    const Face_index f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    const bool differ = f != Surface_mesh::null_face() && g != Surface_mesh::null_face() && piece[f] != piece[g];
    seams[e] = differ || kept[e];
    if (seams[e]) seam_vertices[mesh.source(h)] = seam_vertices[mesh.target(h)] = true;
  }
}

/// Re-traces every seam segment between two pieces as a smooth curve and refines the mesh
/// along it (see the file comment). `piece` labels the faces (each piece a disc, cut by
/// `seams`); `kept` marks the seams that stay on their edges whatever the labels (the hard
/// seams and the seams inside a piece); both gain the new elements. `seams` and
/// `seam_vertices` are rewritten. `moved_by`, when given (a map whose default is −1), receives
/// for every face that changed piece the number of the curve part that moved it: each curve
/// is cut into parts of about `options.part_edges` edges of its old path (a face belongs to
/// the part whose stretch of the old path is nearest it), numbered from 0 in the order the
/// curves are re-traced, so that a caller can undo a curve, or a part of it. Deterministic.
/// \throw Topology_error if the mesh is not a triangle mesh.
template <class FacePieceMap, class KeptEdgeMap>
Seam_curve_result smooth_seam_curves(Surface_mesh& mesh, FacePieceMap piece, KeptEdgeMap kept,
                                     Seam_edge_map seams, Seam_vertex_map seam_vertices,
                                     const Seam_curve_options& options = {},
                                     Surface_mesh::Property_map<Face_index, int>* moved_by = nullptr) {
  if (!CGAL::is_triangle_mesh(mesh)) throw Topology_error("smooth_seam_curves: the mesh is not a triangle mesh");
  if (!(options.smoothing_length > 0) || !(options.snap_fraction >= 0 && options.snap_fraction < 0.5))
    throw Invalid_argument("smooth_seam_curves: smoothing_length must be > 0, snap_fraction in [0, 0.5)");
  Seam_curve_result result;
  // Every face's label before the current segment; new faces copy their parent's (maps).
  auto previous = mesh.add_property_map<Face_index, std::size_t>("f:piece_before_curve", 0).first;
  for (Face_index f : mesh.faces()) previous[f] = piece[f];
  const internal::Element_maps maps(mesh);
  // Cone and saddle points, measured once: the refinement keeps the angles at every old vertex
  // and adds only flat points (the map is made after `maps`, so new vertices take 0).
  auto angle_defect = mesh.add_property_map<Vertex_index, double>("v:angle_defect_before_curves", 0.0).first;
  compute_angle_defect(mesh, angle_defect);
  const std::size_t faces_before = mesh.number_of_faces();
  const auto segments = extract_seam_segments(mesh, seams);
  auto piece_of = [&](Face_index f) {
    return f == Surface_mesh::null_face() ? std::numeric_limits<std::size_t>::max() : piece[f];
  };
  auto is_disc = [&](std::size_t p) {
    std::vector<Face_index> faces;
    for (Face_index f : mesh.faces())
      if (piece[f] == p) faces.push_back(f);
    return !faces.empty() && Patch_view(mesh, seams, seam_vertices, faces).is_disc();
  };
  for (const auto& segment : segments) {
    const Halfedge_index first = segment.halfedges.front();
    const std::size_t a = piece_of(mesh.face(first)), b = piece_of(mesh.face(mesh.opposite(first)));
    if (a == b || mesh.is_border(mesh.edge(first))) continue;
    ++result.curves;
    bool hard = false;
    for (Halfedge_index h : segment.halfedges) hard = hard || kept[mesh.edge(h)];
    if (hard) {
      ++result.hard_curves;
      continue;
    }
    // The old path, before the refinement splits it, for the parts of the curve.
    std::vector<Point_3> old_path;
    old_path.push_back(mesh.point(mesh.source(segment.halfedges.front())));
    for (Halfedge_index h : segment.halfedges) old_path.push_back(mesh.point(mesh.target(h)));
    std::vector<Face_index> touched;
    std::size_t added = 0;
    if (!internal::retrace_segment(mesh, piece, seams, segment.halfedges, a, b, options, maps, angle_defect,
                                   touched, added)) {
      ++result.hard_curves;
      continue;
    }
    result.added_vertices += added;
    seams_from_labels(mesh, piece, kept, seams, seam_vertices);
    if (is_disc(a) && is_disc(b)) {
      const std::size_t edges = segment.halfedges.size();
      const std::size_t parts =
          options.part_edges == 0 ? 1 : std::max<std::size_t>(1, (edges + options.part_edges / 2) / options.part_edges);
      for (Face_index f : touched)
        if (previous[f] != piece[f]) {
          if (moved_by) {
            const Halfedge_index h = mesh.halfedge(f);
            const Point_3 c = CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                             mesh.point(mesh.target(mesh.next(h))));
            std::size_t nearest = 0;
            for (std::size_t k = 1; k < old_path.size(); ++k)
              if (CGAL::squared_distance(c, old_path[k]) < CGAL::squared_distance(c, old_path[nearest])) nearest = k;
            const std::size_t part = std::min(parts - 1, nearest * parts / old_path.size());
            (*moved_by)[f] = static_cast<int>(result.curve_parts + part);
          }
          previous[f] = piece[f];
        }
      result.curve_parts += parts;
      ++result.smoothed_curves;
      continue;
    }
    // A piece would not stay a disc: the faces go back to their pieces (the refinement stays,
    // along the old seam).
    ++result.kept_curves;
    for (Face_index f : touched) piece[f] = previous[f];
    seams_from_labels(mesh, piece, kept, seams, seam_vertices);
  }
  mesh.remove_property_map(previous);
  mesh.remove_property_map(angle_defect);
  result.added_faces = mesh.number_of_faces() - faces_before;
  return result;
}

}  // namespace plushseg
