// SPDX-License-Identifier: GPL-3.0-or-later
//
// A symmetric layout for a nearly symmetric toy, the way a pattern maker draws one: one half
// of the surface, and its mirror image.
//
// make_mirror_symmetric() cuts the working mesh along the mirror plane (vertices close to it
// moved onto it, the edges that cross it split, the faces cut), keeps the half on the
// plane's positive side and adds that half's mirror image in place of the other, glued along
// the plane. The shape changes by no more than the toy's asymmetry (Mirror_symmetry's
// residual); the pieces are then found on it with the plane as a hard seam, so that no piece
// crosses it. mirror_kept_half() ends the run: the pieces of the kept half stay, and the
// other half is rebuilt as their mirror image, each piece's layout reflected. Every mirror
// pair is then one outline drawn twice, both sides of the centre seam one length, and every
// check holds on both halves because it holds on one.
#pragma once

#include <plushseg/errors.h>
#include <plushseg/internal/edge_paths.h>
#include <plushseg/local_seams.h>
#include <plushseg/mesh_preparation.h>
#include <plushseg/mirror_symmetry.h>
#include <plushseg/patch_view.h>
#include <plushseg/seam_curves.h>
#include <plushseg/simplification.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <type_traits>
#include <string>
#include <vector>

namespace plushseg {

struct Mirror_half_options {
  /// Vertices nearer the plane than this share of their shortest edge move onto it, so the
  /// cut makes no sliver where the plane passes close by a vertex.
  double snap_fraction = 0.2;
  /// Keep the half with more surface (the one with the raised paw or the longer ear, whichever
  /// way the plane's normal points); false: the half on the normal's side.
  bool keep_larger_half = true;
  /// mirror_kept_half(): the layout of the half cut into fewer pieces (the kept half's on a
  /// tie) is the one carried to both sides. The method cuts both halves of the symmetric mesh, and
  /// they seldom end alike: on the nine toys at 30 cm, the two choices differ by up to 14
  /// pieces (cow 51 against 65). False: always the kept half's.
  bool layout_from_fewer_pieces = true;
};

struct Mirror_half_report {
  int kept_side = 1;                 ///< +1: the half on the plane normal's side, −1: the other
  std::size_t kept_vertices = 0;     ///< the kept half's, the plane's included
  std::size_t plane_vertices = 0;    ///< on the plane: shared by both halves
  std::size_t snapped_vertices = 0;  ///< moved onto the plane
  std::size_t split_edges = 0;       ///< edges cut where they crossed the plane
  std::size_t kept_faces = 0;        ///< the other half has as many
};

/// Where mirror_kept_half() put the elements of the mesh it rebuilt: per old element, the new
/// one of the kept half and its mirror image (a vertex on the plane is its own image; a
/// dropped element has neither: Surface_mesh's null index).
struct Mirror_half_remap {
  /// The half whose pieces became the layout: 0 the kept half, 1 its mirror image.
  int layout_side = 0;
  std::vector<Vertex_index> vertex, mirror_vertex;
  std::vector<Edge_index> edge, mirror_edge;
  std::vector<Face_index> face, mirror_face;
};

namespace internal {

inline const char* mirror_side_name() { return "f:mirror_side"; }
inline const char* mirror_input_face_name() { return "f:mirror_input_index"; }
inline const char* mirror_input_vertex_name() { return "v:mirror_input_index"; }
inline const char* mirror_vertex_name() { return "v:mirror_vertex"; }

inline Face_index add_triangle(Surface_mesh& mesh, Vertex_index a, Vertex_index b, Vertex_index c) {
  const Face_index f = mesh.add_face(a, b, c);
  if (f == Surface_mesh::null_face())
    throw Topology_error("mirror halves: the two halves do not glue into a manifold mesh");
  return f;
}

// The face whose vertices are the images of f's (`mirror`: every vertex's image); null when
// there is none.
template <class MirrorVertexMap>
Face_index mirror_image_face(const Surface_mesh& mesh, const MirrorVertexMap& mirror, Face_index f) {
  const Halfedge_index h = mesh.halfedge(f);
  // Across the image of one edge, the face with the image of the third vertex.
  const Halfedge_index across = mesh.halfedge(mirror[mesh.source(h)], mirror[mesh.target(h)]);
  if (across == Halfedge_index()) return Face_index();
  const Vertex_index third = mirror[mesh.target(mesh.next(h))];
  for (Halfedge_index k : {across, mesh.opposite(across)})
    if (!mesh.is_border(k) && mesh.target(mesh.next(k)) == third) return mesh.face(k);
  return Face_index();
}


// The layout of a piece that is its own mirror image (`mirror`: every vertex's image, as
// mirror_kept_half() records it) made exactly symmetric: each wedge's point averaged with its
// mirror wedge's point reflected across the line the layout mirrors about best (through the
// mean of the pairs' midpoints, across their mean difference). Empty when a face's image is
// not in the piece.
template <class MirrorVertexMap>
std::vector<Eigen::Vector2d> mirror_symmetric_layout(const Patch_view& view, const MirrorVertexMap& mirror,
                                                     const std::vector<Eigen::Vector2d>& uv) {
  const Surface_mesh& mesh = view.mesh();
  const std::size_t nw = view.number_of_wedges();
  if (uv.size() != nw) return {};
  std::vector<int> image(nw, -1);
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
    const auto& h = view.halfedges(f);
    const Face_index g = mirror_image_face(mesh, mirror, mesh.face(h[0]));
    const int local = g == Face_index() ? -1 : view.local_face(g);
    if (local < 0) return {};
    for (Halfedge_index k : h)
      for (Halfedge_index l : view.halfedges(static_cast<std::size_t>(local)))
        if (mesh.target(l) == mirror[mesh.target(k)]) image[static_cast<std::size_t>(view.wedge_at_target(k))] = view.wedge_at_target(l);
  }
  for (std::size_t w = 0; w < nw; ++w)
    if (image[w] < 0 || image[static_cast<std::size_t>(image[w])] != static_cast<int>(w)) return {};
  // The line: its normal along the pairs' differences (their principal direction), through
  // the mean of their midpoints.
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  Eigen::Vector2d middle = Eigen::Vector2d::Zero();
  for (std::size_t w = 0; w < nw; ++w) {
    const Eigen::Vector2d d = uv[w] - uv[static_cast<std::size_t>(image[w])];
    scatter += d * d.transpose();
    middle += (uv[w] + uv[static_cast<std::size_t>(image[w])]) / 2;
  }
  middle /= static_cast<double>(nw);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues()(1) > 0)) return {};
  const Eigen::Vector2d normal = eigen.eigenvectors().col(1).normalized();
  const auto reflect = [&](const Eigen::Vector2d& p) { return p - 2 * (p - middle).dot(normal) * normal; };
  std::vector<Eigen::Vector2d> out(nw);
  for (std::size_t w = 0; w < nw; ++w) out[w] = (uv[w] + reflect(uv[static_cast<std::size_t>(image[w])])) / 2;
  return out;
}

