// SPDX-License-Identifier: GPL-3.0-or-later
//
// Flattening a patch into the plane at true scale (stages 6 and 10 of DESIGN.md). Two models:
//
// - LPFB, the length-preserved free boundary of C.C.L. Wang ("Computing length-preserved free
//   boundary for quasi-developable mesh segmentation", IEEE TVCG 14(1), 2008, the paper's
//   [9]): the boundary's interior angles are optimised so that the boundary closes with every
//   boundary edge at its 3D length, then the interior follows with the boundary fixed
//   (harmonic, then as-rigid-as-possible). Both sides of a seam keep their length, which is
//   what sewing needs.
// - ARAP with a free boundary (Liu, Zhang, Xu, Gotsman & Gortler 2008), started from LSCM
//   (Lévy et al. 2002): local rotations and one global solve per iteration, with the matrix
//   factorised once.
//
// Coordinates are per wedge of the Patch_view, in the mesh's units (no rescaling afterwards).
#pragma once

#include <plushseg/errors.h>
#include <plushseg/patch_view.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace plushseg {

using Point_2 = Kernel::Point_2;

/// The intrinsic geometry of a patch: per face, its corners laid out isometrically in a local
/// 2D frame, its 3D area and the cotangents of its angles; per wedge, the 3D angle sum.
struct Patch_geometry {
  std::vector<std::array<Eigen::Vector2d, 3>> local;  ///< per face: corners in a local 2D frame
  std::vector<double> area;                            ///< per face: 3D area
  std::vector<std::array<double, 3>> cotangent;        ///< per face: cot of the angle at corner k
  std::vector<double> angle_sum;                       ///< per wedge: sum of its corner angles
  double total_area = 0;

  explicit Patch_geometry(const Patch_view& patch) {
    const std::size_t nf = patch.number_of_faces();
    local.resize(nf);
    area.resize(nf);
    cotangent.resize(nf);
    angle_sum.assign(patch.number_of_wedges(), 0.0);
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& w = patch.wedges(f);
      const Point_3 &p0 = patch.point(w[0]), &p1 = patch.point(w[1]), &p2 = patch.point(w[2]);
      const Vector_3 e1 = p1 - p0, e2 = p2 - p0;
      const double l1 = std::sqrt(e1.squared_length());
      const double cross = std::sqrt(CGAL::cross_product(e1, e2).squared_length());
      local[f][0] = Eigen::Vector2d(0, 0);
      local[f][1] = Eigen::Vector2d(l1, 0);
      local[f][2] = l1 > 0 ? Eigen::Vector2d((e1 * e2) / l1, cross / l1) : Eigen::Vector2d(0, 0);
      area[f] = cross / 2;
      total_area += area[f];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d a = local[f][(k + 1) % 3] - local[f][k];
        const Eigen::Vector2d b = local[f][(k + 2) % 3] - local[f][k];
        const double dot = a.dot(b), det = a.x() * b.y() - a.y() * b.x();
        cotangent[f][k] = det > 0 ? dot / det : 0.0;
        angle_sum[w[k]] += std::atan2(std::abs(det), dot);
      }
    }
  }
};

/// A flattening: 2D coordinates per wedge.
struct Flattening {
  std::vector<Eigen::Vector2d> uv;
  bool ok = false;      ///< every coordinate finite and the solve succeeded
  std::string message;  ///< why not, when !ok
};

namespace internal {

// A sparse Cholesky factorisation that orders the unknowns by AMD only when the system is
// large enough for the ordering to pay for itself (on a few hundred wedges numbered patch by
// patch, the natural order fills in little and AMD costs more than the factorisation).
class Spd_solver {
 public:
  /// Orders and factorises `a`.
  bool compute(const Eigen::SparseMatrix<double>& a) {
    small_ = a.rows() < 400;
    if (small_) natural_.analyzePattern(a);
    else amd_.analyzePattern(a);
    return refactorize(a);
  }
  /// Factorises `a` in the order found for the matrix last given to compute(), which `a` must
  /// have the pattern of: re-weighting changes the values only, and the ordering would come
  /// out the same.
  bool refactorize(const Eigen::SparseMatrix<double>& a) {
    if (small_) {
      natural_.factorize(a);
      return natural_.info() == Eigen::Success;
    }
    amd_.factorize(a);
    return amd_.info() == Eigen::Success;
  }
  template <class Rhs>
  Eigen::MatrixXd solve(const Rhs& b) const {
    return small_ ? Eigen::MatrixXd(natural_.solve(b)) : Eigen::MatrixXd(amd_.solve(b));
  }

