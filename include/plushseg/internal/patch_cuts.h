// SPDX-License-Identifier: GPL-3.0-or-later
//
// Cutting one patch in two, on its Patch_view and without editing the seams: which faces a cut
// leaves together, whether the parts are discs, the parts' shapes on a layout, and straight
// cuts across a layout re-traced along the line. Local seams, the final flattening and piece
// reshaping choose their cuts with these.
#pragma once

#include <plushseg/internal/cheapest_path.h>
#include <plushseg/internal/graph_search.h>
#include <plushseg/internal/union_find.h>
#include <plushseg/patch_view.h>
#include <plushseg/piece_shape.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace plushseg::internal {

// Faces of `faces` connected across interior edges, restricted to `member` (by local face).
inline std::vector<std::vector<int>> components_within(const Patch_view& view,
                                                       const std::vector<char>& member) {
  const int nf = static_cast<int>(view.number_of_faces());
  std::vector<std::vector<int>> adjacent(nf);
  for (const auto& e : view.interior_edges()) {
    adjacent[e.face_a].push_back(e.face_b);
    adjacent[e.face_b].push_back(e.face_a);
  }
  std::vector<int> label(nf, -1);
  std::vector<std::vector<int>> out;
  for (int f = 0; f < nf; ++f) {
    if (!member[f] || label[f] >= 0) continue;
    out.emplace_back();
    std::vector<int> stack{f};
    label[f] = static_cast<int>(out.size()) - 1;
    while (!stack.empty()) {
      const int g = stack.back();
      stack.pop_back();
      out.back().push_back(g);
      for (int n : adjacent[g])
        if (member[n] && label[n] < 0) {
          label[n] = label[f];
          stack.push_back(n);
        }
    }
  }
  return out;
}

// The interior edges between faces in `side` and faces not in it.
inline std::vector<Edge_index> cut_between(const Patch_view& view, const std::vector<char>& side) {
  std::vector<Edge_index> cut;
  for (const auto& e : view.interior_edges())
    if (side[e.face_a] != side[e.face_b]) cut.push_back(e.edge);
  return cut;
}