// Whether a piece that is its own mirror image (`mirror`: every vertex's image; `side`: each
// face's half, 0 or 1) can be cut on the fold as its layout `uv` lies: the layout mirrors onto
// itself exactly, across the line its plane edges (the fold) lie on; the half of side 0 lies
// on one side of that line (a band round a body would fold onto itself); and the fold is at
// least `min_fold_share` of the piece's extent along it (a deep centre dart leaves a stub).
template <class MirrorVertexMap, class SideMap>
bool foldable_layout(const Patch_view& view, const MirrorVertexMap& mirror, const SideMap& side,
                     const std::vector<Eigen::Vector2d>& uv, double min_fold_share) {
  const Surface_mesh& mesh = view.mesh();
  const std::vector<Eigen::Vector2d> symmetric = mirror_symmetric_layout(view, mirror, uv);
  if (symmetric.empty() || uv.empty()) return false;
  Eigen::Vector2d low = uv.front(), high = uv.front();
  for (const Eigen::Vector2d& q : uv) {
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  }
  const double tolerance = 1e-6 * (high - low).norm();
  for (std::size_t w = 0; w < uv.size(); ++w)
    if ((symmetric[w] - uv[w]).norm() > tolerance) return false;
  // The fold: the wedges at the ends of the plane edges inside the piece.
  std::vector<int> fold;
  for (const Patch_view::Interior_edge& e : view.interior_edges())
    if (side[mesh.face(view.halfedges(static_cast<std::size_t>(e.face_a)).front())] !=
        side[mesh.face(view.halfedges(static_cast<std::size_t>(e.face_b)).front())])
      fold.insert(fold.end(), {e.wedge_a, e.wedge_b});
  if (fold.size() < 2) return false;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  for (int w : fold) at += uv[static_cast<std::size_t>(w)];
  at /= static_cast<double>(fold.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int w : fold) {
    const Eigen::Vector2d d = uv[static_cast<std::size_t>(w)] - at;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::Vector2d along = eigen.eigenvectors().col(1).normalized();
  const Eigen::Vector2d normal(-along.y(), along.x());
  double fold_low = std::numeric_limits<double>::infinity(), fold_high = -fold_low;
  for (int w : fold) {
    const double t = (uv[static_cast<std::size_t>(w)] - at).dot(along);
    fold_low = std::min(fold_low, t);
    fold_high = std::max(fold_high, t);
  }
  // Each half's signed distances from the line: one half on each side.
  double piece_low = std::numeric_limits<double>::infinity(), piece_high = -piece_low;
  std::array<double, 2> nearest{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  std::array<double, 2> farthest{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
    const int half = side[mesh.face(view.halfedges(f).front())] == 0 ? 0 : 1;
    for (int w : view.wedges(f)) {
      const Eigen::Vector2d q = uv[static_cast<std::size_t>(w)] - at;
      const double t = q.dot(along), d = q.dot(normal);
      piece_low = std::min(piece_low, t);
      piece_high = std::max(piece_high, t);
      nearest[half] = std::min(nearest[half], d);
      farthest[half] = std::max(farthest[half], d);
    }
  }
  const bool apart = (nearest[0] >= -tolerance && farthest[1] <= tolerance) ||
                     (farthest[0] <= tolerance && nearest[1] >= -tolerance);
  return apart && fold_high - fold_low >= min_fold_share * (piece_high - piece_low);
}

// Edge-connected components of the faces.
inline std::size_t count_face_components(const Surface_mesh& mesh) {
  std::vector<char> seen(mesh.number_of_faces(), 0);
  std::size_t components = 0;
  std::vector<Face_index> stack;
  for (Face_index start : mesh.faces()) {
    if (seen[start]) continue;
    ++components;
    seen[start] = 1;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Face_index f = stack.back();
      stack.pop_back();
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        const Halfedge_index o = mesh.opposite(h);
        if (mesh.is_border(o) || seen[mesh.face(o)]) continue;
        seen[mesh.face(o)] = 1;
        stack.push_back(mesh.face(o));
      }
    }
  }
  return components;
}