 private:
  bool small_ = true;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> natural_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> amd_;
};

// The wedge Laplacian with cotangent weights: L_aa = Σ w_ab, L_ab = −w_ab, w_ab = Σ cot / 2.
inline std::vector<Eigen::Triplet<double>> patch_laplacian_entries(const Patch_view& patch,
                                                                   const Patch_geometry& g) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(patch.number_of_faces() * 12);
  for (std::size_t f = 0; f < patch.number_of_faces(); ++f) {
    const auto& w = patch.wedges(f);
    for (int k = 0; k < 3; ++k) {
      const int a = w[(k + 1) % 3], b = w[(k + 2) % 3];
      const double c = g.cotangent[f][k] / 2;
      t.emplace_back(a, a, c);
      t.emplace_back(b, b, c);
      t.emplace_back(a, b, -c);
      t.emplace_back(b, a, -c);
    }
  }
  return t;
}

// The rotation closest to a 2×2 matrix (polar decomposition), never a reflection.
inline Eigen::Matrix2d closest_rotation(const Eigen::Matrix2d& s) {
  const double a = s(0, 0) + s(1, 1), b = s(1, 0) - s(0, 1);
  // std::hypot's guard against overflow took a twentieth of a whole run; it is kept for the
  // squares that would overflow or underflow.
  const double n2 = a * a + b * b;
  const double n = std::isnormal(n2) ? std::sqrt(n2) : std::hypot(a, b);
  if (!(n > 0)) return Eigen::Matrix2d::Identity();
  Eigen::Matrix2d r;
  r << a / n, -b / n, b / n, a / n;
  return r;
}

// The rotation and translation that best move points onto others (least squares over the
// pairs, no scale): x -> rotation (x - from_center) + onto_center. The identity for no pairs.
struct Rigid_motion_2 {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d from_center = Eigen::Vector2d::Zero(), onto_center = Eigen::Vector2d::Zero();
  Eigen::Vector2d operator()(const Eigen::Vector2d& x) const { return rotation * (x - from_center) + onto_center; }
};

// `pairs`: (a point, where it should go).
inline Rigid_motion_2 fit_rigid_motion(const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& pairs) {
  Rigid_motion_2 m;
  if (pairs.empty()) return m;
  for (const auto& [x, y] : pairs) {
    m.from_center += x;
    m.onto_center += y;
  }
  m.from_center /= static_cast<double>(pairs.size());
  m.onto_center /= static_cast<double>(pairs.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& [x, y] : pairs) cov += (y - m.onto_center) * (x - m.from_center).transpose();
  m.rotation = closest_rotation(cov);
  return m;
}

// One ARAP local step: the best rotation of every face, then the right-hand side.
inline void arap_right_hand_side(const Patch_view& patch, const Patch_geometry& g,
                                 const std::vector<Eigen::Vector2d>& uv, Eigen::VectorXd& bu,
                                 Eigen::VectorXd& bv) {
  const std::size_t n = patch.number_of_wedges();
  bu.setZero(static_cast<Eigen::Index>(n));
  bv.setZero(static_cast<Eigen::Index>(n));
  for (std::size_t f = 0; f < patch.number_of_faces(); ++f) {
    const auto& w = patch.wedges(f);
    Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      s += g.cotangent[f][k] * (uv[w[i]] - uv[w[j]]) * (g.local[f][i] - g.local[f][j]).transpose();
    }
    const Eigen::Matrix2d r = closest_rotation(s);
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const Eigen::Vector2d d = (g.cotangent[f][k] / 2) * (r * (g.local[f][i] - g.local[f][j]));
      bu[w[i]] += d.x();
      bv[w[i]] += d.y();
      bu[w[j]] -= d.x();
      bv[w[j]] -= d.y();
    }
  }
}

