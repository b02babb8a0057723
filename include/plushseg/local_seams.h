// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 7 of DESIGN.md: local seams (paper §3.2). Every patch is tested; one that fails is
// split in two along an isoline of its per-face area change, snapped to mesh edges and chosen
// so that both parts are connected discs of useful size; the parts are tested in turn, until
// every patch passes. Where no isoline gives such a split, a chord through the most distorted
// face (a path from boundary to boundary, which always cuts a disc into two discs) is used,
// and where even that fails, the patch is split into two connected halves grown from two far
// faces. Each split makes both parts smaller, and a single triangle flattens exactly, so the
// loop ends.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/internal/graph_search.h>
#include <plushseg/internal/parallel.h>
#include <plushseg/internal/speculation.h>
#include <plushseg/patches.h>
#include <plushseg/progress.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

namespace plushseg {

struct Local_seam_options {
  Developability_options test;
  /// An isoline split is accepted only if each part has at least this fraction of the faces.
  double min_part_fraction = 0.1;
  /// Isoline levels tried, as quantiles of the face area change (by face count).
  std::vector<double> quantiles = {0.5, 0.35, 0.65, 0.2, 0.8};
  /// An isoline cut is smoothed onto the cheapest path under W within this many face rings of
  /// it (internal::smooth_cut()); 0 keeps the zigzag of the snapped isoline.
  std::size_t smoothing_rings = 2;
  /// Patches of at least this many faces are not split by a chord that nicks off less than
  /// min_part_fraction of them while a chord ending far along the boundary would not: on large
  /// patches such chords take slivers off one after another, each followed by another test of
  /// nearly the whole patch (local seams grew as n³ beyond 20k vertices). Smaller patches keep
  /// the nearest chord. Measured on the seven bundled toys, pieces after removal in total:
  /// 529 with 100, 499 with 300, 498–500 with 600 to 2000; local seams on Triceratops take
  /// 0.20 s with 300 and 0.29 s with 2000.
  std::size_t even_chord_faces = 300;
  /// Worker threads testing and splitting patches ahead of their turn (0: all available).
  /// Results do not depend on it.
  std::size_t threads = 0;
};

/// A patch that passed, with its flattening: uv per wedge, and per face the wedges of its
/// corners (corner k is the target of the face's k-th halfedge from mesh.halfedge(f)).
struct Flattened_patch {
  std::vector<Face_index> faces;
  std::vector<std::array<int, 3>> corner_wedges;
  std::vector<Vertex_index> wedge_vertices;
  std::vector<Eigen::Vector2d> uv;
  double delta = 0;
  double area = 0;  ///< 3D area
  std::size_t flipped_faces = 0;
  const char* tester = "";
};

struct Local_seam_result {
  std::vector<Flattened_patch> patches;
  std::size_t tests = 0;
  std::size_t isoline_splits = 0;
  std::size_t chord_splits = 0;
  std::size_t halving_splits = 0;
  std::size_t local_seam_edges = 0;  ///< edges added by splits
  std::size_t disc_cut_edges = 0;    ///< edges added to make parts discs
  std::size_t rejected_by_bound = 0;
};

namespace internal {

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

}  // namespace internal

/// Splits a failing disc patch in two (see the file comment). Returns the cut edges (not yet
/// marked) and which kind of split was used ("isoline", "chord", "halves").
template <class EdgeWeightMap>
std::pair<std::vector<Edge_index>, const char*> split_patch(const Patch_view& view,
                                                           const Developability_result& test,
                                                           EdgeWeightMap weights,
                                                           const Local_seam_options& options) {
  const int nf = static_cast<int>(view.number_of_faces());
  auto is_disc_part = [&](const std::vector<int>& part_faces, const std::vector<Edge_index>& cut) {
    // Whether `part_faces` is a disc once `cut` is cut: count on the view, without editing.
    std::vector<std::size_t> cut_sorted;
    for (Edge_index e : cut) cut_sorted.push_back(e);
    std::sort(cut_sorted.begin(), cut_sorted.end());
    auto is_cut = [&](Edge_index e) {
      return std::binary_search(cut_sorted.begin(), cut_sorted.end(), static_cast<std::size_t>(e));
    };
    // Wedges of the part: union corners across interior edges kept inside the part.
    internal::Union_find corners(3 * part_faces.size());
    std::vector<int> index_of(nf, -1);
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
    // The caller checks that the part is connected; a connected orientable surface with
    // χ = 1 is a disc (χ = 2 − 2g − b with b ≥ 1).
    return chi == 1;
  };

  // 1. Isolines of the area change.
  const std::vector<double>& d = test.face_area_change;
  if (static_cast<int>(d.size()) == nf && nf >= 2) {
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const int min_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
    double best_cost = std::numeric_limits<double>::infinity();
    std::vector<Edge_index> best_cut;
    for (double q : options.quantiles) {
      const double level = sorted[std::clamp(static_cast<int>(q * nf), 0, nf - 1)];
      std::vector<char> above(nf, 0);
      for (int f = 0; f < nf; ++f) above[f] = d[f] >= level;
      for (int flip = 0; flip < 2; ++flip) {
        // The largest component of one side against everything else.
        std::vector<char> side(nf, 0);
        for (int f = 0; f < nf; ++f) side[f] = flip ? !above[f] : above[f];
        const auto parts = internal::components_within(view, side);
        if (parts.empty()) continue;
        const auto& largest = *std::max_element(
            parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
        std::vector<char> chosen(nf, 0);
        for (int f : largest) chosen[f] = 1;
        std::vector<char> rest(nf, 0);
        std::vector<int> rest_faces;
        for (int f = 0; f < nf; ++f)
          if (!chosen[f]) {
            rest[f] = 1;
            rest_faces.push_back(f);
          }
        if (static_cast<int>(largest.size()) < min_part || static_cast<int>(rest_faces.size()) < min_part)
          continue;
        if (internal::components_within(view, rest).size() != 1) continue;
        const std::vector<Edge_index> cut = internal::cut_between(view, chosen);
        if (!is_disc_part(largest, cut) || !is_disc_part(rest_faces, cut)) continue;
        double cost = 0;
        for (Edge_index e : cut) cost += get(weights, e);
        if (cost < best_cost) {
          best_cost = cost;
          best_cut = cut;
        }
      }
      if (!best_cut.empty()) {
        // Smoothed, if both parts are still connected discs of useful size.
        if (options.smoothing_rings > 0) {
          const std::vector<Edge_index> smooth = internal::smooth_cut(view, best_cut, weights, options.smoothing_rings);
          std::vector<char> is_cut(view.mesh().number_of_edges(), 0);
          for (Edge_index e : smooth) is_cut[e] = 1;
          // The parts: faces joined across interior edges not cut.
          std::vector<int> part(nf, -1);
          int parts = 0;
          std::vector<std::vector<int>> adjacent(nf);
          for (const auto& e : view.interior_edges())
            if (!is_cut[e.edge]) {
              adjacent[e.face_a].push_back(e.face_b);
              adjacent[e.face_b].push_back(e.face_a);
            }
          std::vector<std::vector<int>> members;
          for (int f0 = 0; f0 < nf; ++f0) {
            if (part[f0] >= 0) continue;
            members.emplace_back();
            std::vector<int> stack{f0};
            part[f0] = parts;
            while (!stack.empty()) {
              const int f = stack.back();
              stack.pop_back();
              members.back().push_back(f);
              for (int g : adjacent[f])
                if (part[g] < 0) {
                  part[g] = parts;
                  stack.push_back(g);
                }
            }
            ++parts;
          }
          const int min_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
          if (parts == 2 && static_cast<int>(members[0].size()) >= min_part &&
              static_cast<int>(members[1].size()) >= min_part && is_disc_part(members[0], smooth) &&
              is_disc_part(members[1], smooth))
            return {smooth, "isoline"};
        }
        return {best_cut, "isoline"};
      }
    }
  }

  // 2. A chord through the most distorted face: two disjoint paths from one of its interior
  //    wedges to the boundary. On a patch of even_chord_faces or more, a chord that nicks only
  //    a few faces off (less than min_part_fraction) is tried again with its second path
  //    ending far along the boundary from the first (a quarter of the loop's length either
  //    way).
  if (nf >= 2) {
    std::vector<char> on_boundary(view.number_of_wedges(), 0);
    std::vector<int> loop_of(view.number_of_wedges(), -1);
    std::vector<double> position(view.number_of_wedges(), 0.0);  // arc length along the loop
    std::vector<double> loop_length;
    for (const auto& loop : view.boundary_loops()) {
      double length = 0;
      for (Halfedge_index h : loop) {
        const int w = view.wedge_at_source(h);
        if (!on_boundary[w]) {
          on_boundary[w] = 1;
          loop_of[w] = static_cast<int>(loop_length.size());
          position[w] = length;
        }
        const Surface_mesh& m = view.mesh();
        length += std::sqrt(CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h))));
      }
      loop_length.push_back(length);
    }
    auto far_along = [&](int from, int w) {
      if (loop_of[w] != loop_of[from]) return true;
      const double l = loop_length[loop_of[w]], gap = std::abs(position[w] - position[from]);
      return std::min(gap, l - gap) >= 0.25 * l;
    };
    const internal::Adjacency graph = internal::wedge_graph(view, weights);
    // Start from the most distorted faces; without a flattening (the bound rejected the
    // patch), from the faces farthest from the boundary, which split it most evenly.
    std::vector<double> priority(nf, 0.0);
    if (static_cast<int>(d.size()) == nf) {
      for (int f = 0; f < nf; ++f) priority[f] = std::abs(d[f]);
    } else {
      std::vector<int> sources;
      for (int w = 0; w < static_cast<int>(on_boundary.size()); ++w)
        if (on_boundary[w]) sources.push_back(w);
      const internal::Search_tree depth = internal::shortest_paths(graph, sources);
      for (int f = 0; f < nf; ++f)
        for (int w : view.wedges(f))
          if (depth.reached(w)) priority[f] += depth.distance[w];
    }
    std::vector<int> order(nf);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return priority[a] > priority[b]; });
    // The smaller part's face count once `cut` is cut (0 if the patch stays in one piece).
    auto smaller_part = [&](const std::vector<Edge_index>& cut) {
      std::vector<char> is_cut(view.mesh().number_of_edges(), 0);
      for (Edge_index e : cut) is_cut[e] = 1;
      internal::Union_find parts(static_cast<std::size_t>(nf));
      for (const auto& e : view.interior_edges())
        if (!is_cut[e.edge]) parts.unite(static_cast<std::size_t>(e.face_a), static_cast<std::size_t>(e.face_b));
      std::vector<int> size(nf, 0);
      for (int f = 0; f < nf; ++f) ++size[parts.find(static_cast<std::size_t>(f))];
      const int first = size[parts.find(0)];
      return first == nf ? 0 : std::min(first, nf - first);
    };
    const int wanted_part = std::max(1, static_cast<int>(options.min_part_fraction * nf));
    std::vector<Edge_index> best_chord;
    int best_part = 0;
    for (int attempt = 0; attempt < std::min(nf, 8); ++attempt) {
      int start = -1;
      for (int k = 0; k < 3 && start < 0; ++k)
        if (!on_boundary[view.wedges(order[attempt])[k]]) start = view.wedges(order[attempt])[k];
      if (start < 0) continue;
      // The nearest boundary wedge that `target` accepts, through interior wedges not forbidden.
      auto to_boundary = [&](const std::vector<char>& forbidden, std::vector<int>& wedges, auto target) {
        int end = -1;
        const internal::Search_tree t = internal::shortest_paths(
            graph, {start}, [&](int v) { return !on_boundary[v]; },
            [&](int v) {
              if (on_boundary[v] && !forbidden[v] && target(v)) end = v;
              return end >= 0;
            },
            [&](const internal::Arc& arc) { return !forbidden[arc.to]; });
        if (end < 0) return std::vector<int>();
        for (int v = end; v != start; v = t.parent_node[v]) wedges.push_back(v);
        return internal::tree_path(t, end);
      };
      std::vector<char> forbidden(view.number_of_wedges(), 0);
      std::vector<int> first_wedges, second_wedges;
      const std::vector<int> path1 = to_boundary(forbidden, first_wedges, [](int) { return true; });
      if (path1.empty()) continue;
      const int first_end = first_wedges.front();
      for (int w : first_wedges) forbidden[w] = 1;  // the second path leaves `start` elsewhere
      // The nearest way back to the boundary first; if that only nicks a few faces off, one
      // that ends far along the boundary from the first.
      const int tries = nf >= static_cast<int>(options.even_chord_faces) ? 2 : 1;
      for (int far = 0; far < tries; ++far) {
        second_wedges.clear();
        const std::vector<int> path2 =
            far ? to_boundary(forbidden, second_wedges, [&](int w) { return far_along(first_end, w); })
                : to_boundary(forbidden, second_wedges, [](int) { return true; });
        if (path2.empty()) continue;
        std::vector<Edge_index> cut;
        internal::add_interior_arcs(path1, cut);
        internal::add_interior_arcs(path2, cut);
        if (cut.empty()) continue;
        const int part = smaller_part(cut);
        if (part >= wanted_part || tries == 1) return {cut, "chord"};
        if (part > best_part) {
          best_part = part;
          best_chord = std::move(cut);
        }
      }
    }
    if (!best_chord.empty()) return {best_chord, "chord"};
    // A patch whose wedges all lie on its boundary: one interior edge is a chord.
    if (!view.interior_edges().empty()) {
      const auto& e = view.interior_edges()[view.interior_edges().size() / 2];
      if (on_boundary[e.wedge_a] && on_boundary[e.wedge_b]) return {{e.edge}, "chord"};
    }
  }

  // 3. Two connected halves grown at once from two far-apart faces.
  std::vector<std::vector<int>> adjacent(nf);
  for (const auto& e : view.interior_edges()) {
    adjacent[e.face_a].push_back(e.face_b);
    adjacent[e.face_b].push_back(e.face_a);
  }
  auto bfs_far = [&](int from) {
    std::vector<int> dist(nf, -1);
    std::deque<int> queue{from};
    dist[from] = 0;
    int last = from;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      last = f;
      for (int n : adjacent[f])
        if (dist[n] < 0) {
          dist[n] = dist[f] + 1;
          queue.push_back(n);
        }
    }
    return last;
  };
  const int a = bfs_far(0), b = bfs_far(a);
  std::vector<int> owner(nf, -1);
  std::deque<int> queue{a, b};
  owner[a] = 0;
  owner[b] = a == b ? 0 : 1;
  while (!queue.empty()) {
    const int f = queue.front();
    queue.pop_front();
    for (int n : adjacent[f])
      if (owner[n] < 0) {
        owner[n] = owner[f];
        queue.push_back(n);
      }
  }
  std::vector<char> side(nf, 0);
  for (int f = 0; f < nf; ++f) side[f] = owner[f] == 1;
  return {internal::cut_between(view, side), "halves"};
}