inline Point_3 mirrored_input_point(const Normalization& frame, const Mirror_plane& plane, const Point_3& working) {
  return frame.to_input(plane.reflect(working));
}

// A flattened piece on `target` whose faces are the images of `piece`'s faces on `source`
// (`image` of each source face; `image_vertex` of each vertex, per source vertex index), its
// layout carried corner by corner and reflected when `mirrored` (u → −u: the images' faces
// turn the other way round, so the layout keeps its orientation).
inline Flattened_patch carry_piece(const Surface_mesh& source, const Flattened_patch& piece, const Surface_mesh& target,
                                   const std::vector<Face_index>& image, const std::vector<Vertex_index>& image_vertex,
                                   bool mirrored) {
  std::vector<Face_index> faces;
  faces.reserve(piece.faces.size());
  for (Face_index f : piece.faces) faces.push_back(image[f]);
  const auto seams = target.property_map<Edge_index, bool>("e:seam").first;
  const auto seam_vertices = target.property_map<Vertex_index, bool>("v:seam").first;
  const Patch_view view(target, seams, seam_vertices, faces);
  Flattened_patch out;
  out.faces = faces;
  out.uv.assign(view.number_of_wedges(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < piece.faces.size(); ++i) {
    const Halfedge_index h0 = source.halfedge(piece.faces[i]);
    Halfedge_index h = h0;
    for (int k = 0; k < 3; ++k, h = source.next(h)) {
      const Vertex_index want = image_vertex[source.target(h)];
      for (int j = 0; j < 3; ++j)
        if (target.target(view.halfedges(i)[j]) == want) {
          Eigen::Vector2d uv = piece.uv[static_cast<std::size_t>(piece.corner_wedges[i][k])];
          if (mirrored) uv.x() = -uv.x();
          out.uv[static_cast<std::size_t>(view.wedges(i)[j])] = uv;
        }
    }
  }
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) out.corner_wedges.push_back(view.wedges(f));
  for (std::size_t w = 0; w < view.number_of_wedges(); ++w) out.wedge_vertices.push_back(view.vertex(w));
  out.delta = piece.delta;
  out.area = piece.area;
  out.flipped_faces = piece.flipped_faces;
  out.tester = piece.tester;
  return out;
}

// Copies every property map of the value types the stages use from `from` to `to`, element by
// element through `source_of` (the element of `from` each element of `to` takes its values
// from); maps named in `skip` are left to the caller.
template <class Index, class SourceOf>
void copy_property_maps(const Surface_mesh& from, Surface_mesh& to, SourceOf source_of,
                        const std::vector<std::string>& skip) {
  auto copy = [&](auto tag, const std::string& name) {
    using T = decltype(tag);
    const auto [old_map, found] = from.property_map<Index, T>(name);
    if (!found) return false;
    auto new_map = to.add_property_map<Index, T>(name, T()).first;
    if constexpr (std::is_same_v<Index, Vertex_index>) {
      for (Index x : to.vertices()) new_map[x] = old_map[source_of(x)];
    } else if constexpr (std::is_same_v<Index, Edge_index>) {
      for (Index x : to.edges()) new_map[x] = old_map[source_of(x)];
    } else {
      for (Index x : to.faces()) new_map[x] = old_map[source_of(x)];
    }
    return true;
  };
  for (const std::string& name : from.properties<Index>()) {
    if (name.size() < 2 || name[1] != ':' || name == "v:point" || name == "v:connectivity" ||
        name == "h:connectivity" || name == "f:connectivity" || name == "v:removed" || name == "e:removed" ||
        name == "f:removed" || std::find(skip.begin(), skip.end(), name) != skip.end())
      continue;
    copy(double(), name) || copy(bool(), name) || copy(std::size_t(), name) || copy(int(), name) ||
        copy(Point_3(), name);
  }
}