inline bool all_finite(const std::vector<Eigen::Vector2d>& uv) {
  for (const auto& p : uv)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace internal

/// Least-squares conformal map with two boundary wedges pinned at their 3D distance.
/// \pre `patch` is a disc.
inline Flattening flatten_lscm(const Patch_view& patch, const Patch_geometry& g) {
  Flattening out;
  const int n = static_cast<int>(patch.number_of_wedges());
  if (patch.boundary_loops().size() != 1) {
    out.message = "LSCM needs a disc";
    return out;
  }
  // Pins: two boundary wedges far apart (a double sweep over the boundary).
  const auto& loop = patch.boundary_loops().front();
  std::vector<int> boundary;
  for (Halfedge_index h : loop) boundary.push_back(patch.wedge_at_source(h));
  auto farthest = [&](int from) {
    int best = from;
    double d = -1;
    for (int b : boundary) {
      const double x = CGAL::squared_distance(patch.point(from), patch.point(b));
      if (x > d) {
        d = x;
        best = b;
      }
    }
    return best;
  };
  const int pin0 = farthest(boundary.front());
  const int pin1 = farthest(pin0);
  const double distance = std::sqrt(CGAL::squared_distance(patch.point(pin0), patch.point(pin1)));
  if (pin0 == pin1 || !(distance > 0)) {
    out.message = "degenerate patch";
    return out;
  }
  // Unknowns u_i (2i) and v_i (2i + 1), side by side so that the boundary's coupling of u
  // and v stays near the diagonal (u first, then v, filled the factor in across the two
  // blocks); energy ½(uᵀLu + vᵀLv) − signed area.
  const std::vector<Eigen::Triplet<double>> laplacian = internal::patch_laplacian_entries(patch, g);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * laplacian.size() + 4 * loop.size());
  for (const auto& e : laplacian) {
    t.emplace_back(2 * e.row(), 2 * e.col(), e.value());
    t.emplace_back(2 * e.row() + 1, 2 * e.col() + 1, e.value());
  }
  for (Halfedge_index h : loop) {  // area = ½ Σ (u_a v_b − u_b v_a) over boundary edges a→b
    const int a = patch.wedge_at_source(h), b = patch.wedge_at_target(h);
    t.emplace_back(2 * a, 2 * b + 1, -0.5);
    t.emplace_back(2 * b + 1, 2 * a, -0.5);
    t.emplace_back(2 * b, 2 * a + 1, 0.5);
    t.emplace_back(2 * a + 1, 2 * b, 0.5);
  }
  Eigen::SparseMatrix<double> H(2 * n, 2 * n);
  H.setFromTriplets(t.begin(), t.end());
  // Eliminate the pinned unknowns.
  std::vector<int> free_index(2 * n, -1);
  std::vector<double> fixed(2 * n, 0.0);
  const int pinned[4] = {2 * pin0, 2 * pin0 + 1, 2 * pin1, 2 * pin1 + 1};
  fixed[2 * pin1] = distance;
  int m = 0;
  for (int i = 0; i < 2 * n; ++i)
    if (std::find(std::begin(pinned), std::end(pinned), i) == std::end(pinned)) free_index[i] = m++;
  std::vector<Eigen::Triplet<double>> reduced;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  for (int col = 0; col < H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, col); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      if (free_index[r] < 0) continue;
      if (free_index[c] >= 0)
        reduced.emplace_back(free_index[r], free_index[c], it.value());
      else
        rhs[free_index[r]] -= it.value() * fixed[c];
    }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(reduced.begin(), reduced.end());
  internal::Spd_solver solver;
  if (m > 0 && !solver.compute(A)) {
    out.message = "LSCM factorisation failed";
    return out;
  }
  const Eigen::VectorXd x = m > 0 ? Eigen::VectorXd(solver.solve(rhs)) : Eigen::VectorXd();
  out.uv.resize(n);
  for (int i = 0; i < n; ++i) {
    const double u = free_index[2 * i] >= 0 ? x[free_index[2 * i]] : fixed[2 * i];
    const double v = free_index[2 * i + 1] >= 0 ? x[free_index[2 * i + 1]] : fixed[2 * i + 1];
    out.uv[i] = Eigen::Vector2d(u, v);
  }
  out.ok = internal::all_finite(out.uv);
  if (!out.ok) out.message = "LSCM produced non-finite coordinates";
  return out;
}

/// Signed 2D area of face `f` of the patch under `uv`.
inline double flattened_area(const Patch_view& patch, const std::vector<Eigen::Vector2d>& uv,
                             std::size_t f) {
  const auto& w = patch.wedges(f);
  const Eigen::Vector2d a = uv[w[1]] - uv[w[0]], b = uv[w[2]] - uv[w[0]];
  return (a.x() * b.y() - a.y() * b.x()) / 2;
}

