// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 1 of DESIGN.md: the conformal factor (Ben-Chen & Gotsman, "On the optimality of
// spectral compression of mesh data", 2008, and "Characterizing shape using conformal
// factors", 2008) and its extrema, the sources of the candidate seams (paper §3.1).
//
// The conformal factor φ is the log-scale that a conformal map needs to spread the mesh's
// total Gaussian curvature uniformly over its area. It solves, on each connected component,
//     L φ = K_target − K,    K_target,i = A_i · (Σ_c K) / (Σ_c A),
// with L the cotangent Laplacian, K the angle defects and A the mixed vertex areas. φ is large
// in magnitude at protrusions (ears, limbs, horns) and smooth elsewhere.
#pragma once

#include <plushseg/errors.h>
#include <plushseg/internal/cotangent_laplacian.h>
#include <plushseg/internal/mesh_checks.h>
#include <plushseg/internal/union_find.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace plushseg {

/// Solves the conformal-factor system once per mesh: assembles and factorises the cotangent
/// Laplacian (with a vanishing mass shift that removes the constant null space without moving
/// the solution) on construction, then answers solve() for any curvature target.
template <class TriangleMesh>
class Conformal_factor_solver {
 public:
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;

  /// \throw Topology_error if `mesh` is not a triangle mesh; Solver_error if the factorisation
  ///        fails (a mesh whose cotangent weights are not finite).
  explicit Conformal_factor_solver(const TriangleMesh& mesh)
      : mesh_(mesh),
        vim_(CGAL::get_initialized_vertex_index_map(mesh)),
        geometry_(internal::compute_cotangent_geometry(mesh, get(CGAL::vertex_point, mesh), vim_,
                                                       CGAL::get_initialized_edge_index_map(mesh))) {
    internal::require_triangle_mesh(mesh, "Conformal_factor_solver");
    const std::size_t nv = geometry_.mixed_area.size();
    // Component of each vertex, for the per-component curvature budget.
    internal::Union_find sets(nv);
    for (std::size_t e = 0; e < geometry_.edge_source.size(); ++e)
      sets.unite(geometry_.edge_source[e], geometry_.edge_target[e]);
    std::vector<std::size_t> id(nv, static_cast<std::size_t>(-1));
    component_.assign(nv, 0);
    for (std::size_t i = 0; i < nv; ++i) {
      const std::size_t r = sets.find(i);
      if (id[r] == static_cast<std::size_t>(-1)) id[r] = components_++;
      component_[i] = id[r];
    }
    // The shift is tiny next to the cotangent weights (which are scale-free) and scale-free
    // itself once divided by the total area.
    const double shift = 1e-9 / std::max(geometry_.total_area, 1e-300);
    Eigen::SparseMatrix<double> laplacian = internal::cotangent_laplacian(geometry_, shift);
    solver_.compute(laplacian);
    if (solver_.info() != Eigen::Success) {
      // On slivers (cotangent weights of 1e3 and more next to areas of 1e-5: found by fuzzing)
      // the shift drowns in round-off and a pivot comes out zero. Then the null space is
      // removed exactly instead: φ is fixed to 0 at the first vertex of each component (the
      // right-hand side sums to zero on each component, so the others solve as before).
      pinned_.assign(nv, 0);
      std::vector<char> seen(components_, 0);
      for (std::size_t i = 0; i < nv; ++i)
        if (!seen[component_[i]]) seen[component_[i]] = pinned_[i] = 1;
      laplacian = internal::cotangent_laplacian(geometry_);
      laplacian.prune([this](Eigen::Index i, Eigen::Index j, double) {
        return i == j || (!pinned_[static_cast<std::size_t>(i)] && !pinned_[static_cast<std::size_t>(j)]);
      });
      for (std::size_t i = 0; i < nv; ++i)
        if (pinned_[i]) laplacian.coeffRef(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 1.0;
      solver_.compute(laplacian);
    }
    if (solver_.info() != Eigen::Success)
      throw Solver_error("conformal factor: the cotangent Laplacian could not be factorised");
  }

  /// φ for the given per-vertex angle defects K (indexed by vertex index). The result has
  /// area-weighted mean zero on every component.
  std::vector<double> solve(const std::vector<double>& angle_defect) const {
    const std::size_t nv = geometry_.mixed_area.size();
    std::vector<double> budget(components_, 0.0), area(components_, 0.0);
    for (std::size_t i = 0; i < nv; ++i) {
      budget[component_[i]] += angle_defect[i];
      area[component_[i]] += geometry_.mixed_area[i];
    }
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(nv));
    for (std::size_t i = 0; i < nv; ++i) {
      const std::size_t c = component_[i];
      const double target = area[c] > 0 ? geometry_.mixed_area[i] * budget[c] / area[c] : 0.0;
      rhs[static_cast<Eigen::Index>(i)] = pinned_.empty() || !pinned_[i] ? target - angle_defect[i] : 0.0;
    }
    const Eigen::VectorXd phi = solver_.solve(rhs);
    if (solver_.info() != Eigen::Success || !phi.allFinite())
      throw Solver_error("conformal factor: the solve failed");
    // Remove the (tiny) constant the shift leaves, per component.
    std::vector<double> mean(components_, 0.0);
    for (std::size_t i = 0; i < nv; ++i)
      mean[component_[i]] += geometry_.mixed_area[i] * phi[static_cast<Eigen::Index>(i)];
    std::vector<double> out(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const std::size_t c = component_[i];
      out[i] = phi[static_cast<Eigen::Index>(i)] - (area[c] > 0 ? mean[c] / area[c] : 0.0);
    }
    return out;
  }