// A mesh of the `kept` faces of `mesh` and their mirror images: the kept faces' vertices in
// their order, then the images of those not `on_plane` (a vertex on the plane is its own
// image); the kept faces in their order, then their images turned the other way round. The
// images' "v:input_index" is none and their "v:input_point" mirrored; the kept vertices keep
// theirs. Per element of the new mesh, the element of `mesh` it comes from.
struct Mirror_glue {
  Surface_mesh mesh;
  std::vector<Vertex_index> source_vertex;
  std::vector<Face_index> source_face;
  std::vector<Vertex_index> vertex, mirror_vertex;  // per old vertex (null: not kept)
  std::vector<Face_index> face, mirror_face;        // per old face
  std::size_t kept_vertices = 0;
  bool is_image(Vertex_index v) const { return static_cast<std::size_t>(v) >= kept_vertices; }
  bool is_image(Face_index f) const { return static_cast<std::size_t>(f) * 2 >= mesh.number_of_faces(); }
};

template <class OnPlane>
Mirror_glue glue_mirror_image(const Surface_mesh& mesh, const std::vector<Face_index>& kept, OnPlane on_plane,
                              const Mirror_plane& plane, const Normalization& frame) {
  Mirror_glue g;
  Surface_mesh& sym = g.mesh;
  std::vector<char> used(mesh.number_of_vertices(), 0);
  for (Face_index f : kept)
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) used[v] = 1;
  g.vertex.assign(mesh.number_of_vertices(), Vertex_index());
  g.mirror_vertex.assign(mesh.number_of_vertices(), Vertex_index());
  for (Vertex_index v : mesh.vertices())
    if (used[v]) {
      g.vertex[v] = sym.add_vertex(mesh.point(v));
      g.source_vertex.push_back(v);
    }
  g.kept_vertices = g.source_vertex.size();
  for (Vertex_index v : mesh.vertices()) {
    if (!used[v]) continue;
    if (on_plane(v)) {
      g.mirror_vertex[v] = g.vertex[v];
    } else {
      g.mirror_vertex[v] = sym.add_vertex(plane.reflect(mesh.point(v)));
      g.source_vertex.push_back(v);
    }
  }
  g.face.assign(mesh.number_of_faces(), Face_index());
  g.mirror_face.assign(mesh.number_of_faces(), Face_index());
  for (Face_index f : kept) {
    const Halfedge_index h = mesh.halfedge(f);
    g.face[f] = add_triangle(sym, g.vertex[mesh.source(h)], g.vertex[mesh.target(h)],
                             g.vertex[mesh.target(mesh.next(h))]);
    g.source_face.push_back(f);
  }
  for (Face_index f : kept) {
    const Halfedge_index h = mesh.halfedge(f);
    g.mirror_face[f] = add_triangle(sym, g.mirror_vertex[mesh.source(h)], g.mirror_vertex[mesh.target(mesh.next(h))],
                                    g.mirror_vertex[mesh.target(h)]);
    g.source_face.push_back(f);
  }
  const auto old_input_index = input_vertex_index_map(mesh);
  const auto old_input_point = input_point_map(mesh);
  auto input_index = sym.add_property_map<Vertex_index, std::size_t>("v:input_index").first;
  auto input_point = sym.add_property_map<Vertex_index, Point_3>("v:input_point").first;
  for (Vertex_index v : sym.vertices()) {
    const Vertex_index s = g.source_vertex[v];
    input_index[v] = g.is_image(v) ? std::numeric_limits<std::size_t>::max() : old_input_index[s];
    input_point[v] = g.is_image(v) ? mirrored_input_point(frame, plane, mesh.point(s)) : old_input_point[s];
  }
  return g;
}

}  // namespace internal