struct Arap_options {
  std::size_t iterations = 20;
  /// Stop early when no coordinate moves by more than this fraction of √(patch area) (the
  /// area change then moves by about as much, far below the thresholds that matter).
  double tolerance = 1e-6;
  /// Rounds of re-weighting after iterations that the monitor did not stop. ARAP weighs a
  /// face by its cotangents, so the energy of a given relative area change grows with the
  /// face's area, while the developability test bounds every face's relative change alike: a
  /// small face (such as the corners the seam-curve refinement cuts off faces) is the cheapest
  /// to distort and is where a layout fails. Each round multiplies the weights of the faces
  /// whose |area change| is within `reweight_share` of the worst by `reweight_factor` and
  /// iterates on from the layout reached (iteratively reweighted least squares towards the
  /// largest change, which the test measures). 0: plain ARAP. Bear's smoothed seam curves:
  /// 23 of 178 given back with 4 rounds instead of 58 without.
  std::size_t reweight_rounds = 0;
  double reweight_factor = 4;
  double reweight_share = 0.5;
  /// Rounds run only while the worst |area change| exceeds this: callers set their test's h,
  /// below which a layout has nothing to gain from them (iterations that did not reach the
  /// seams' lengths, say).
  double reweight_above = 0;
};

/// A length the flattening should give the segment between two wedges (a spring pulling the
/// boundary of a piece to the length its seam partner has).
struct Length_target {
  int wedge_a, wedge_b;
  double length;
};

/// A run of boundary edges (wedge pairs) that should together take `length`: the side of a
/// seam segment, between two junctions, at its 3D length. The springs of its edges are re-aimed
/// every iteration (each edge's target is its current length scaled by length / current run
/// length), so the run reaches its length while its edges share the change.
struct Run_target {
  std::vector<std::pair<int, int>> edges;
  double length;
};

/// Every side of every seam segment of the patch (Patch_view::boundary_runs()), as a target
/// at its 3D length.
inline std::vector<Run_target> boundary_run_targets(const Patch_view& view) {
  std::vector<Run_target> out;
  for (const auto& run : view.boundary_runs()) {
    Run_target r;
    r.length = 0;
    for (Halfedge_index h : run) {
      const int a = view.wedge_at_source(h), b = view.wedge_at_target(h);
      r.edges.emplace_back(a, b);
      r.length += std::sqrt(CGAL::squared_distance(view.point(a), view.point(b)));
    }
    out.push_back(std::move(r));
  }
  return out;
}

/// The largest |L − target| / target over the runs, L a run's length in `uv`.
inline double worst_run_error(const std::vector<Run_target>& runs, const std::vector<Eigen::Vector2d>& uv) {
  double worst = 0;
  for (const Run_target& r : runs) {
    double current = 0;
    for (const auto& [a, b] : r.edges) current += (uv[a] - uv[b]).norm();
    worst = std::max(worst, std::abs(current - r.length) / r.length);
  }
  return worst;
}

/// Called with the layout before the first iteration and after each one; returning true stops
/// the iterations there.
using Flattening_monitor = std::function<bool(const std::vector<Eigen::Vector2d>& uv, std::size_t iteration)>;

/// As-rigid-as-possible flattening with a free boundary, from `start` (e.g. flatten_lscm()).
///
/// `lengths`, when given, adds springs of stiffness `length_weight` (relative to the mean
/// cotangent weight) that pull those wedge pairs to their target lengths; their directions are
/// taken from the previous iteration, so the solve stays linear.
/// `runs`, when given, adds such springs for every edge of every run, re-aimed each iteration
/// at the run's length (Run_target).
/// With Arap_options::reweight_rounds, iterations the monitor did not stop are followed by
/// re-weighted ones (see there).
inline Flattening flatten_arap(const Patch_view& patch, const Patch_geometry& g,
                               std::vector<Eigen::Vector2d> start, const Arap_options& options = {},
                               const Flattening_monitor& monitor = {},
                               std::vector<Length_target> lengths = {},
                               double length_weight = 0, const std::vector<Run_target>& runs = {});