/// A passing test's layout as a piece: `faces` are the view's, in its order; `area`, when the
/// caller knows it, is the 3D area.
inline Flattened_patch make_flattened_patch(const Patch_view& view, std::vector<Face_index> faces,
                                            Developability_result&& test, double area = -1) {
  Flattened_patch out;
  out.faces = std::move(faces);
  for (std::size_t f = 0; f < view.number_of_faces(); ++f) out.corner_wedges.push_back(view.wedges(f));
  for (std::size_t w = 0; w < view.number_of_wedges(); ++w) out.wedge_vertices.push_back(view.vertex(w));
  out.uv = std::move(test.uv);
  out.delta = test.delta;
  out.flipped_faces = test.flipped_faces;
  out.tester = test.tester;
  out.area = area >= 0 ? area : Patch_geometry(view).total_area;
  return out;
}

/// The loop of generate_local_seams() on the given face sets (each a union of components of
/// the mesh cut along `seams`): each is made a disc, tested, and split until its parts pass.
/// Adds the passing pieces, and the counts, to `result`. `total_faces` scales the progress.
///
/// The patches are decided one after the other from a queue, but tested and split ahead of
/// their turn on the other threads (internal::Speculation): a test depends on the seams at
/// the patch's vertices (where its boundary has junctions), so a result computed ahead is used
/// only if no cut applied since touched one of those vertices, and is computed again
/// otherwise. The seams are therefore those of the one-at-a-time loop, whatever the number of
/// threads.
template <class Tester, class EdgeWeightMap>
void develop_patches(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                     EdgeWeightMap weights, const Tester& tester, const Local_seam_options& options,
                     std::deque<std::vector<Face_index>> queue, Local_seam_result& result,
                     const Progress_callback& progress = {}, double total_faces = 0) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  struct Outcome {
    bool computed = false, passes = false, rejected_by_bound = false;
    Flattened_patch piece;           // when it passes
    std::vector<Edge_index> cut;     // when it fails: the split
    const char* kind = "";
    std::exception_ptr error;
  };
  // Tests run on other threads read the seams from these copies, which this thread updates
  // as it cuts; a test that raced a cut touched a vertex it read, and is discarded.
  internal::Shared_flags<Edge_index> shared_seams(mesh.edges(), mesh.number_of_edges(), seams);
  internal::Shared_flags<Vertex_index> shared_seam_vertices(mesh.vertices(), mesh.number_of_vertices(), seam_vertices);
  auto copy_seam = [&](Edge_index e) {
    shared_seams.set(e, seams[e]);
    for (int k = 0; k < 2; ++k) shared_seam_vertices.set(mesh.vertex(e, k), seam_vertices[mesh.vertex(e, k)]);
  };
  // Tests, and splits if it fails, a patch that is a disc; leaves `o` not computed otherwise.
  auto compute = [&](const std::vector<Face_index>& faces, Outcome& o) {
    o = Outcome();
    try {
      const Patch_view view(mesh, shared_seams.map(), shared_seam_vertices.map(), faces);
      if (!view.is_disc()) return;
      o.computed = true;
      Developability_result test = tester(view, options.test);
      o.rejected_by_bound = test.rejected_by_bound;
      o.passes = test.passes;
      if (test.passes) {
        o.piece = make_flattened_patch(view, faces, std::move(test));
      } else if (faces.size() < 2) {
        throw Solver_error("a single triangle failed the developability test (" + test.message + ")");
      } else {
        std::tie(o.cut, o.kind) = split_patch(view, test, weights, options);
      }
    } catch (...) {
      o.computed = true;
      o.error = std::current_exception();
    }
  };
  using Job = internal::Speculative_job<Outcome>;
  struct Ahead {
    std::shared_ptr<Job> job;
    std::size_t stamp = 0;  // the clock when it was launched
  };
  std::vector<std::size_t> touched_at(mesh.number_of_vertices(), 0);
  std::size_t clock = 0;
  auto touch = [&](Edge_index e) {
    touched_at[mesh.vertex(e, 0)] = touched_at[mesh.vertex(e, 1)] = clock;
  };
  auto still_valid = [&](const Ahead& a, const std::vector<Face_index>& faces) {
    if (!a.job) return false;
    for (Face_index f : faces)
      for (Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f)))
        if (touched_at[v] > a.stamp) return false;
    return true;
  };
  internal::run_with_threads(options.threads, [&] {
    internal::Speculation speculation(options.threads != 1);
    // Patches tested ahead, eight per thread (Triceratops, local seams on two threads: 136 ms
    // with two, 110 with eight, 112 with sixteen; one thread 155 ms): most patches ahead are
    // siblings of the one being cut, so some window is needed to find work the cut leaves valid.
    const std::size_t window = speculation.parallel()
                                   ? 8 * (options.threads == 0 ? internal::worker_count() : options.threads)
                                   : 1;
    std::deque<Ahead> ahead(queue.size());  // ahead[i] belongs to queue[i]
    auto launch = [&](std::size_t i) {
      if (ahead[i].job) ahead[i].job->cancel();
      auto faces = std::make_shared<const std::vector<Face_index>>(queue[i]);  // the job's own copy
      ahead[i].job = std::make_shared<Job>([&compute, faces](Outcome& o) { compute(*faces, o); });
      ahead[i].stamp = clock;
      speculation.launch(ahead[i].job);
    };
    auto help = [&] {
      for (std::size_t i = 1; i < ahead.size() && i < window; ++i)
        if (ahead[i].job && ahead[i].job->try_run()) return true;
      return false;
    };
    double done_faces = 0;
    while (!queue.empty()) {
      for (std::size_t i = 0; i < queue.size() && i < window; ++i)
        if (!still_valid(ahead[i], queue[i])) launch(i);
      std::vector<Face_index> faces = std::move(queue.front());
      Ahead front = std::move(ahead.front());
      queue.pop_front();
      ahead.pop_front();
      internal::Speculation::finish(*front.job, help);
      Outcome o = std::move(front.job->result());
      if (!o.computed) {  // not a disc: cut it to one first, then test
        ++clock;
        const std::size_t before = result.disc_cut_edges;
        result.disc_cut_edges += cut_to_disc(mesh, seams, seam_vertices, weights, faces);
        if (result.disc_cut_edges != before)
          for (Face_index f : faces)
            for (Halfedge_index h : mesh.halfedges_around_face(mesh.halfedge(f)))
              if (seams[mesh.edge(h)]) {
                copy_seam(mesh.edge(h));
                touch(mesh.edge(h));
              }
        compute(faces, o);
      }
      if (o.error) std::rethrow_exception(o.error);
      ++result.tests;
      if (o.rejected_by_bound) ++result.rejected_by_bound;
      if (o.passes) {
        result.patches.push_back(std::move(o.piece));
        done_faces += static_cast<double>(faces.size());
        if (total_faces > 0) internal::report_progress(progress, "local seams", done_faces / total_faces);
        continue;
      }
      const std::string kind = o.kind;
      if (kind == "isoline") ++result.isoline_splits;
      else if (kind == "chord") ++result.chord_splits;
      else ++result.halving_splits;
      ++clock;
      for (Edge_index e : o.cut) {
        if (!seams[e]) ++result.local_seam_edges;
        set_seam(mesh, seams, seam_vertices, e, true);
        copy_seam(e);
        touch(e);
      }
      // The parts: components of the patch across what is not a seam now; they are tested,
      // and made discs, in turn.
      const Patch_view cut_view(mesh, seams, seam_vertices, faces);
      const auto parts = internal::components_within(cut_view, std::vector<char>(faces.size(), 1));
      if (parts.size() < 2)
        throw Solver_error("splitting a patch of " + std::to_string(faces.size()) + " faces left it in one piece");
      for (const auto& part : parts) {
        std::vector<Face_index> part_faces;
        for (int f : part) part_faces.push_back(faces[f]);
        std::sort(part_faces.begin(), part_faces.end());
        queue.push_back(std::move(part_faces));
        ahead.emplace_back();
      }
    }
  });
}