// An isoline cut snapped to mesh edges zigzags from face to face. Each of its paths between
// two ends (on the patch boundary, or where paths meet) is replaced by the cheapest path under
// W between the same ends, through the patch's interior within `rings` face rings of the old
// path, if that is cheaper. Closed loops stay.
template <class EdgeWeightMap>
std::vector<Edge_index> smooth_cut(const Patch_view& view, const std::vector<Edge_index>& cut, EdgeWeightMap weights,
                                   std::size_t rings) {
  const Surface_mesh& mesh = view.mesh();
  std::vector<char> interior(mesh.number_of_edges(), 0), in_cut(mesh.number_of_edges(), 0);
  for (const auto& e : view.interior_edges()) interior[e.edge] = 1;
  std::vector<int> degree(mesh.number_of_vertices(), 0);
  for (Edge_index e : cut) {
    in_cut[e] = 1;
    ++degree[mesh.vertex(e, 0)];
    ++degree[mesh.vertex(e, 1)];
  }
  auto inside = [&](Vertex_index v) {  // all around v inside the patch, off its boundary
    for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
      if (!interior[mesh.edge(h)]) return false;
    return true;
  };
  auto is_end = [&](Vertex_index v) { return degree[v] != 2 || !inside(v); };
  // The cut's paths, walked from their ends.
  std::vector<char> walked(mesh.number_of_edges(), 0);
  std::vector<std::vector<Halfedge_index>> paths;
  for (Edge_index e0 : cut)
    for (int k = 0; k < 2; ++k) {
      const Vertex_index start = mesh.vertex(e0, k);
      if (walked[e0] || !is_end(start)) continue;
      std::vector<Halfedge_index> path;
      Halfedge_index h = mesh.halfedge(e0);
      if (mesh.source(h) != start) h = mesh.opposite(h);
      for (;;) {
        walked[mesh.edge(h)] = 1;
        path.push_back(h);
        const Vertex_index v = mesh.target(h);
        if (is_end(v)) break;
        Halfedge_index next;
        for (Halfedge_index g : CGAL::halfedges_around_source(v, mesh))
          if (in_cut[mesh.edge(g)] && !walked[mesh.edge(g)]) next = g;
        if (next == Halfedge_index()) break;
        h = next;
      }
      paths.push_back(std::move(path));
    }
  std::vector<Edge_index> out;
  for (Edge_index e : cut)
    if (!walked[e]) out.push_back(e);  // loops
  for (const auto& path : paths) {
    const Vertex_index s = mesh.source(path.front()), t = mesh.target(path.back());
    double old_cost = 0;
    std::vector<Vertex_index> vertices{s};
    for (Halfedge_index h : path) {
      old_cost += get(weights, mesh.edge(h));
      vertices.push_back(mesh.target(h));
    }
    std::vector<char> own(mesh.number_of_edges(), 0);
    for (Halfedge_index h : path) own[mesh.edge(h)] = 1;
    const std::vector<char> near = faces_near(mesh, vertices, rings);
    auto edge_allowed = [&](Edge_index e) {
      const Halfedge_index h = mesh.halfedge(e);
      return interior[e] && near[mesh.face(h)] && near[mesh.face(mesh.opposite(h))] && (!in_cut[e] || own[e]);
    };
    auto vertex_allowed = [&](Vertex_index v) {
      if (!inside(v)) return false;
      for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
        if (in_cut[mesh.edge(h)] && !own[mesh.edge(h)]) return false;
      return true;
    };
    std::vector<Halfedge_index> better = s == t ? std::vector<Halfedge_index>()
                                                : cheapest_path(mesh, s, t, edge_allowed, vertex_allowed,
                                                                [&](Edge_index e) { return get(weights, e); });
    double new_cost = 0;
    for (Halfedge_index h : better) new_cost += get(weights, mesh.edge(h));
    const auto& chosen = !better.empty() && new_cost < old_cost ? better : path;
    for (Halfedge_index h : chosen) out.push_back(mesh.edge(h));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Whether `part_faces` (local faces of `view`) is a disc once `cut` is cut: counted on the
// view, without editing anything. The caller checks that the part is connected.
inline bool is_disc_part(const Patch_view& view, const std::vector<int>& part_faces, const std::vector<Edge_index>& cut) {
  std::vector<std::size_t> cut_sorted(cut.begin(), cut.end());
  std::sort(cut_sorted.begin(), cut_sorted.end());
  auto is_cut = [&](Edge_index e) {
    return std::binary_search(cut_sorted.begin(), cut_sorted.end(), static_cast<std::size_t>(e));
  };
  // Wedges of the part: union corners across interior edges kept inside the part.
  Union_find corners(3 * part_faces.size());
  std::vector<int> index_of(view.number_of_faces(), -1);
  for (std::size_t i = 0; i < part_faces.size(); ++i) index_of[part_faces[i]] = static_cast<int>(i);
  std::size_t boundary = 0;
  for (const auto& e : view.interior_edges()) {
    const int a = index_of[e.face_a], b = index_of[e.face_b];
    if (a < 0 && b < 0) continue;
    if (a < 0 || b < 0 || is_cut(e.edge)) {
      boundary += (a >= 0) + (b >= 0);
      continue;
    }
    // Join the corners at both ends of the shared edge.
    for (int end = 0; end < 2; ++end) {
      const int wedge = end ? e.wedge_b : e.wedge_a;
      int ka = -1, kb = -1;
      for (int k = 0; k < 3; ++k) {
        if (view.wedges(e.face_a)[k] == wedge) ka = k;
        if (view.wedges(e.face_b)[k] == wedge) kb = k;
      }
      corners.unite(3 * a + ka, 3 * b + kb);
    }
  }
  for (int f : part_faces)
    for (int k = 0; k < 3; ++k)
      if (view.is_boundary(static_cast<std::size_t>(f), k)) ++boundary;
  std::vector<char> root(3 * part_faces.size(), 0);
  std::size_t wedges = 0;
  for (std::size_t c = 0; c < root.size(); ++c)
    if (!root[corners.find(c)]++) ++wedges;
  const std::size_t faces = part_faces.size();
  const long chi = static_cast<long>(wedges) - static_cast<long>((3 * faces + boundary) / 2) +
                   static_cast<long>(faces);
  // A connected orientable surface with χ = 1 is a disc (χ = 2 − 2g − b with b ≥ 1).
  return chi == 1;
}

// The parts of the view once `cut` is cut: its faces joined across interior edges not in it.
inline std::vector<std::vector<int>> parts_after_cut(const Patch_view& view, const std::vector<Edge_index>& cut) {
  std::vector<Edge_index> sorted = cut;
  std::sort(sorted.begin(), sorted.end());
  const int nf = static_cast<int>(view.number_of_faces());
  Union_find parts(static_cast<std::size_t>(nf));
  for (const auto& e : view.interior_edges())
    if (!std::binary_search(sorted.begin(), sorted.end(), e.edge))
      parts.unite(static_cast<std::size_t>(e.face_a), static_cast<std::size_t>(e.face_b));
  std::vector<int> index(nf, -1);
  std::vector<std::vector<int>> out;
  for (int f = 0; f < nf; ++f) {
    int& i = index[parts.find(static_cast<std::size_t>(f))];
    if (i < 0) {
      i = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[i].push_back(f);
  }
  return out;
}

// Whether `cut` splits the view into exactly two discs of at least `min_part` faces each.
inline bool splits_into_two_discs(const Patch_view& view, const std::vector<Edge_index>& cut, std::size_t min_part) {
  const auto parts = parts_after_cut(view, cut);
  return parts.size() == 2 && parts[0].size() >= min_part && parts[1].size() >= min_part &&
         is_disc_part(view, parts[0], cut) && is_disc_part(view, parts[1], cut);
}

// The shape on `uv` of the part of `view` made of the local faces with in_part[f] (its
// outline: the patch boundary and the edges to faces outside it).
inline Piece_shape part_shape(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                              const std::vector<char>& in_part) {
  Piece_shape shape;
  const Surface_mesh& mesh = view.mesh();
  std::vector<Eigen::Vector2d> points;
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
    if (!in_part[f]) continue;
    const auto& w = view.wedges(f);
    shape.area += std::abs(cross_2(uv[w[0]], uv[w[1]], uv[w[2]])) / 2;
    for (int k = 0; k < 3; ++k) {
      points.push_back(uv[w[k]]);
      bool outline = view.is_boundary(f, k);
      if (!outline) {
        const int g = view.local_face(mesh.face(mesh.opposite(view.halfedges(f)[k])));
        outline = g < 0 || !in_part[g];
      }
      if (outline) shape.outline += (uv[w[k]] - uv[view.wedge_at_source(static_cast<int>(f), k)]).norm();
    }
  }
  measure_hull(shape, points);
  return shape;
}

// A closed outline on a layout, cut by chords between its points: the shape of the polygon
// that the arc from one point to another, closed by the chord back, encloses (area, outline
// and hull; the outline counts the chord). Reshaping and splitting score chords with it.
struct Outline_arcs {
  std::vector<Eigen::Vector2d> at;  ///< the outline's points, in order
  std::vector<double> along;        ///< arc length to each point (and, last, the whole outline)

  explicit Outline_arcs(std::vector<Eigen::Vector2d> points) : at(std::move(points)), along(at.size() + 1, 0.0) {
    const std::size_t n = at.size();
    for (std::size_t i = 0; i < n; ++i) along[i + 1] = along[i] + (at[(i + 1) % n] - at[i]).norm();
  }
  std::size_t size() const { return at.size(); }
  // The outline's length from `from` forwards to `to`.
  double arc_length(std::size_t from, std::size_t to) const {
    return to >= from ? along[to] - along[from] : along[at.size()] - along[from] + along[to];
  }
  // Twice the signed area of the polygon from `from` forwards to `to`, closed.
  double twice_signed_area(std::size_t from, std::size_t to) const {
    double twice = 0;
    const std::size_t n = at.size();
    for (std::size_t k = from; k != to; k = (k + 1) % n) {
      const Eigen::Vector2d &p = at[k], &q = at[(k + 1) % n];
      twice += p.x() * q.y() - p.y() * q.x();
    }
    return twice + at[to].x() * at[from].y() - at[to].y() * at[from].x();
  }
  Piece_shape shape(std::size_t from, std::size_t to) const {
    Piece_shape shape;
    std::vector<Eigen::Vector2d> points;
    for (std::size_t k = from;; k = (k + 1) % at.size()) {
      points.push_back(at[k]);
      if (k == to) break;
    }
    shape.area = std::abs(twice_signed_area(from, to)) / 2;
    shape.outline = arc_length(from, to) + (at[to] - at[from]).norm();
    measure_hull(shape, points);
    return shape;
  }
};

// A patch's layout seen as a plane figure: per face its centroid and (unsigned) area, the
// total, the direction of the major axis of the faces' centroids (area-weighted), and the
// mean length of an interior edge.
struct Layout_frame {
  std::vector<Eigen::Vector2d> centroid;
  std::vector<double> area;
  double total_area = 0;
  double major_axis = 0;  ///< angle, radians
  double mean_edge = 1;

  Layout_frame(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) {
    const std::size_t nf = view.number_of_faces();
    centroid.resize(nf);
    area.resize(nf);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& w = view.wedges(f);
      centroid[f] = (uv[w[0]] + uv[w[1]] + uv[w[2]]) / 3;
      area[f] = std::abs(cross_2(uv[w[0]], uv[w[1]], uv[w[2]])) / 2 + 1e-300;  // never 0: quantiles move
      total_area += area[f];
      mean += area[f] * centroid[f];
    }
    mean /= total_area;
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    for (std::size_t f = 0; f < nf; ++f) covariance += area[f] * (centroid[f] - mean) * (centroid[f] - mean).transpose();
    major_axis = 0.5 * std::atan2(2 * covariance(0, 1), covariance(0, 0) - covariance(1, 1));
    double sum = 0;
    for (const auto& e : view.interior_edges()) sum += (uv[e.wedge_a] - uv[e.wedge_b]).norm();
    if (!view.interior_edges().empty() && sum > 0) mean_edge = sum / static_cast<double>(view.interior_edges().size());
  }
};

// A line of the layout: the points x with normal·x = offset.
struct Layout_line {
  Eigen::Vector2d normal;
  double offset = 0;
};

// The line with this normal that leaves `share` of the layout's area on its low side (where
// normal·x < offset).
inline Layout_line line_at_share(const Layout_frame& frame, const Eigen::Vector2d& normal, double share) {
  const std::size_t nf = frame.centroid.size();
  std::vector<double> along(nf);
  for (std::size_t f = 0; f < nf; ++f) along[f] = normal.dot(frame.centroid[f]);
  std::vector<std::size_t> order(nf);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return along[a] < along[b]; });
  double running = 0;
  for (std::size_t f : order) {
    running += frame.area[f];
    if (running >= share * frame.total_area) return {normal, along[f]};
  }
  return {normal, nf ? along[order.back()] : 0.0};
}