namespace internal {
// flatten_arap()'s iterations on the weights `g` gives; `stopped`: the monitor ended them.
// `solver` factorises the system; with `same_pattern`, in the order it found for the last one.
inline Flattening arap_iterations(const Patch_view& patch, const Patch_geometry& g,
                                  std::vector<Eigen::Vector2d> start, const Arap_options& options,
                                  const Flattening_monitor& monitor, std::vector<Length_target> lengths,
                                  double length_weight, const std::vector<Run_target>& runs, bool& stopped,
                                  Spd_solver& solver, bool same_pattern) {
  stopped = false;
  std::vector<std::size_t> run_start;  // index in `lengths` of each run's first edge
  for (const Run_target& r : runs) {
    run_start.push_back(lengths.size());
    for (const auto& [a, b] : r.edges) lengths.push_back({a, b, 0.0});
  }
  Flattening out;
  const int n = static_cast<int>(patch.number_of_wedges());
  // Fix wedge 0 (translation); the local rotations fix the rest.
  std::vector<Eigen::Triplet<double>> t = internal::patch_laplacian_entries(patch, g);
  double spring = 0;
  if (!lengths.empty() && length_weight > 0) {
    double mean = 0;
    for (const auto& e : t)
      if (e.row() == e.col()) mean += e.value();
    spring = length_weight * mean / std::max<double>(1, static_cast<double>(n));
    for (const Length_target& l : lengths) {
      t.emplace_back(l.wedge_a, l.wedge_a, spring);
      t.emplace_back(l.wedge_b, l.wedge_b, spring);
      t.emplace_back(l.wedge_a, l.wedge_b, -spring);
      t.emplace_back(l.wedge_b, l.wedge_a, -spring);
    }
  }
  std::vector<Eigen::Triplet<double>> reduced;
  reduced.reserve(t.size());
  for (const auto& e : t)
    if (e.row() > 0 && e.col() > 0) reduced.emplace_back(e.row() - 1, e.col() - 1, e.value());
  Eigen::SparseMatrix<double> A(n - 1, n - 1);
  A.setFromTriplets(reduced.begin(), reduced.end());
  if (n > 1 && !(same_pattern ? solver.refactorize(A) : solver.compute(A))) {
    out.message = "ARAP factorisation failed";
    return out;
  }
  // Column 0 of L, to move the fixed wedge to the right-hand side.
  std::vector<std::pair<int, double>> column0;
  for (const auto& e : t)
    if (e.col() == 0 && e.row() > 0) column0.emplace_back(e.row() - 1, e.value());
  std::vector<Eigen::Vector2d> uv = std::move(start);
  const double step_tolerance = options.tolerance * std::sqrt(std::max(g.total_area, 1e-300));
  Eigen::VectorXd bu, bv;
  Eigen::MatrixXd rhs(std::max(n - 1, 0), 2);
  bool stop = monitor && monitor(uv, 0);
  for (std::size_t it = 0; it < options.iterations && n > 1 && !stop; ++it) {
    internal::arap_right_hand_side(patch, g, uv, bu, bv);
    for (std::size_t r = 0; r < runs.size(); ++r) {  // re-aim the runs' springs
      double current = 0;
      for (std::size_t k = 0; k < runs[r].edges.size(); ++k) {
        const Length_target& l = lengths[run_start[r] + k];
        current += (uv[l.wedge_a] - uv[l.wedge_b]).norm();
      }
      const double scale = current > 0 ? runs[r].length / current : 1.0;
      for (std::size_t k = 0; k < runs[r].edges.size(); ++k) {
        Length_target& l = lengths[run_start[r] + k];
        l.length = (uv[l.wedge_a] - uv[l.wedge_b]).norm() * scale;
      }
    }
    for (const Length_target& l : lengths) {
      if (spring == 0) break;
      Eigen::Vector2d d = uv[l.wedge_a] - uv[l.wedge_b];
      const double norm = d.norm();
      if (!(norm > 0)) continue;
      d *= spring * l.length / norm;
      bu[l.wedge_a] += d.x();
      bv[l.wedge_a] += d.y();
      bu[l.wedge_b] -= d.x();
      bv[l.wedge_b] -= d.y();
    }
    rhs.col(0) = bu.tail(n - 1);
    rhs.col(1) = bv.tail(n - 1);
    for (const auto& [row, value] : column0) {
      rhs(row, 0) -= value * uv[0].x();
      rhs(row, 1) -= value * uv[0].y();
    }
    const Eigen::MatrixXd solution = solver.solve(rhs);
    double moved = 0;
    for (int i = 1; i < n; ++i) {
      const Eigen::Vector2d p(solution(i - 1, 0), solution(i - 1, 1));
      moved = std::max(moved, (p - uv[i]).norm());
      uv[i] = p;
    }
    if (moved < step_tolerance) break;
    stop = monitor && monitor(uv, it + 1);
  }
  stopped = stop;
  out.uv = std::move(uv);
  out.ok = internal::all_finite(out.uv);
  if (!out.ok) out.message = "ARAP produced non-finite coordinates";
  return out;
}
}  // namespace internal

