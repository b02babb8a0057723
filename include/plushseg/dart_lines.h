// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9e, beside the seam curves (seam_curves.h): darts re-traced as straight lines. A dart
// (a slit inside a piece, from its outline to a point inside it) is sewn as one straight line
// from its mouth to its tip, but the local seams cut it along the mesh's edges, a shortest edge
// path that zig-zags. Each dart becomes the line from its mouth to its tip drawn in the plane
// that fits the faces around it, carried onto the surface: in that plane u(x) = (x − mouth) ·
// e₂, with e₁ along the line and e₂ across it, and the dart's new course is u's zero set,
// walked face by face from the mouth to the tip. A dart is a few edges long, so the plane
// lies close to the surface there. The mesh is refined as for a seam curve: the edges the line
// crosses are split, the faces it runs through cut, and a crossing within `snap_fraction` of an
// edge's end moves onto that vertex. The dart still passes through the cone and saddle points
// on its old path (angle defect over `pinned_angle_defect`), straight from one to the next. A
// part whose line would leave its piece, meet another seam or cross a face that folds over in
// that plane keeps its edges.
//
// The other slits inside a piece, which end at no tip (a tree of darts between its branch
// points and its mouths, the cut that opens a tube from outline to outline), are drawn
// straight the same way from one end to the other where Dart_line_options::slit_segments asks:
// they are a fifth (spot, stuffedtoy) to over half (dino) of the slits' length, and on cow and
// dino more jagged than the darts.
//
// Only `kept` changes (the seams inside a piece are the kept ones; seams_from_labels() makes
// "e:seam" from it), and the caller's maps record which edges were and are each dart's, so
// that restore_dart() gives a dart its old course back where its piece no longer passes the
// developability test: the refinement stays, along the old path.
#pragma once

#include <plushseg/seam_curves.h>

#include <limits>
#include <vector>