// The faces above `line` (by centroid), with the stray bits of either side, where the outline
// bends back across the line, given to the other side: each side is then one component.
inline std::vector<char> faces_above(const Patch_view& view, const Layout_frame& frame, const Layout_line& line) {
  const int nf = static_cast<int>(view.number_of_faces());
  std::vector<char> side(nf, 0);
  for (int f = 0; f < nf; ++f) side[f] = line.normal.dot(frame.centroid[f]) > line.offset;
  for (int flip = 0; flip < 2; ++flip) {
    std::vector<char> mine(nf, 0);
    for (int f = 0; f < nf; ++f) mine[f] = side[f] == flip;
    const auto parts = components_within(view, mine);
    if (parts.size() < 2) continue;
    const auto largest = std::max_element(parts.begin(), parts.end(),
                                          [](const auto& a, const auto& b) { return a.size() < b.size(); });
    for (const auto& part : parts)
      if (&part != &*largest)
        for (int f : part) side[f] = static_cast<char>(!flip);
  }
  return side;
}

// The edge path through the patch's interior from boundary wedge `from` to boundary wedge `to`
// that hugs `line`: the cheapest within `corridor` mean edge lengths of the line, at the cost
// of its layout length times 1 + (distance from the line / mean edge)². Sorted; empty when
// there is none. O(patch).
inline std::vector<Edge_index> hug_line_between(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                                const Layout_frame& frame, const Layout_line& line, int from, int to,
                                                double corridor = 3) {
  std::vector<char> on_boundary(view.number_of_wedges(), 0);
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop) on_boundary[view.wedge_at_source(h)] = 1;
  const double limit = corridor * frame.mean_edge;
  Adjacency graph(view.number_of_wedges());
  for (const auto& e : view.interior_edges()) {
    const Eigen::Vector2d mid = (uv[e.wedge_a] + uv[e.wedge_b]) / 2;
    const double off = line.normal.dot(mid) - line.offset;
    if (std::abs(off) > limit) continue;
    const double cost = (uv[e.wedge_a] - uv[e.wedge_b]).norm() * (1 + (off / frame.mean_edge) * (off / frame.mean_edge));
    const int id = static_cast<int>(static_cast<std::size_t>(e.edge));
    graph[e.wedge_a].push_back({e.wedge_b, cost, id});
    graph[e.wedge_b].push_back({e.wedge_a, cost, id});
  }
  const Search_tree tree = shortest_paths(
      graph, {from}, [&](int v) { return v == from || !on_boundary[v]; }, [&](int v) { return v == to; });
  if (!tree.reached(to)) return {};
  std::vector<Edge_index> path;
  for (int id : tree_path(tree, to)) path.push_back(Edge_index(static_cast<Surface_mesh::size_type>(id)));
  std::sort(path.begin(), path.end());
  return path;
}