/// Puts pieces in a canonical order: faces ascending within a piece, pieces by their lowest
/// face, whatever order the splits came in.
inline void sort_pieces(std::vector<Flattened_patch>& pieces) {
  for (Flattened_patch& p : pieces) {
    std::vector<std::size_t> order(p.faces.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.faces[a] < p.faces[b]; });
    std::vector<Face_index> faces;
    std::vector<std::array<int, 3>> corners;
    for (std::size_t i : order) {
      faces.push_back(p.faces[i]);
      corners.push_back(p.corner_wedges[i]);
    }
    p.faces = std::move(faces);
    p.corner_wedges = std::move(corners);
  }
  std::sort(pieces.begin(), pieces.end(),
            [](const Flattened_patch& a, const Flattened_patch& b) { return a.faces.front() < b.faces.front(); });
}

/// Tests every patch of the seam set and splits the failing ones until all pass (see the file
/// comment). `seams` and `seam_vertices` gain the local seams and disc cuts.
/// \throw Topology_error if a patch cannot be made a disc.
template <class Tester, class EdgeWeightMap>
Local_seam_result generate_local_seams(const Surface_mesh& mesh, Seam_edge_map seams,
                                       Seam_vertex_map seam_vertices, EdgeWeightMap weights,
                                       const Tester& tester, const Local_seam_options& options = {},
                                       const Progress_callback& progress = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  Local_seam_result result;
  update_seam_vertices(mesh, seams, seam_vertices);
  std::vector<std::size_t> patch_of(mesh.number_of_faces());
  const std::size_t count = label_patches(mesh, seams, CGAL::make_property_map(patch_of));
  std::deque<std::vector<Face_index>> queue;
  for (auto& faces : faces_by_patch(mesh, CGAL::make_property_map(patch_of), count))
    queue.push_back(std::move(faces));
  develop_patches(mesh, seams, seam_vertices, weights, tester, options, std::move(queue), result,
                  progress, static_cast<double>(mesh.number_of_faces()));
  sort_pieces(result.patches);
  internal::report_progress(progress, "local seams", 1.0);
  return result;
}

}  // namespace plushseg