inline Flattening flatten_arap(const Patch_view& patch, const Patch_geometry& g,
                               std::vector<Eigen::Vector2d> start, const Arap_options& options,
                               const Flattening_monitor& monitor, std::vector<Length_target> lengths,
                               double length_weight, const std::vector<Run_target>& runs) {
  bool stopped = false;
  internal::Spd_solver solver;  // the rounds below change the weights, not the pattern
  Flattening out = internal::arap_iterations(patch, g, std::move(start), options, monitor, lengths, length_weight,
                                             runs, stopped, solver, false);
  if (options.reweight_rounds == 0 || stopped || !out.ok) return out;
  Patch_geometry weighted = g;  // the monitor still measures on `g`: only the weights change
  std::vector<double> change(patch.number_of_faces(), 0.0);
  for (std::size_t round = 0; round < options.reweight_rounds; ++round) {
    double worst = 0;
    for (std::size_t f = 0; f < change.size(); ++f) {
      change[f] = g.area[f] > 0 ? std::abs(flattened_area(patch, out.uv, f) / g.area[f] - 1) : 0.0;
      worst = std::max(worst, change[f]);
    }
    if (!(worst > options.reweight_above)) break;
    for (std::size_t f = 0; f < change.size(); ++f)
      if (change[f] >= options.reweight_share * worst)
        for (double& c : weighted.cotangent[f]) c *= options.reweight_factor;
    Flattening next = internal::arap_iterations(patch, weighted, out.uv, options, monitor, lengths, length_weight,
                                                runs, stopped, solver, true);
    if (!next.ok) break;
    out = std::move(next);
    if (stopped) break;
  }
  return out;
}

namespace internal {

// ARAP on the wedges not `held`, the held ones staying where `uv` has them: fills in the part
// of a layout that a start could not place well (the faces a piece gained when its outline
// moved) without touching the rest. False if the system could not be solved.
inline bool arap_fill(const Patch_view& patch, const Patch_geometry& g, std::vector<Eigen::Vector2d>& uv,
                      const std::vector<char>& held, std::size_t iterations) {
  const std::size_t n = patch.number_of_wedges();
  std::vector<int> row(n, -1);
  int free_count = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (!held[k]) row[k] = free_count++;
  if (free_count == 0) return true;
  const std::vector<Eigen::Triplet<double>> t = patch_laplacian_entries(patch, g);
  std::vector<Eigen::Triplet<double>> reduced;
  std::vector<std::pair<int, std::pair<int, double>>> coupling;  // free row, held wedge, value
  for (const auto& e : t) {
    const int r = row[static_cast<std::size_t>(e.row())];
    if (r < 0) continue;
    const int c = row[static_cast<std::size_t>(e.col())];
    if (c >= 0) reduced.emplace_back(r, c, e.value());
    else coupling.push_back({r, {e.col(), e.value()}});
  }
  Eigen::SparseMatrix<double> a(free_count, free_count);
  a.setFromTriplets(reduced.begin(), reduced.end());
  Spd_solver solver;
  if (!solver.compute(a)) return false;
  Eigen::VectorXd bu, bv;
  Eigen::MatrixXd rhs(free_count, 2);
  for (std::size_t it = 0; it < iterations; ++it) {
    arap_right_hand_side(patch, g, uv, bu, bv);
    for (std::size_t k = 0; k < n; ++k)
      if (row[k] >= 0) rhs(row[k], 0) = bu[static_cast<Eigen::Index>(k)], rhs(row[k], 1) = bv[static_cast<Eigen::Index>(k)];
    for (const auto& [r, entry] : coupling) {
      rhs(r, 0) -= entry.second * uv[static_cast<std::size_t>(entry.first)].x();
      rhs(r, 1) -= entry.second * uv[static_cast<std::size_t>(entry.first)].y();
    }
    const Eigen::MatrixXd x = solver.solve(rhs);
    if (!x.allFinite()) return false;
    for (std::size_t k = 0; k < n; ++k)
      if (row[k] >= 0) uv[k] = Eigen::Vector2d(x(row[k], 0), x(row[k], 1));
  }
  return true;
}

}  // namespace internal

struct Lpfb_options {
  /// Newton iterations for the boundary angles.
  std::size_t max_newton_iterations = 50;
  /// ARAP iterations for the interior once the boundary is fixed (0: harmonic only).
  std::size_t interior_arap_iterations = 8;
};