namespace plushseg {

struct Dart_line_options {
  /// A crossing closer than this (fraction of the edge) to a vertex moves onto it.
  double snap_fraction = 0.2;
  /// A dart vertex whose angle defect |2π − Σθ| exceeds this (radians) stays on the dart,
  /// which is straight between such points: a piece that took the cone point inside would
  /// no longer flatten (Seam_curve_options::pinned_angle_defect).
  double pinned_angle_defect = 0.05;
  /// The slits inside a piece that end at no tip are drawn straight too, from one end to the
  /// other (between the cone points on them): the segments of a tree of darts between its
  /// branch points and mouths, and the cuts that open a tube from outline to outline, which
  /// neither the darts nor the seam curves (seams between two pieces) re-trace. Off by
  /// default: with the whole pipeline, dino's seam jaggedness 1.120 → 1.108 (its worst curve of
  /// five edges or more 1.47 → 1.36) and cow's 1.124 → 1.119, but dino 67 → 69 pieces and
  /// armadillo's surface in spiky pieces 33 → 44 % (Seam_curve_options::straight_slits).
  bool slit_segments = false;
};

struct Dart_line_result {
  std::size_t darts = 0;          ///< seam segments inside a piece that end at a tip
  std::size_t straightened = 0;   ///< re-traced as straight lines
  /// Seam segments inside a piece from junction to junction (Dart_line_options::slit_segments),
  /// and those re-traced as straight lines.
  std::size_t slit_segments = 0, straightened_slits = 0;
  std::size_t added_vertices = 0;
};

/// The dart map's value for an edge that is no dart's.
constexpr std::size_t no_dart = std::numeric_limits<std::size_t>::max();

namespace internal {

// The dart's new course (see the file comment): the faces the line runs through, the edges it
// crosses (halfedge and parameter along it), and its stops in order from the mouth to the tip:
// a vertex, or a crossing named by its number (`vertex` null). `across` and `origin` give
// each vertex its side, the sign of (x − origin) · across. Empty `stops` when the dart keeps
// its edges.
struct Dart_course {
  struct Stop {
    Vertex_index vertex;
    std::size_t crossing = 0;
  };
  std::vector<Face_index> faces;
  std::vector<std::pair<Halfedge_index, double>> crossings;
  std::vector<Stop> stops;
  Point_3 origin;
  Vector_3 across;
};

template <class FacePieceMap>
Dart_course walk_dart_line(const Surface_mesh& mesh, FacePieceMap piece, Seam_edge_map seams,
                           Seam_vertex_map seam_vertices, const std::vector<Halfedge_index>& dart,
                           const Dart_line_options& options) {
  Dart_course out;
  const Vertex_index mouth = mesh.source(dart.front()), tip = mesh.target(dart.back());
  const std::size_t p = piece[mesh.face(dart.front())];
  std::vector<char> on_dart_edge(mesh.number_of_edges() + mesh.number_of_removed_edges(), 0);
  std::vector<char> on_dart_vertex(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
  auto face_normal = [&](Face_index f) { return triangle_normal(mesh, mesh.halfedge(f)); };
  Vector_3 normal(0, 0, 0);
  for (Halfedge_index h : dart) {
    on_dart_edge[mesh.edge(h)] = 1;
    on_dart_vertex[mesh.source(h)] = on_dart_vertex[mesh.target(h)] = 1;
    for (Face_index f : CGAL::faces_around_target(h, mesh))
      if (f != Surface_mesh::null_face() && piece[f] == p) normal = normal + face_normal(f);
  }
  const Point_3& origin = mesh.point(mouth);
  const Vector_3 chord = mesh.point(tip) - origin;
  if (!(normal.squared_length() > 0) || !(chord.squared_length() > 0)) return {};
  normal = normal / std::sqrt(normal.squared_length());
  Vector_3 along = chord - (chord * normal) * normal;
  if (!(along.squared_length() > 1e-6 * chord.squared_length())) return {};
  along = along / std::sqrt(along.squared_length());
  const Vector_3 across = CGAL::cross_product(normal, along);
  out.origin = origin;
  out.across = across;
  const double length = (mesh.point(tip) - origin) * along;
  std::vector<char> on_course(on_dart_vertex.size(), 0);
  auto u = [&](Vertex_index v) { return v == mouth || v == tip ? 0.0 : (mesh.point(v) - origin) * across; };
  auto s = [&](Vertex_index v) { return (mesh.point(v) - origin) * along; };
  // A face of the piece that does not fold over in the plane.
  auto usable = [&](Face_index f) {
    if (f == Surface_mesh::null_face() || piece[f] != p) return false;
    const Vector_3 n = face_normal(f);
    return n * normal > 0;
  };
  // A vertex the line may pass through: the tip, a free vertex or one of the old path's.
  auto passable = [&](Vertex_index v) {
    return v == tip || (v != mouth && !on_course[v] && (!seam_vertices[v] || on_dart_vertex[v]));
  };
  struct Exit {
    Face_index face;
    Halfedge_index side;  // the side the line leaves the face through
    double t;             // where, along `side`
  };
  // Onto a vertex near an end of the exit side (not an end of the side come through, `entry`),
  // or none.
  auto snapped = [&](const Exit& x, Halfedge_index entry) {
    auto end_of_entry = [&](Vertex_index w) {
      return entry != Surface_mesh::null_halfedge() && (w == mesh.source(entry) || w == mesh.target(entry));
    };
    if (x.t <= options.snap_fraction && !end_of_entry(mesh.source(x.side))) return mesh.source(x.side);
    if (x.t >= 1 - options.snap_fraction && !end_of_entry(mesh.target(x.side))) return mesh.target(x.side);
    return Surface_mesh::null_vertex();
  };
  on_course[mouth] = 1;
  out.stops.push_back({mouth, 0});
  Vertex_index at = mouth;                              // at a vertex, or
  Halfedge_index entry = Surface_mesh::null_halfedge();  // at a crossing of this halfedge, from its face
  const std::size_t max_steps = 8 * dart.size() + 32;
  for (std::size_t step = 0; step < max_steps; ++step) {
    Exit exit{Surface_mesh::null_face(), Surface_mesh::null_halfedge(), 0};
    Vertex_index next = Surface_mesh::null_vertex();
    if (at != Surface_mesh::null_vertex()) {
      if (at == tip) break;
      // The faces around the vertex whose opposite side the line crosses ahead of it; where
      // the line runs through a vertex, every face beside it snaps onto that vertex.
      std::vector<Exit> ahead;
      for (Halfedge_index h : CGAL::halfedges_around_source(at, mesh)) {
        const Face_index f = mesh.face(h);
        if (f == Surface_mesh::null_face() || piece[f] != p) continue;
        const Halfedge_index side = mesh.next(h);
        const double ua = u(mesh.source(side)), ub = u(mesh.target(side));
        if (ua * ub > 0 || (ua == 0 && ub == 0)) continue;
        const double t = ua / (ua - ub);
        if (s(mesh.source(side)) + t * (s(mesh.target(side)) - s(mesh.source(side))) <= s(at)) continue;
        ahead.push_back({f, side, t});
      }
      if (ahead.empty()) return {};
      next = snapped(ahead.front(), Surface_mesh::null_halfedge());
      for (const Exit& x : ahead)
        if (snapped(x, Surface_mesh::null_halfedge()) != next) return {};
      if (next == Surface_mesh::null_vertex()) {
        if (ahead.size() != 1) return {};
        exit = ahead.front();
      }
      // Vertex to vertex: along an edge of the face, which is not cut.
    } else {
      const Halfedge_index back = mesh.opposite(entry);  // b → a, in the face ahead
      const Face_index f = mesh.face(back);
      const Halfedge_index ac = mesh.next(back), cb = mesh.next(ac);
      const Vertex_index a = mesh.source(ac), c = mesh.target(ac);
      const double ua = u(a), uc = u(c);
      if (uc == 0) exit = {f, ac, 1.0};  // the tip
      else if ((uc > 0) == (ua > 0)) exit = {f, cb, uc / (uc - u(mesh.target(cb)))};
      else exit = {f, ac, ua / (ua - uc)};
      next = snapped(exit, entry);
    }
    if (exit.face != Surface_mesh::null_face()) {
      if (!usable(exit.face)) return {};
      out.faces.push_back(exit.face);
    }
    if (next != Surface_mesh::null_vertex()) {
      if (!passable(next) || s(next) > length * (1 + 1e-9)) return {};
      on_course[next] = 1;
      out.stops.push_back({next, 0});
      at = next;
      entry = Surface_mesh::null_halfedge();
      continue;
    }
    const Halfedge_index side = exit.side;
    const double t = exit.t;
    if (!(t > 0 && t < 1)) return {};
    if (s(mesh.source(side)) + t * (s(mesh.target(side)) - s(mesh.source(side))) > length * (1 + 1e-9)) return {};
    if (seams[mesh.edge(side)] && !on_dart_edge[mesh.edge(side)]) return {};
    if (mesh.is_border(mesh.opposite(side))) return {};
    out.crossings.push_back({side, t});
    out.stops.push_back({Surface_mesh::null_vertex(), out.crossings.size() - 1});
    at = Surface_mesh::null_vertex();
    entry = side;
  }
  if (at != tip) return {};
  // Each face the line runs through has exactly two of its stops on its outline (its corners
  // and the crossings of its sides), so that it is cut once.
  std::vector<std::size_t> crossings_of(on_dart_edge.size(), 0);
  for (const auto& c : out.crossings) ++crossings_of[mesh.edge(c.first)];
  for (Face_index f : out.faces) {
    std::size_t count = 0;
    for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh))
      count += on_course[mesh.target(h)] + crossings_of[mesh.edge(h)];
    if (count != 2) return {};
  }
  return out;
}

}  // namespace internal