  /// φ of the mesh itself, written into `phi` (a writable vertex map of double).
  template <class VertexScalarMap>
  void compute(VertexScalarMap phi) const {
    std::vector<double> defect(geometry_.mixed_area.size(), 0.0);
    for (auto v : vertices(mesh_)) {
      const std::size_t i = get(vim_, v);
      defect[i] = (geometry_.on_border[i] ? M_PI : 2 * M_PI) - geometry_.angle_sum[i];
    }
    const std::vector<double> values = solve(defect);
    for (auto v : vertices(mesh_)) put(phi, v, values[get(vim_, v)]);
  }

  std::size_t number_of_components() const { return components_; }

 private:
  const TriangleMesh& mesh_;
  typename CGAL::GetInitializedVertexIndexMap<TriangleMesh>::const_type vim_;
  internal::Cotangent_geometry geometry_;
  std::vector<std::size_t> component_;
  std::size_t components_ = 0;
  std::vector<char> pinned_;  // empty unless the shifted Laplacian could not be factorised
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

/// One call: φ of every vertex into `phi`.
/// \throw Topology_error if `mesh` is not a triangle mesh; Solver_error if the solve fails.
template <class TriangleMesh, class VertexScalarMap>
void compute_conformal_factor(const TriangleMesh& mesh, VertexScalarMap phi) {
  Conformal_factor_solver<TriangleMesh>(mesh).compute(phi);
}

struct Extrema_options {
  /// At most this many extrema; 0 means ⌊√|V|⌋ (the paper's bound).
  std::size_t max_count = 0;
  /// Neighbourhood in which a vertex must be the strict maximum or minimum (the paper: 2).
  std::size_t ring = 2;
  /// A vertex is an extremum only if it exceeds (or falls below) every neighbour by this much.
  /// φ is a dimensionless log-scale; the default ignores rounding noise on a sphere, where φ
  /// is constant.
  double tolerance = 1e-6;
};

/// The local maxima and minima of `phi` over `ring`-ring neighbourhoods, largest |φ| first
/// (ties by vertex index), at most `max_count` of them.
template <class TriangleMesh, class VertexScalarMap>
std::vector<typename boost::graph_traits<TriangleMesh>::vertex_descriptor> find_conformal_extrema(
    const TriangleMesh& mesh, VertexScalarMap phi, const Extrema_options& options = {}) {
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  internal::require_indexable(mesh, "find_conformal_extrema");
  const auto vim = CGAL::get_initialized_vertex_index_map(mesh);
  const std::size_t nv = num_vertices(mesh);
  std::vector<vertex_descriptor> vertex_of(nv);
  for (auto v : vertices(mesh)) vertex_of[get(vim, v)] = v;
  std::vector<std::size_t> mark(nv, static_cast<std::size_t>(-1));
  std::vector<std::size_t> frontier, next_frontier;
  std::vector<vertex_descriptor> found;
  for (auto v : vertices(mesh)) {
    const std::size_t i = get(vim, v);
    const double value = get(phi, v);
    bool is_max = true, is_min = true, has_neighbour = false;
    mark[i] = i;
    frontier.assign(1, i);
    for (std::size_t r = 0; r < options.ring && (is_max || is_min); ++r) {
      next_frontier.clear();
      for (std::size_t a : frontier) {
        if (halfedge(vertex_of[a], mesh) == boost::graph_traits<TriangleMesh>::null_halfedge())
          continue;
        for (auto w : CGAL::vertices_around_target(halfedge(vertex_of[a], mesh), mesh)) {
          const std::size_t j = get(vim, w);
          if (mark[j] == i) continue;
          mark[j] = i;
          next_frontier.push_back(j);
          has_neighbour = true;
          const double other = get(phi, w);
          if (!(value > other + options.tolerance)) is_max = false;
          if (!(value < other - options.tolerance)) is_min = false;
        }
      }
      frontier.swap(next_frontier);
    }
    if ((is_max || is_min) && has_neighbour) found.push_back(v);
  }
  std::sort(found.begin(), found.end(), [&](vertex_descriptor a, vertex_descriptor b) {
    const double fa = std::abs(get(phi, a)), fb = std::abs(get(phi, b));
    if (fa != fb) return fa > fb;
    return get(vim, a) < get(vim, b);
  });
  const std::size_t limit =
      options.max_count > 0 ? options.max_count
                            : static_cast<std::size_t>(std::floor(std::sqrt(static_cast<double>(nv))));
  if (found.size() > limit) found.resize(limit);
  return found;
}

}  // namespace plushseg