namespace internal {

// A closed polygon with edge lengths `length` (edge j from vertex j to vertex j+1) whose
// interior angles θ stay closest, in the least-squares sense, to `target` subject to the
// closed-path conditions Σθ = (n − 2)π and Σ l_j (cos φ_j, sin φ_j) = 0, φ_j the accumulated
// edge directions; Newton steps with Lagrange multipliers. The vertices, counter-clockwise from
// the origin, or an empty vector if it did not converge.
inline std::vector<Eigen::Vector2d> close_polygon(const std::vector<double>& length,
                                                  const std::vector<double>& target,
                                                  std::size_t max_iterations) {
  const std::size_t n = length.size();
  std::vector<double> theta = target;
  double perimeter = 0;
  for (double l : length) perimeter += l;
  if (n < 3 || !(perimeter > 0)) return {};
  // Constraints c = (Σθ − (n−2)π, Σ l cos φ, Σ l sin φ); φ_0 = 0, φ_j = Σ_{i=1..j} (π − θ_i).
  std::vector<double> phi(n), suffix_sin(n + 1), suffix_cos(n + 1);
  auto evaluate = [&](Eigen::Vector3d& c) {
    phi[0] = 0;
    for (std::size_t j = 1; j < n; ++j) phi[j] = phi[j - 1] + (M_PI - theta[j]);
    double sum = 0, cx = 0, cy = 0;
    for (std::size_t j = 0; j < n; ++j) {
      sum += theta[j];
      cx += length[j] * std::cos(phi[j]);
      cy += length[j] * std::sin(phi[j]);
    }
    c = Eigen::Vector3d(sum - (static_cast<double>(n) - 2) * M_PI, cx / perimeter, cy / perimeter);
  };
  Eigen::Vector3d c;
  evaluate(c);
  bool converged = c.norm() < 1e-13;
  for (std::size_t it = 0; it < max_iterations && !converged; ++it) {
    // Jacobian rows: ∂c0/∂θ_i = 1; for i ≥ 1, ∂c1/∂θ_i = Σ_{j≥i} l_j sin φ_j / P,
    // ∂c2/∂θ_i = −Σ_{j≥i} l_j cos φ_j / P (θ_0 only enters c0).
    suffix_sin[n] = suffix_cos[n] = 0;
    for (std::size_t j = n; j-- > 0;) {
      suffix_sin[j] = suffix_sin[j + 1] + length[j] * std::sin(phi[j]) / perimeter;
      suffix_cos[j] = suffix_cos[j + 1] + length[j] * std::cos(phi[j]) / perimeter;
    }
    auto jacobian = [&](std::size_t i) {
      return i == 0 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(1, suffix_sin[i], -suffix_cos[i]);
    };
    // Minimise Σ (θ + Δ − θ⁰)² subject to J Δ = −c: Δ = −(θ − θ⁰) − Jᵀλ,
    // (J Jᵀ) λ = c − J (θ − θ⁰).
    Eigen::Matrix3d jjt = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jd = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d ji = jacobian(i);
      jjt += ji * ji.transpose();
      jd += ji * (theta[i] - target[i]);
    }
    const Eigen::Vector3d lambda = jjt.ldlt().solve(c - jd);
    if (!lambda.allFinite()) break;
    double largest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double delta = -(theta[i] - target[i]) - jacobian(i).dot(lambda);
      theta[i] += delta;
      largest = std::max(largest, std::abs(delta));
    }
    evaluate(c);
    converged = c.norm() < 1e-12 || (largest < 1e-14 && c.norm() < 1e-9);
  }
  if (!converged) return {};
  // Walk the boundary: p_0 = 0, p_{j+1} = p_j + l_j (cos φ_j, sin φ_j).
  std::vector<Eigen::Vector2d> vertices(n);
  Eigen::Vector2d p(0, 0);
  for (std::size_t j = 0; j < n; ++j) {
    vertices[j] = p;
    p += length[j] * Eigen::Vector2d(std::cos(phi[j]), std::sin(phi[j]));
  }
  return vertices;
}

}  // namespace internal

