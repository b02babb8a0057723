// SPDX-License-Identifier: GPL-3.0-or-later
//
// A piece's layout given to a patch made of (almost) the same faces, so that no flattening is
// needed: a part of a valid layout is valid, and a face whose corners the layout already
// places gets its place. Outline teeth and piece splitting move faces or cut pieces so.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/flattening.h>
#include <plushseg/local_seams.h>
#include <plushseg/patch_view.h>

#include <algorithm>
#include <vector>

namespace plushseg::internal {

struct Layout_reuse_options {
  Developability_options test;
  /// Each side of each seam segment keeps its 2D length within this (relative) of its 3D
  /// length, or within what the piece had if that was more.
  double max_run_error = 0.002;
  /// Where the layout as it is leaves a seam side off its length, it is relaxed with the sides
  /// pulled to their lengths (flatten_arap() with runs, at this stiffness) for at most
  /// `relax_iterations`; 0: no relaxation.
  double length_weight = 20;
  std::size_t relax_iterations = 30;
  /// The relaxation is tried only where the layout as it is stays within this many times h.
  double relax_from = 2;
  /// 0: the relaxation ends once the sides are at their lengths. Otherwise it goes on to a
  /// layout that also passes the test, with this many re-weighting rounds towards the faces
  /// beyond h (Arap_options::reweight_rounds).
  std::size_t reweight_rounds = 0;
};

/// The layout of `from` on the faces of `view` (which `from`'s layout places), measured:
/// true when it passes `options.test` and keeps the seam sides at their lengths, as it is or
/// relaxed. `seams` and `seam_vertices` are those `from` was laid out on; `test` receives the
/// layout and its measures. `other`, when given, places the corners `from` does not, fitted
/// onto `from`'s layout by a rigid motion (joined_layout()).
inline bool reuse_layout(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                         const Patch_view& view, const Flattened_patch& from, const Layout_reuse_options& options,
                         Developability_result& test, const Flattened_patch* other = nullptr) {
  if (!view.is_disc()) return false;
  test.uv = joined_layout(view, from, other);
  test.tester = from.tester;
  const Patch_geometry g(view);
  measure_flattening(view, g, options.test, test);
  const Patch_view before(mesh, seams, seam_vertices, from.faces);
  const double allowed = std::max(options.max_run_error, worst_run_error(boundary_run_targets(before), from.uv));
  const std::vector<Run_target> runs = boundary_run_targets(view);
  if (test.passes && worst_run_error(runs, test.uv) <= allowed) return true;
  const bool until_passing = options.reweight_rounds > 0;
  if (options.relax_iterations == 0 || test.delta > options.relax_from * options.test.threshold) return false;
  Arap_options arap;
  arap.iterations = options.relax_iterations;
  arap.tolerance = 1e-9;
  arap.reweight_rounds = options.reweight_rounds;
  arap.reweight_above = options.test.threshold;
  const Flattening_monitor reached = [&](const std::vector<Eigen::Vector2d>& uv, std::size_t iteration) {
    if (iteration == 0 || worst_run_error(runs, uv) > allowed) return false;
    if (!until_passing) return true;
    Developability_result probe;
    probe.uv = uv;
    measure_flattening(view, g, options.test, probe);
    return probe.passes;
  };
  Flattening relaxed = flatten_arap(view, g, test.uv, arap, reached, {}, options.length_weight, runs);
  if (!relaxed.ok) return false;
  test.uv = std::move(relaxed.uv);
  measure_flattening(view, g, options.test, test);
  return test.passes && worst_run_error(runs, test.uv) <= allowed;
}

}  // namespace plushseg::internal