// A cut snapped to the faces on either side of a line zigzags around it. Re-traced as the edge
// path between the same two boundary ends that hugs the line (hug_line_between()). Returns
// `cut` unchanged when it is not one path from boundary to boundary or no such path exists.
inline std::vector<Edge_index> hug_line(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                        const Layout_frame& frame, const Layout_line& line,
                                        const std::vector<Edge_index>& cut, double corridor = 3) {
  std::vector<char> on_boundary(view.number_of_wedges(), 0);
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop) on_boundary[view.wedge_at_source(h)] = 1;
  std::vector<Edge_index> sorted = cut;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> degree(view.number_of_wedges(), 0);
  for (const auto& e : view.interior_edges())
    if (std::binary_search(sorted.begin(), sorted.end(), e.edge)) ++degree[e.wedge_a], ++degree[e.wedge_b];
  std::vector<int> ends;
  for (int w = 0; w < static_cast<int>(degree.size()); ++w)
    if (degree[w] > 0 && on_boundary[w]) ends.push_back(w);
  if (ends.size() != 2) return cut;
  std::vector<Edge_index> path = hug_line_between(view, uv, frame, line, ends[0], ends[1], corridor);
  return path.empty() ? cut : path;
}

// The cut along `line`: the edges between the faces on its two sides, re-traced along it
// (hug_line()). Empty when the two sides are not two discs of at least `min_part` faces.
inline std::vector<Edge_index> cut_along_line(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                              const Layout_frame& frame, const Layout_line& line,
                                              std::size_t min_part, bool retrace = true) {
  const std::vector<char> above = faces_above(view, frame, line);
  std::vector<Edge_index> cut = cut_between(view, above);
  if (cut.empty() || !splits_into_two_discs(view, cut, min_part)) return {};
  if (retrace) {
    std::vector<Edge_index> along = hug_line(view, uv, frame, line, cut);
    if (along != cut && splits_into_two_discs(view, along, min_part)) return along;
  }
  std::sort(cut.begin(), cut.end());
  return cut;
}