/// The boundary of LPFB: interior angles θ_i at the n boundary wedges that stay closest (in
/// the least-squares sense) to their 3D angle sums θ_i⁰ subject to the closed-path
/// conditions Σθ_i = (n − 2)π and Σ l_j (cos φ_j, sin φ_j) = 0, with l_j the 3D edge lengths
/// and φ_j the accumulated edge directions; solved by Newton steps with Lagrange multipliers.
/// Returns the boundary wedges' 2D positions in loop order (`ok` false if it did not converge).
inline Flattening lpfb_boundary(const Patch_view& patch, const Patch_geometry& g,
                                const Lpfb_options& options = {}) {
  Flattening out;
  if (patch.boundary_loops().size() != 1) {
    out.message = "LPFB needs a disc";
    return out;
  }
  const auto& loop = patch.boundary_loops().front();
  const std::size_t n = loop.size();
  std::vector<int> wedge(n);
  std::vector<double> length(n), target(n);
  for (std::size_t j = 0; j < n; ++j) {
    wedge[j] = patch.wedge_at_source(loop[j]);  // edge j runs from wedge j to wedge j+1
    length[j] = std::sqrt(CGAL::squared_distance(patch.point(wedge[j]),
                                                 patch.point(patch.wedge_at_target(loop[j]))));
    target[j] = g.angle_sum[wedge[j]];
  }
  const std::vector<Eigen::Vector2d> polygon =
      internal::close_polygon(length, target, options.max_newton_iterations);
  if (polygon.empty()) {
    out.message = "LPFB boundary did not converge";
    return out;
  }
  out.uv.assign(patch.number_of_wedges(), Eigen::Vector2d(std::nan(""), std::nan("")));
  for (std::size_t j = 0; j < n; ++j) out.uv[wedge[j]] = polygon[j];
  out.ok = true;
  return out;
}

/// The interior of a disc with its boundary wedges fixed at `boundary` (other entries
/// ignored): harmonic (cotangent weights), or the interior of `start` when given, then
/// `arap_iterations` of fixed-boundary ARAP.
inline Flattening flatten_interior(const Patch_view& patch, const Patch_geometry& g,
                                   const std::vector<Eigen::Vector2d>& boundary,
                                   std::size_t arap_iterations,
                                   const std::vector<Eigen::Vector2d>* start = nullptr) {
  Flattening out;
  const int n = static_cast<int>(patch.number_of_wedges());
  std::vector<char> fixed(n, 0);
  for (const auto& loop : patch.boundary_loops())
    for (Halfedge_index h : loop) fixed[patch.wedge_at_source(h)] = 1;
  std::vector<int> free_index(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (!fixed[i]) free_index[i] = m++;
  out.uv = boundary;
  out.uv.resize(n);
  if (m == 0) {
    out.ok = internal::all_finite(out.uv);
    return out;
  }
  const std::vector<Eigen::Triplet<double>> t = internal::patch_laplacian_entries(patch, g);
  std::vector<Eigen::Triplet<double>> reduced;
  std::vector<Eigen::Triplet<double>> coupling;  // free rows, fixed columns
  for (const auto& e : t) {
    if (free_index[e.row()] < 0) continue;
    if (free_index[e.col()] >= 0)
      reduced.emplace_back(free_index[e.row()], free_index[e.col()], e.value());
    else
      coupling.emplace_back(free_index[e.row()], e.col(), e.value());
  }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(reduced.begin(), reduced.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) {
    out.message = "interior factorisation failed";
    return out;
  }
  Eigen::VectorXd fixed_u = Eigen::VectorXd::Zero(m), fixed_v = Eigen::VectorXd::Zero(m);
  for (const auto& e : coupling) {
    fixed_u[e.row()] -= e.value() * out.uv[e.col()].x();
    fixed_v[e.row()] -= e.value() * out.uv[e.col()].y();
  }
  auto solve = [&](const Eigen::VectorXd& ru, const Eigen::VectorXd& rv) {
    const Eigen::VectorXd su = solver.solve(ru), sv = solver.solve(rv);
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) out.uv[i] = Eigen::Vector2d(su[free_index[i]], sv[free_index[i]]);
  };
  if (start && start->size() == static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) out.uv[i] = (*start)[i];
  } else {
    solve(fixed_u, fixed_v);
  }
  Eigen::VectorXd bu, bv;
  for (std::size_t it = 0; it < arap_iterations; ++it) {
    internal::arap_right_hand_side(patch, g, out.uv, bu, bv);
    Eigen::VectorXd ru = fixed_u, rv = fixed_v;
    for (int i = 0; i < n; ++i)
      if (free_index[i] >= 0) {
        ru[free_index[i]] += bu[i];
        rv[free_index[i]] += bv[i];
      }
    solve(ru, rv);
  }
  out.ok = internal::all_finite(out.uv);
  if (!out.ok) out.message = "interior solve produced non-finite coordinates";
  return out;
}

/// LPFB: lpfb_boundary() then flatten_interior().
inline Flattening flatten_lpfb(const Patch_view& patch, const Patch_geometry& g,
                               const Lpfb_options& options = {}) {
  Flattening boundary = lpfb_boundary(patch, g, options);
  if (!boundary.ok) return boundary;
  return flatten_interior(patch, g, boundary.uv, options.interior_arap_iterations);
}

}  // namespace plushseg