/// The working mesh of `prepared` made mirror-symmetric across `plane` (see the file
/// comment), the larger half kept (Mirror_half_options::keep_larger_half). The result keeps
/// `prepared`'s frame, input points and counts; its vertices of the kept half keep their "v:input_index" and "v:input_point", the mirrored ones have none
/// and their input point mirrored; every face keeps "f:input_index" (a mirrored face: the input
/// face nearest its centre) and gets "f:mirror_side" (int: 0 kept, 1 mirrored),
/// "f:mirror_input_index" and "v:mirror_input_index" (the input face and vertex at its mirror
/// image, where there is one), "v:mirror_vertex" (each vertex's mirror image, a vertex on the
/// plane its own), and "f:input_label" (the input's label times two plus the side: the plane is a label boundary,
/// which Structural_seam_options::label_seams makes a hard seam).
/// \throw Topology_error when the halves do not glue into a manifold mesh (a face lying in the
///        plane, a half that touches the plane at a single vertex) or would not have as many
///        parts (edge-connected components) as the toy.
/// \throw Invalid_argument when `prepared.mesh` has no faces or is not indexable.
inline Prepared_mesh make_mirror_symmetric(const Prepared_mesh& prepared, const Mirror_plane& plane,
                                           const Mirror_half_options& options = {},
                                           Mirror_half_report* report = nullptr) {
  internal::require_triangle_mesh(prepared.mesh, "make_mirror_symmetric");
  Surface_mesh mesh = prepared.mesh;
  Mirror_half_report counts;
  if (options.keep_larger_half) {
    double positive = 0, negative = 0;
    for (Face_index f : mesh.faces()) {
      const Halfedge_index h = mesh.halfedge(f);
      const Point_3 centre = CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                            mesh.point(mesh.target(mesh.next(h))));
      (plane.signed_distance(centre) > 0 ? positive : negative) += internal::face_area(mesh, f);
    }
    if (negative > positive) {  // keep that one: it is the positive side of the plane turned round
      Mirror_plane turned{-plane.normal, -plane.offset};
      Mirror_half_options as_given = options;
      as_given.keep_larger_half = false;
      Prepared_mesh out = make_mirror_symmetric(prepared, turned, as_given, report);
      if (report) report->kept_side = -1;
      return out;
    }
  }
  // Which side every vertex is on (0: on the plane), the close ones moved onto it.
  std::vector<double> shortest(mesh.number_of_vertices(), std::numeric_limits<double>::infinity());
  for (Edge_index e : mesh.edges()) {
    const Halfedge_index h = mesh.halfedge(e);
    const double l = std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    for (Vertex_index v : {mesh.source(h), mesh.target(h)}) shortest[v] = std::min(shortest[v], l);
  }
  auto side = mesh.add_property_map<Vertex_index, int>("v:mirror_vertex_side", 0).first;
  std::vector<double> distance(mesh.number_of_vertices());
  for (Vertex_index v : mesh.vertices()) {
    distance[v] = plane.signed_distance(mesh.point(v));
    const bool close = std::abs(distance[v]) <= options.snap_fraction * shortest[v];
    side[v] = close ? 0 : distance[v] > 0 ? 1 : -1;
  }
  // A face whose three corners would all move onto the plane would lie in it: its corner
  // farthest from the plane stays where it is.
  for (bool changed = true; changed;) {
    changed = false;
    for (Face_index f : mesh.faces()) {
      Vertex_index farthest;
      double far = 0;
      bool flat = true;
      for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
        flat = flat && side[v] == 0;
        if (std::abs(distance[v]) > far) {
          far = std::abs(distance[v]);
          farthest = v;
        }
      }
      if (!flat || far == 0) continue;
      side[farthest] = distance[farthest] > 0 ? 1 : -1;
      changed = true;
    }
  }
  // The halves glue into a manifold mesh only where the surface crosses the plane: around a
  // vertex on it, one run of faces on each side; along an edge in it, a face on each side. A
  // vertex moved onto the plane where that does not hold stays where it is.
  auto unsnap = [&](Vertex_index v) {
    if (side[v] != 0 || distance[v] == 0) return false;
    side[v] = distance[v] > 0 ? 1 : -1;
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (Vertex_index v : mesh.vertices()) {
      if (side[v] != 0) continue;
      int changes = 0, previous = 0, first = 0;
      for (Vertex_index w : CGAL::vertices_around_target(mesh.halfedge(v), mesh)) {
        if (side[w] == 0) continue;
        if (first == 0) first = side[w];
        if (previous != 0 && side[w] != previous) ++changes;
        previous = side[w];
      }
      if (previous != 0 && first != previous) ++changes;
      if (changes != 2) changed = unsnap(v) || changed;
    }
    for (Edge_index e : mesh.edges()) {
      const Halfedge_index h = mesh.halfedge(e);
      const Vertex_index a = mesh.source(h), b = mesh.target(h);
      if (side[a] != 0 || side[b] != 0 || mesh.is_border(e)) continue;
      const int s1 = side[mesh.target(mesh.next(h))], s2 = side[mesh.target(mesh.next(mesh.opposite(h)))];
      if (s1 * s2 < 0) continue;
      changed = (std::abs(distance[a]) >= std::abs(distance[b]) ? unsnap(a) || unsnap(b) : unsnap(b) || unsnap(a)) ||
                changed;
    }
  }
  auto moved_input_index = input_vertex_index_map(mesh);
  auto moved_input_point = input_point_map(mesh);
  for (Vertex_index v : mesh.vertices())
    if (side[v] == 0 && distance[v] != 0) {
      // Moved, it is no longer the input's vertex: written as one the cut added.
      ++counts.snapped_vertices;
      mesh.point(v) = mesh.point(v) - distance[v] * plane.normal;
      moved_input_index[v] = std::numeric_limits<std::size_t>::max();
      moved_input_point[v] = prepared.normalization.to_input(mesh.point(v));
    }
  // Split the crossing edges, then the faces they crossed, at the plane.
  {
    const internal::Element_maps maps(mesh);
    std::vector<Edge_index> crossing;
    for (Edge_index e : mesh.edges())
      if (side[mesh.vertex(e, 0)] * side[mesh.vertex(e, 1)] < 0) crossing.push_back(e);
    std::vector<Face_index> cut;
    for (Edge_index e : crossing) {
      const Halfedge_index h = mesh.halfedge(e);
      const double da = plane.signed_distance(mesh.point(mesh.source(h)));
      const double db = plane.signed_distance(mesh.point(mesh.target(h)));
      for (Halfedge_index g : {h, mesh.opposite(h)})
        if (!mesh.is_border(g)) cut.push_back(mesh.face(g));
      const Vertex_index x = internal::split_edge_at(mesh, e, da / (da - db), maps);
      mesh.point(x) = mesh.point(x) - plane.signed_distance(mesh.point(x)) * plane.normal;
      side[x] = 0;
      ++counts.split_edges;
    }
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    internal::cut_faces_at_zero(mesh, cut, [&side](Vertex_index v) { return side[v]; }, maps);
  }
  // The kept half's faces, and which of its vertices lie on the plane.
  std::vector<Face_index> kept;
  for (Face_index f : mesh.faces()) {
    int s = 0;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) s = s != 0 ? s : side[v];
    if (s == 0) throw Topology_error("make_mirror_symmetric: a face lies in the mirror plane");
    if (s > 0) kept.push_back(f);
  }
  if (kept.empty()) throw Topology_error("make_mirror_symmetric: nothing lies on the plane's positive side");
  Prepared_mesh out;
  out.normalization = prepared.normalization;
  out.report = prepared.report;
  out.label_names = prepared.label_names;
  out.input_points = prepared.input_points;
  internal::Mirror_glue glue = internal::glue_mirror_image(
      mesh, kept, [&side](Vertex_index v) { return side[v] == 0; }, plane, out.normalization);
  Surface_mesh& sym = glue.mesh;
  counts.kept_vertices = glue.kept_vertices;
  counts.plane_vertices = 2 * glue.kept_vertices - sym.number_of_vertices();
  counts.kept_faces = kept.size();
  // A part of the toy wholly on the other side, with no image on this one (a badge on one
  // cheek: too small to move the residual), would be lost.
  const std::size_t parts = internal::count_face_components(prepared.mesh), now = internal::count_face_components(sym);
  if (parts != now)
    throw Topology_error("make_mirror_symmetric: the toy's " + std::to_string(parts) + " parts would become " +
                         std::to_string(now));
  // Maps: the input's, with the mirrored half's own values.
  const auto old_input_face = input_face_index_map(mesh);
  const auto [old_label, has_label] = mesh.property_map<Face_index, int>("f:input_label");
  auto input_face = sym.add_property_map<Face_index, std::size_t>("f:input_index").first;
  auto mirror_input_face = sym.add_property_map<Face_index, std::size_t>(internal::mirror_input_face_name()).first;
  auto label = sym.add_property_map<Face_index, int>("f:input_label").first;
  auto mirror_side = sym.add_property_map<Face_index, int>(internal::mirror_side_name()).first;
  // The input face under each kept face's mirror image (for the mirrored faces, now and after
  // the mesh is refined).
  std::vector<Point_3> reflected;
  for (Face_index f : kept) {
    const Halfedge_index h = mesh.halfedge(f);
    reflected.push_back(plane.reflect(CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                                     mesh.point(mesh.target(mesh.next(h))))));
  }
  const std::vector<Face_index> under = nearest_faces(prepared.mesh, reflected);
  const auto original_input_face = input_face_index_map(prepared.mesh);
  for (Face_index f : sym.faces()) {
    const std::size_t k = static_cast<std::size_t>(f) % kept.size();
    const bool is_image = glue.is_image(f);
    const Face_index s = glue.source_face[f];
    mirror_input_face[f] = is_image ? old_input_face[s] : original_input_face[under[k]];
    input_face[f] = is_image ? original_input_face[under[k]] : old_input_face[s];
    label[f] = 2 * (has_label ? std::max(old_label[s], 0) : 0) + (is_image ? 1 : 0);
    mirror_side[f] = is_image ? 1 : 0;
  }
  // Per vertex, the input vertex at its mirror image: a mirrored vertex's source, a vertex on
  // the plane itself.
  const auto glued_input_index = input_vertex_index_map(sym);
  auto mirror_input_vertex = sym.add_property_map<Vertex_index, std::size_t>(internal::mirror_input_vertex_name()).first;
  for (Vertex_index v : sym.vertices()) {
    const Vertex_index image = glue.mirror_vertex[glue.source_vertex[v]];
    mirror_input_vertex[v] = glue.is_image(v) ? glued_input_index[glue.vertex[glue.source_vertex[v]]]
                             : image == v   ? glued_input_index[v]
                                            : std::numeric_limits<std::size_t>::max();
  }
  // Each vertex's mirror image (a vertex on the plane its own).
  auto mirror_vertex = sym.add_property_map<Vertex_index, Vertex_index>(internal::mirror_vertex_name()).first;
  for (Vertex_index v : sym.vertices()) mirror_vertex[v] = glue.is_image(v) ? glue.vertex[glue.source_vertex[v]]
                                                                            : glue.mirror_vertex[glue.source_vertex[v]];
  out.mesh = std::move(sym);
  if (report) *report = counts;
  return out;
}