// The straight cut across a patch's layout that leaves the two best-shaped parts: lines in
// `directions` directions (from across the major axis) at the offsets that leave 50, 40 or
// 60 % of the area below, scored by the worse of the two parts' shape qualities on the layout
// (ShapePolicy::quality()), less a tenth of the cut's length over √area (a shorter cut for the
// same shapes). A straight cut of a convex piece leaves two convex pieces. Empty when no line
// gives two discs of at least `min_part` faces.
template <class ShapePolicy>
std::vector<Edge_index> best_shaped_cut(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv,
                                        const ShapePolicy& shape_policy, std::size_t min_part, bool retrace = true,
                                        std::size_t directions = 8) {
  if (view.number_of_faces() < 2 || uv.size() != view.number_of_wedges()) return {};
  const Layout_frame frame(view, uv);
  const double scale = std::sqrt(frame.total_area);
  double best_score = -std::numeric_limits<double>::infinity();
  Layout_line best;
  bool found = false;
  for (std::size_t k = 0; k < directions; ++k) {
    const double angle = frame.major_axis + M_PI * static_cast<double>(k) / static_cast<double>(directions);
    const Eigen::Vector2d normal(std::cos(angle), std::sin(angle));
    for (double share : {0.5, 0.4, 0.6}) {
      const Layout_line line = line_at_share(frame, normal, share);
      const std::vector<char> above = faces_above(view, frame, line);
      const std::vector<Edge_index> cut = cut_between(view, above);
      if (cut.empty() || !splits_into_two_discs(view, cut, min_part)) continue;
      std::vector<char> below(above.size());
      for (std::size_t f = 0; f < above.size(); ++f) below[f] = !above[f];
      double length = 0;
      for (const auto& e : view.interior_edges())
        if (above[e.face_a] != above[e.face_b]) length += (uv[e.wedge_a] - uv[e.wedge_b]).norm();
      const double score = std::min(shape_policy.quality(part_shape(view, uv, above)),
                                    shape_policy.quality(part_shape(view, uv, below))) -
                           0.1 * length / scale;
      if (score > best_score) {
        best_score = score;
        best = line;
        found = true;
      }
    }
  }
  if (!found) return {};
  return cut_along_line(view, uv, frame, best, min_part, retrace);
}

}  // namespace plushseg::internal