namespace internal {

// One part of dart `k` (halfedges from one kept point to the next) re-traced as a straight
// line; returns whether it was.
template <class FacePieceMap, class KeptEdgeMap>
bool straighten_dart_part(Surface_mesh& mesh, FacePieceMap piece, KeptEdgeMap kept, Seam_edge_map seams,
                          Seam_vertex_map seam_vertices, Surface_mesh::Property_map<Edge_index, std::size_t> old_dart,
                          Surface_mesh::Property_map<Edge_index, std::size_t> new_dart,
                          const std::vector<Halfedge_index>& part, std::size_t k, const Dart_line_options& options,
                          const Element_maps& maps, std::size_t& added_vertices) {
  const Dart_course course = walk_dart_line(mesh, piece, seams, seam_vertices, part, options);
  if (course.stops.size() < 2) return false;
  for (Halfedge_index h : part) old_dart[mesh.edge(h)] = k;
  std::vector<Vertex_index> stops;  // a crossing becomes the vertex that splits its edge
  for (const auto& stop : course.stops) {
    if (stop.vertex != Surface_mesh::null_vertex()) {
      stops.push_back(stop.vertex);
      continue;
    }
    const auto [h, t] = course.crossings[stop.crossing];
    const Edge_index e = mesh.edge(h);
    stops.push_back(split_edge_at(mesh, e, mesh.halfedge(e) == h ? t : 1 - t, maps));
    ++added_vertices;
  }
  std::vector<char> on_course(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
  for (Vertex_index v : stops) on_course[v] = 1;
  auto sign_of = [&](Vertex_index v) {
    if (on_course[v]) return 0;
    return (mesh.point(v) - course.origin) * course.across < 0 ? -1 : 1;
  };
  std::vector<Face_index> faces = course.faces;
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  cut_faces_at_zero(mesh, faces, sign_of, maps);
  std::vector<Edge_index> line;
  for (std::size_t i = 0; i + 1 < stops.size(); ++i) {
    const auto [h, found] = CGAL::halfedge(stops[i], stops[i + 1], mesh);
    if (!found) throw Topology_error("straighten_darts: the dart's line is not along the refined edges");
    line.push_back(mesh.edge(h));
  }
  for (Edge_index e : mesh.edges())  // the old path (split where the line crossed it), not the earlier parts' lines
    if (old_dart[e] == k && new_dart[e] != k) kept[e] = false;
  for (Edge_index e : line) {  // a seam now: the darts after this one go round it
    kept[e] = true;
    new_dart[e] = k;
    seams[e] = true;
    seam_vertices[mesh.vertex(e, 0)] = seam_vertices[mesh.vertex(e, 1)] = true;
  }
  return true;
}

}  // namespace internal

/// Re-traces every dart as a straight line (see the file comment). A dart is a seam segment
/// with the same piece on both sides (`piece`), kept (`kept`), from a junction to a tip (a
/// vertex where no other seam edge meets it). `old_dart` and `new_dart` (edge maps whose
/// default is `no_dart`) receive for every edge of a straightened dart its number, the old
/// edges in one and the new in the other. `kept`, `seams` and `seam_vertices` follow; the
/// mesh's maps take the new elements as in smooth_seam_curves().
/// \throw Topology_error if the mesh is not a triangle mesh.
template <class FacePieceMap, class KeptEdgeMap>
Dart_line_result straighten_darts(Surface_mesh& mesh, FacePieceMap piece, KeptEdgeMap kept, Seam_edge_map seams,
                                  Seam_vertex_map seam_vertices,
                                  Surface_mesh::Property_map<Edge_index, std::size_t> old_dart,
                                  Surface_mesh::Property_map<Edge_index, std::size_t> new_dart,
                                  const Dart_line_options& options = {}) {
  if (!CGAL::is_triangle_mesh(mesh)) throw Topology_error("straighten_darts: the mesh is not a triangle mesh");
  if (!(options.snap_fraction >= 0 && options.snap_fraction < 0.5))
    throw Invalid_argument("straighten_darts: snap_fraction must be in [0, 0.5)");
  Dart_line_result result;
  const internal::Element_maps maps(mesh);
  // Made after `maps`, which therefore leave it alone: the darts' parts are cut before any split.
  auto angle_defect = mesh.add_property_map<Vertex_index, double>("v:angle_defect_before_dart_lines", 0.0).first;
  compute_angle_defect(mesh, angle_defect);
  const std::vector<std::size_t> valence = seam_valence(mesh, seams);
  std::vector<std::vector<Halfedge_index>> darts;
  std::vector<char> is_slit;  // per dart: a slit from junction to junction
  for (const auto& segment : extract_seam_segments(mesh, seams)) {
    if (segment.closed) continue;
    const Halfedge_index first = segment.halfedges.front();
    if (mesh.is_border(mesh.edge(first))) continue;
    const Face_index f = mesh.face(first), g = mesh.face(mesh.opposite(first));
    if (piece[f] != piece[g]) continue;
    bool all_kept = true;
    for (Halfedge_index h : segment.halfedges) all_kept = all_kept && kept[mesh.edge(h)];
    if (!all_kept) continue;
    const Vertex_index a = mesh.source(first), b = mesh.target(segment.halfedges.back());
    // A dart has a tip at one end; a slit (Dart_line_options::slit_segments) at neither.
    const bool tip_at_a = valence[a] == 1, tip_at_b = valence[b] == 1;
    const bool slit = !tip_at_a && !tip_at_b;
    if (tip_at_a == tip_at_b && !(slit && options.slit_segments && a != b)) continue;
    std::vector<Halfedge_index> dart = segment.halfedges;
    if (tip_at_a) {  // mouth first
      std::reverse(dart.begin(), dart.end());
      for (Halfedge_index& h : dart) h = mesh.opposite(h);
    }
    is_slit.push_back(slit);
    darts.push_back(std::move(dart));
  }
  for (char slit : is_slit) ++(slit ? result.slit_segments : result.darts);
  for (std::size_t k = 0; k < darts.size(); ++k) {
    // The parts between the cone points the dart keeps.
    std::vector<std::vector<Halfedge_index>> parts(1);
    for (Halfedge_index h : darts[k]) {
      parts.back().push_back(h);
      if (std::abs(angle_defect[mesh.target(h)]) > options.pinned_angle_defect) parts.emplace_back();
    }
    bool straightened = false;
    for (const std::vector<Halfedge_index>& part : parts)
      if (part.size() >= 2)  // one edge is straight already
        straightened = internal::straighten_dart_part(mesh, piece, kept, seams, seam_vertices, old_dart, new_dart,
                                                      part, k, options, maps, result.added_vertices) ||
                       straightened;
    if (straightened) ++(is_slit[k] ? result.straightened_slits : result.straightened);
  }
  mesh.remove_property_map(angle_defect);
  seams_from_labels(mesh, piece, kept, seams, seam_vertices);
  return result;
}

/// Gives dart `k` its old course back (after straighten_darts()): its old edges kept again,
/// its new ones no longer, where they are not old ones too. The caller then rebuilds the
/// seams with seams_from_labels().
template <class KeptEdgeMap>
void restore_dart(const Surface_mesh& mesh, KeptEdgeMap kept,
                  Surface_mesh::Property_map<Edge_index, std::size_t> old_dart,
                  Surface_mesh::Property_map<Edge_index, std::size_t> new_dart, std::size_t k) {
  for (Edge_index e : mesh.edges()) {
    if (old_dart[e] == k) kept[e] = true;
    else if (new_dart[e] == k) kept[e] = false;
    if (new_dart[e] == k) new_dart[e] = no_dart;
  }
}

}  // namespace plushseg