/// Ends a run on make_mirror_symmetric()'s mesh (refined since, with its "f:mirror_side"
/// carried to the new faces): the mesh is rebuilt from one half and its mirror image, and
/// `pieces` become that half's pieces, each followed by its mirror image. The half is the kept
/// one, or with Mirror_half_options::layout_from_fewer_pieces the one with fewer pieces; the
/// rebuilt mesh lies where make_mirror_symmetric()'s did either way, with the input's vertices
/// and faces where the kept half has them (their maps carried over; "v:input_index" of the
/// others none, their "v:input_point" mirrored, their "f:input_index" the input face under
/// them), "f:mirror_side" 0 on the kept half's side, and "v:mirror_vertex" each vertex's
/// mirror image (a vertex on the plane its own). Each even piece lies on that side.
/// \throw Topology_error when a piece has faces on both sides or the halves do not glue.
/// \throw Invalid_argument when the mesh lacks make_mirror_symmetric()'s maps.
inline Mirror_half_remap mirror_kept_half(Prepared_mesh& prepared, const Mirror_plane& plane,
                                          std::vector<Flattened_patch>& pieces,
                                          const Mirror_half_options& options = {}) {
  const Surface_mesh& mesh = prepared.mesh;
  const auto side = internal::required_property_map<Face_index, int>(mesh, internal::mirror_side_name());
  const auto mirror_input_face =
      internal::required_property_map<Face_index, std::size_t>(mesh, internal::mirror_input_face_name());
  const auto mirror_input_vertex =
      internal::required_property_map<Vertex_index, std::size_t>(mesh, internal::mirror_input_vertex_name());
  std::vector<int> piece_side(pieces.size(), -1);
  std::array<std::size_t, 2> count{0, 0};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    for (Face_index f : pieces[k].faces) {
      if (piece_side[k] >= 0 && side[f] != piece_side[k])
        throw Topology_error("mirror_kept_half: a piece has faces on both sides of the plane");
      piece_side[k] = side[f];
    }
    if (piece_side[k] == 0 || piece_side[k] == 1) ++count[piece_side[k]];
  }
  Mirror_half_remap remap;
  const int from = remap.layout_side =
      options.layout_from_fewer_pieces && count[1] < count[0] ? 1 : 0;
  std::vector<char> on_other(mesh.number_of_vertices(), 0);  // a vertex of both halves lies on the plane
  for (Face_index f : mesh.faces())
    if (side[f] != from)
      for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) on_other[v] = 1;
  std::vector<Face_index> kept;
  for (Face_index f : mesh.faces())
    if (side[f] == from) kept.push_back(f);
  internal::Mirror_glue glue = internal::glue_mirror_image(
      mesh, kept, [&on_other](Vertex_index v) { return on_other[v] != 0; }, plane, prepared.normalization);
  Surface_mesh& sym = glue.mesh;
  const std::vector<Vertex_index>& source_vertex = glue.source_vertex;
  const std::vector<Face_index>& source_face = glue.source_face;
  remap.vertex = glue.vertex;
  remap.mirror_vertex = glue.mirror_vertex;
  // Edges: each new edge from the kept edge it is (the image of).
  auto source_edge = [&](Edge_index e) {
    const Halfedge_index h = sym.halfedge(e);
    return mesh.edge(mesh.halfedge(source_vertex[sym.source(h)], source_vertex[sym.target(h)]));
  };
  remap.edge.assign(mesh.number_of_edges(), Edge_index());
  remap.mirror_edge.assign(mesh.number_of_edges(), Edge_index());
  for (Edge_index e : sym.edges()) {
    const Halfedge_index h = sym.halfedge(e);
    const bool is_image = glue.is_image(sym.source(h)) || glue.is_image(sym.target(h));
    (is_image ? remap.mirror_edge : remap.edge)[source_edge(e)] = e;
  }
  // An edge on the plane is its own image.
  for (Edge_index e : mesh.edges())
    if (remap.edge[e] != Edge_index() && remap.mirror_edge[e] == Edge_index()) {
      const Halfedge_index h = mesh.halfedge(e);
      if (on_other[mesh.source(h)] && on_other[mesh.target(h)]) remap.mirror_edge[e] = remap.edge[e];
    }
  internal::copy_property_maps<Vertex_index>(mesh, sym, [&](Vertex_index v) { return source_vertex[v]; },
                                             {"v:input_index", "v:input_point", internal::mirror_input_vertex_name()});
  internal::copy_property_maps<Edge_index>(mesh, sym, source_edge, {});
  internal::copy_property_maps<Face_index>(mesh, sym, [&](Face_index f) { return source_face[f]; },
                                           {"f:input_index", internal::mirror_side_name(),
                                            internal::mirror_input_face_name()});
  // The input's vertices and faces are where the kept half lies: on the copies when the kept
  // half is the layout's, on the images when its mirror image is.
  const auto old_input_face = input_face_index_map(mesh);
  const auto old_input_index = input_vertex_index_map(mesh);
  auto input_index = sym.add_property_map<Vertex_index, std::size_t>("v:input_index").first;
  auto input_point = sym.add_property_map<Vertex_index, Point_3>("v:input_point").first;
  auto new_mirror_vertex = sym.add_property_map<Vertex_index, std::size_t>(internal::mirror_input_vertex_name()).first;
  for (Vertex_index v : sym.vertices()) {
    const Vertex_index s = source_vertex[v];
    input_index[v] = glue.is_image(v) ? mirror_input_vertex[s] : old_input_index[s];
    new_mirror_vertex[v] = glue.is_image(v) ? old_input_index[s] : mirror_input_vertex[s];
    if (glue.is_image(v) && input_index[v] < prepared.input_points.size())
      input_point[v] = prepared.input_points[input_index[v]];
  }
  // Each vertex's mirror image on the rebuilt mesh (a vertex on the plane its own).
  auto mirror_vertex = sym.add_property_map<Vertex_index, Vertex_index>(internal::mirror_vertex_name()).first;
  for (Vertex_index v : mesh.vertices())
    if (glue.vertex[v] != Vertex_index()) {
      mirror_vertex[glue.vertex[v]] = glue.mirror_vertex[v];
      mirror_vertex[glue.mirror_vertex[v]] = glue.vertex[v];
    }
  auto input_face = sym.add_property_map<Face_index, std::size_t>("f:input_index").first;
  auto new_mirror_face = sym.add_property_map<Face_index, std::size_t>(internal::mirror_input_face_name()).first;
  auto new_side = sym.add_property_map<Face_index, int>(internal::mirror_side_name()).first;
  for (Face_index f : sym.faces()) {
    const Face_index s = source_face[f];
    input_face[f] = glue.is_image(f) ? mirror_input_face[s] : old_input_face[s];
    new_mirror_face[f] = glue.is_image(f) ? old_input_face[s] : mirror_input_face[s];
    new_side[f] = glue.is_image(f) == (from == 0) ? 1 : 0;
  }
  // The pieces of the layout's half, each followed by its image: the one on the kept side
  // first.
  std::vector<Flattened_patch> carried;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (piece_side[k] != from) continue;
    Flattened_patch copy = internal::carry_piece(mesh, pieces[k], sym, glue.face, remap.vertex, false);
    Flattened_patch image = internal::carry_piece(mesh, pieces[k], sym, glue.mirror_face, remap.mirror_vertex, true);
    if (from == 1) std::swap(copy, image);
    carried.push_back(std::move(copy));
    carried.push_back(std::move(image));
  }
  remap.face = glue.face;
  remap.mirror_face = glue.mirror_face;
  prepared.mesh = std::move(sym);
  pieces = std::move(carried);
  return remap;
}

}  // namespace plushseg
