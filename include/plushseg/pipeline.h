// SPDX-License-Identifier: GPL-3.0-or-later
//
// The stages composed, for callers who want the method rather than its parts. Each step here
// is a call a user could make themselves (see examples/); the pipeline only chooses defaults,
// times the stages and keeps the results as named property maps on the working mesh:
//   "v:conformal_factor" (double)  φ                        (conformal_factor.h)
//   "v:mean_curvature"   (double)  H, normalised units      (curvature.h)
//   "e:weight"           (double)  appearance weight W       (edge_weight.h)
//   "e:seam"             (bool)    the seam set S            (candidate_seams.h), then S with
//                                  the local seams and disc cuts (local_seams.h)
//   "e:hard_seam"        (bool)    seams that are never removed (constraint_seams.h)
//   "v:seam"             (bool)    vertices on a seam (CGAL::Seam_mesh needs it)
//   "f:patch"            (size_t)  the patch of every face, after local seams
#pragma once

#include <plushseg/bone_weights.h>
#include <plushseg/candidate_seams.h>
#include <plushseg/conformal_factor.h>
#include <plushseg/constraint_seams.h>
#include <plushseg/curvature.h>
#include <plushseg/edge_weight.h>
#include <plushseg/final_flattening.h>
#include <plushseg/seam_straightening.h>
#include <plushseg/local_seams.h>
#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/patches.h>
#include <plushseg/progress.h>
#include <plushseg/sdf_seams.h>
#include <plushseg/simplification.h>
#include <plushseg/seam_removal.h>
#include <plushseg/skeleton.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace plushseg {

struct Structural_seam_options {
  Extrema_options extrema;
  /// Use a skeleton for the direction term Ws. Without one, Ws = 1.
  bool use_skeleton = true;
  Skeleton_options skeleton;
  /// A skeleton of the caller's, in input coordinates, instead of the extracted one.
  std::optional<Skeleton> user_skeleton;
  /// The caller's bone weights for `user_skeleton` (rows by working-mesh vertex index); when
  /// absent, bone heat computes them.
  std::optional<Bone_weights> user_bone_weights;
  Bone_weight_options bone_weights;
  Appearance_weight_options weight;
  /// Hard seams: chains of input vertex indices (read_vertex_chains()).
  std::vector<std::vector<std::size_t>> seam_chains;
  /// Hard seams along the boundaries of the input's face labels ("f:input_label").
  bool label_seams = true;
  /// Segmentation seams from CGAL's SDF segmentation.
  bool sdf_seams = false;
  Sdf_segmentation_options sdf;
  /// Worker threads (0: all). Results do not depend on it.
  std::size_t threads = 0;
};

struct Stage_timing {
  std::string stage;
  double seconds = 0;
};

struct Structural_seams {
  std::vector<Vertex_index> extrema;
  Skeleton skeleton;  ///< in working coordinates
  std::vector<int> vertex_bone;
  Bone_weights bone_weights;
  std::size_t path_seam_edges = 0;
  std::size_t chain_seam_edges = 0;
  std::size_t label_seam_edges = 0;
  std::size_t sdf_seam_edges = 0;
  std::size_t seam_edges = 0;
  std::size_t hard_seam_edges = 0;
  std::size_t sliver_seam_edges = 0;  ///< seam edges removed with the slivers they bounded
  std::vector<Stage_timing> timings;
  std::vector<std::string> notes;  ///< what was skipped and why
};

namespace internal {
class Stage_timer {
 public:
  explicit Stage_timer(std::vector<Stage_timing>& out) : out_(out) {}
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({stage, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<Stage_timing>& out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};
}  // namespace internal

/// Working vertices for chains of input vertex indices ("v:input_index"); a split
/// non-manifold vertex resolves to its first copy.
/// \throw Input_error if an index is out of range or its vertex was removed during repair.
inline std::vector<std::vector<Vertex_index>> working_vertex_chains(
    const Prepared_mesh& prepared, const std::vector<std::vector<std::size_t>>& chains) {
  const Surface_mesh& mesh = prepared.mesh;
  const auto input = input_vertex_index_map(mesh);
  std::vector<Vertex_index> working(prepared.report.input_vertices, Surface_mesh::null_vertex());
  for (Vertex_index v : mesh.vertices())
    if (working[input[v]] == Surface_mesh::null_vertex()) working[input[v]] = v;
  std::vector<std::vector<Vertex_index>> result;
  for (const auto& chain : chains) {
    auto& out = result.emplace_back();
    for (std::size_t i : chain) {
      if (i >= working.size())
        throw Input_error("seam chain vertex " + std::to_string(i) + " is out of range (the mesh has " +
                          std::to_string(working.size()) + " vertices)");
      if (working[i] == Surface_mesh::null_vertex())
        throw Input_error("seam chain vertex " + std::to_string(i) +
                          " was removed while repairing the mesh");
      out.push_back(working[i]);
    }
  }
  return result;
}

namespace internal {
// Mean curvature, the skeleton (the caller's, `given`, or extracted) and bone weights, and
// the appearance weight W on the mesh: what the seam paths and every later cut follow.
inline void compute_appearance_weight(Prepared_mesh& prepared, const Structural_seam_options& options,
                                      Structural_seams& result, Stage_timer& timer,
                                      const Skeleton* given = nullptr) {
  Surface_mesh& mesh = prepared.mesh;
  auto curvature = mesh.add_property_map<Vertex_index, double>("v:mean_curvature", 0.0).first;
  compute_mean_curvature(mesh, curvature);
  timer.lap("mean curvature");

  if (options.user_skeleton) {
    for (const Bone& bone : options.user_skeleton->bones)
      result.skeleton.bones.push_back({prepared.normalization.to_working(bone.head),
                                       prepared.normalization.to_working(bone.tail)});
    result.vertex_bone = nearest_bones(mesh, result.skeleton);
  } else if (given) {
    result.skeleton = *given;
    if (!result.skeleton.bones.empty()) result.vertex_bone = nearest_bones(mesh, result.skeleton);
  } else if (options.use_skeleton) {
    try {
      Skeleton_extraction extraction = extract_skeleton(mesh, options.skeleton);
      result.skeleton = std::move(extraction.skeleton);
      result.vertex_bone = std::move(extraction.vertex_bone);
      if (extraction.skipped_components > 0)
        result.notes.push_back(std::to_string(extraction.skipped_components) +
                               " component(s) have no skeleton (open, tiny or degenerate)");
    } catch (const Solver_error& e) {
      result.notes.push_back(std::string("no skeleton: ") + e.what());
    }
  }
  timer.lap("skeleton");
  if (options.user_bone_weights) {
    if (options.user_bone_weights->number_of_vertices() != mesh.number_of_vertices() ||
        options.user_bone_weights->number_of_bones() != result.skeleton.bones.size())
      throw Input_error("the bone weights do not match the mesh and skeleton");
    result.bone_weights = *options.user_bone_weights;
  } else {
    result.bone_weights =
        compute_bone_weights(mesh, result.skeleton, result.vertex_bone, options.bone_weights);
  }
  timer.lap("bone weights");

  auto weight = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  compute_appearance_weights(mesh, curvature, result.skeleton, result.bone_weights, weight,
                             options.weight);
  timer.lap("edge weights");
}

// The user's hard seams: vertex chains and label boundaries (both seams and hard seams).
inline void add_hard_seams(Prepared_mesh& prepared, const Structural_seam_options& options,
                           Structural_seams& result) {
  Surface_mesh& mesh = prepared.mesh;
  const auto weight = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  auto seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  auto hard = mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  if (!options.seam_chains.empty())
    result.chain_seam_edges = add_vertex_chain_seams(
        mesh, working_vertex_chains(prepared, options.seam_chains), weight, seams, hard);
  if (options.label_seams) {
    auto [labels, has_labels] = mesh.property_map<Face_index, int>("f:input_label");
    if (has_labels) result.label_seam_edges = add_label_boundary_seams(mesh, labels, seams, hard);
  }
}

inline void count_seam_edges(const Surface_mesh& mesh, Structural_seams& result) {
  const auto seams = mesh.property_map<Edge_index, bool>("e:seam").first;
  const auto hard = mesh.property_map<Edge_index, bool>("e:hard_seam").first;
  result.seam_edges = result.hard_seam_edges = 0;
  for (Edge_index e : mesh.edges()) {
    if (seams[e]) ++result.seam_edges;
    if (hard[e]) ++result.hard_seam_edges;
  }
}
}  // namespace internal

/// Stages 1–4 on a prepared mesh: conformal factor and extrema, curvature, skeleton and bone
/// weights, appearance weight, candidate seams, hard seams.
/// \throw Input_error for unusable seam chains or user skeletons; Solver_error if a solve
///        fails (a failing skeletonisation is not an error: it is skipped with a note).
inline Structural_seams generate_structural_seams(Prepared_mesh& prepared,
                                                  const Structural_seam_options& options = {},
                                                  const Progress_callback& progress = {}) {
  Surface_mesh& mesh = prepared.mesh;
  Structural_seams result;
  internal::Stage_timer timer(result.timings);

  internal::report_progress(progress, "conformal factor", 0.0);
  auto phi = mesh.add_property_map<Vertex_index, double>("v:conformal_factor", 0.0).first;
  compute_conformal_factor(mesh, phi);
  result.extrema = find_conformal_extrema(mesh, phi, options.extrema);
  timer.lap("conformal factor");

  internal::report_progress(progress, "skeleton", 0.0);
  internal::compute_appearance_weight(prepared, options, result, timer);

  const auto weight = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  auto seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  Shortest_path_seam_options path_options;
  path_options.threads = options.threads;
  result.path_seam_edges =
      add_shortest_path_seams(mesh, result.extrema, weight, seams, path_options, progress).seam_edges;
  timer.lap("candidate seams");

  internal::add_hard_seams(prepared, options, result);
  if (options.sdf_seams) {
    internal::report_progress(progress, "segmentation seams", 0.0);
    result.sdf_seam_edges = add_sdf_segmentation_seams(mesh, seams, options.sdf);
  }
  timer.lap("constraint seams");
  internal::count_seam_edges(mesh, result);
  return result;
}

/// Stages 1–4 for a mesh whose pieces were found on a simplified copy (simplify_mesh(), for
/// inputs too large to segment whole): W on `original` from its own curvature and the copy's
/// skeleton, the hard seams of `options` (vertex chains apply here exactly, on the original's
/// numbering; label boundaries are the same edges in both meshes), and the copy's pieces
/// carried over. Every face takes the piece ("f:patch" of the copy) of the copy's face
/// nearest its centroid, each piece is made one region (make_labels_connected()), and the
/// seams inside a piece (darts, the cuts that made it a disc) become cheapest paths under W
/// between the original's vertices nearest their ends. The copy's extrema go to the nearest
/// vertices too. Follow with generate_developable_patches() on `original` (it makes the
/// pieces discs and splits what the finer surface fails) and remove_unneeded_seams().
/// \throw Invalid_argument when the copy has no "f:patch" and "e:seam" maps.
inline Structural_seams transfer_seams(Prepared_mesh& original, const Prepared_mesh& simplified,
                                       const Structural_seams& simplified_seams,
                                       const Structural_seam_options& options = {}) {
  Surface_mesh& mesh = original.mesh;
  const Surface_mesh& copy = simplified.mesh;
  const auto [copy_piece, has_piece] = copy.property_map<Face_index, std::size_t>("f:patch");
  const auto [copy_seams, has_seams] = copy.property_map<Edge_index, bool>("e:seam");
  if (!has_piece || !has_seams)
    throw Invalid_argument("transfer_seams: the simplified mesh has no \"f:patch\" and \"e:seam\" maps");
  Structural_seams result;
  internal::Stage_timer timer(result.timings);
  internal::compute_appearance_weight(original, options, result, timer, &simplified_seams.skeleton);
  auto seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  const auto hard = mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
  internal::add_hard_seams(original, options, result);

  std::vector<Point_3> centroids;
  centroids.reserve(mesh.number_of_faces());
  for (Face_index f : mesh.faces()) {
    const Halfedge_index h = mesh.halfedge(f);
    centroids.push_back(CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                                       mesh.point(mesh.target(mesh.next(h)))));
  }
  const std::vector<Face_index> nearest = nearest_faces(copy, centroids);
  std::vector<std::size_t> piece(mesh.number_of_faces());
  for (Face_index f : mesh.faces()) piece[f] = copy_piece[nearest[f]];
  make_labels_connected(mesh, hard, piece);
  for (Edge_index e : mesh.edges()) {
    const Halfedge_index h = mesh.halfedge(e);
    if (mesh.is_border(e) || seams[e] || piece[mesh.face(h)] == piece[mesh.face(mesh.opposite(h))]) continue;
    seams[e] = true;
    ++result.path_seam_edges;
  }

  // Seams inside a piece end inside it, so they are no boundary between pieces: trace them.
  std::vector<Point_3> ends;
  std::vector<Edge_index> slits;
  for (Edge_index e : copy.edges()) {
    if (!copy_seams[e] || copy.is_border(e)) continue;
    const Halfedge_index h = copy.halfedge(e);
    if (copy_piece[copy.face(h)] != copy_piece[copy.face(copy.opposite(h))]) continue;
    slits.push_back(e);
    ends.push_back(copy.point(copy.source(h)));
    ends.push_back(copy.point(copy.target(h)));
  }
  for (Vertex_index v : simplified_seams.extrema) ends.push_back(copy.point(v));
  const std::vector<Face_index> end_faces = nearest_faces(mesh, ends);
  std::vector<Vertex_index> end_vertices;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    Vertex_index best;
    double best_distance = std::numeric_limits<double>::infinity();
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(end_faces[i]), mesh))
      if (const double d = CGAL::squared_distance(mesh.point(v), ends[i]); d < best_distance) best = v, best_distance = d;
    end_vertices.push_back(best);
  }
  const auto weight = mesh.property_map<Edge_index, double>("e:weight").first;
  internal::Path_workspace work;
  for (std::size_t i = 0; i < slits.size(); ++i) {
    const Vertex_index s = end_vertices[2 * i], t = end_vertices[2 * i + 1];
    if (s == t) continue;
    const auto path = internal::cheapest_path(
        mesh, s, t, [&](Edge_index e) { return !mesh.is_border(e); }, [](Vertex_index) { return true; },
        [&](Edge_index e) { return weight[e]; }, work);
    for (Halfedge_index h : path)
      if (!seams[mesh.edge(h)]) seams[mesh.edge(h)] = true, ++result.path_seam_edges;
  }
  result.extrema.assign(end_vertices.begin() + 2 * static_cast<std::ptrdiff_t>(slits.size()), end_vertices.end());
  result.notes.push_back("pieces found on a copy simplified to " +
                         std::to_string(simplified.mesh.number_of_faces()) + " faces");
  timer.lap("pieces carried over");
  internal::count_seam_edges(mesh, result);
  return result;
}

enum class Tester_kind { lpfb, arap };

inline const char* tester_name(Tester_kind kind) {
  return kind == Tester_kind::lpfb ? Lpfb_tester::name : Arap_tester::name;
}

struct Developable_patch_options {
  /// Merge the slivers that paths of S running side by side leave (merge_sliver_patches())
  /// before the patches are tested. Measured (bear): 181 patches of S, 136 of them under 0.5 %
  /// of the area, 100 under 0.1 %; 50 after the merge.
  bool merge_slivers = true;
  Sliver_merge_options slivers;
  Local_seam_options local;
  /// ARAP gives the lower δ, with no flipped face, on every data mesh (docs/concepts.md).
  Tester_kind tester = Tester_kind::arap;
  Lpfb_options lpfb;
  Arap_options arap;
  /// Arap_tester::run_length_weight: seams at their 3D length, so that both sides of every
  /// seam can be sewn together (issue 5). 0 leaves boundary lengths free (more freedom, fewer
  /// pieces, but seam sides that disagree by several percent).
  double arap_run_length_weight = 5;
};

namespace internal {
// Calls `run` with the tester the options name, configured by them.
template <class Run>
auto with_tester(const Developable_patch_options& options, Run&& run) {
  if (options.tester == Tester_kind::lpfb) {
    Lpfb_tester tester;
    tester.options = options.lpfb;
    return run(tester);
  }
  Arap_tester tester;
  tester.options = options.arap;
  tester.run_length_weight = options.arap_run_length_weight;
  return run(tester);
}

// The named maps the stages after local seams share on the mesh.
struct Seam_maps {
  Seam_edge_map seams;
  Seam_vertex_map seam_vertices;
  Surface_mesh::Property_map<Edge_index, bool> hard;
  Surface_mesh::Property_map<Edge_index, double> weight;
  explicit Seam_maps(Surface_mesh& mesh)
      : seams(mesh.add_property_map<Edge_index, bool>("e:seam", false).first),
        seam_vertices(mesh.add_property_map<Vertex_index, bool>("v:seam", false).first),
        hard(mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first),
        weight(mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first) {}
};

// The test the stages after local seams run: h a hair under the user's (as in
// generate_developable_patches()).
inline Developability_options stage_test(const Developable_patch_options& options) {
  Developability_options test = options.local.test;
  test.threshold *= 1 - 1e-6;
  return test;
}

// Writes "f:patch" from the pieces.
inline void label_faces_by_piece(Surface_mesh& mesh, const std::vector<Flattened_patch>& pieces) {
  auto patch = mesh.add_property_map<Face_index, std::size_t>("f:patch", 0).first;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (Face_index f : pieces[p].faces) patch[f] = p;
}
}  // namespace internal

/// Stages 5–7 after generate_structural_seams(): every patch made a disc, tested, and split
/// along local seams until all pass. Writes "e:seam" (grown), "v:seam" and "f:patch"; the
/// result holds each patch's flattening (in working units).
/// \throw Topology_error if a patch cannot be made a disc; Solver_error if a flattening of a
///        single triangle fails.
inline Local_seam_result generate_developable_patches(Prepared_mesh& prepared,
                                                      Structural_seams& structural,
                                                      const Developable_patch_options& options = {},
                                                      const Progress_callback& progress = {}) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  auto seams = mesh.add_property_map<Edge_index, bool>("e:seam", false).first;
  auto seam_vertices = mesh.add_property_map<Vertex_index, bool>("v:seam", false).first;
  const auto weight = mesh.add_property_map<Edge_index, double>("e:weight", 1.0).first;
  update_seam_vertices(mesh, seams, seam_vertices);
  if (options.merge_slivers) {
    const auto hard = mesh.add_property_map<Edge_index, bool>("e:hard_seam", false).first;
    structural.sliver_seam_edges = merge_sliver_patches(mesh, seams, seam_vertices, hard, options.slivers);
  }
  // Test against h (1 − 10⁻⁶): the pieces, measured again on the input's own coordinates (the
  // working copy is rounded to 2^-32), then still pass h.
  Local_seam_options local = options.local;
  local.test.threshold *= 1 - 1e-6;
  Local_seam_result result = internal::with_tester(options, [&](const auto& tester) {
    return generate_local_seams(mesh, seams, seam_vertices, weight, tester, local, progress);
  });
  internal::label_faces_by_piece(mesh, result.patches);
  timer.lap("local seams");
  return result;
}

enum class Strategy_kind { greedy, smallest, compact };

inline const char* strategy_name(Strategy_kind kind) {
  switch (kind) {
    case Strategy_kind::greedy: return Greedy_removal::name;
    case Strategy_kind::smallest: return Smallest_first_removal::name;
    case Strategy_kind::compact: break;
  }
  return Compact_first_removal::name;
}

struct Seam_removal_pipeline_options {
  /// Compact-first keeps the pieces' shapes best for the same number of pieces (README).
  Strategy_kind strategy = Strategy_kind::compact;
  Seam_removal_options removal;
  /// How the pieces' shapes are judged (piece_shape.h).
  Compact_shape shape;
};

/// Stage 9 after generate_developable_patches(): the seams developability does not need are
/// removed, with the same tester and threshold. Updates "e:seam", "v:seam" and "f:patch".
inline Seam_removal_result remove_unneeded_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                 Local_seam_result&& developable,
                                                 const Developable_patch_options& patch_options,
                                                 const Seam_removal_pipeline_options& options = {},
                                                 const Progress_callback& progress = {}) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  Seam_removal_options removal = options.removal;
  removal.test = internal::stage_test(patch_options);
  auto run = [&](const auto& tester) {
    auto with = [&](const auto& strategy) {
      return remove_seams(mesh, m.seams, m.seam_vertices, m.hard, m.weight, std::move(developable.patches),
                          tester, removal, strategy, Mean_unnaturalness{}, progress, options.shape);
    };
    switch (options.strategy) {
      case Strategy_kind::greedy: return with(Greedy_removal{});
      case Strategy_kind::smallest: return with(Smallest_first_removal{});
      case Strategy_kind::compact: break;
    }
    return with(Compact_first_removal{});
  };
  Seam_removal_result result = internal::with_tester(patch_options, run);
  internal::label_faces_by_piece(mesh, result.pieces);
  timer.lap("seam removal");
  return result;
}

/// Stage 9b after remove_unneeded_seams(): the seams between pieces re-traced between their
/// junctions, by default as the smoothest edge path near each (or the cheapest under W, see
/// Seam_path_objective), where both pieces still pass (see seam_straightening.h), with the
/// same tester and threshold. Updates "e:seam", "v:seam" and
/// "f:patch"; hard seams stay.
inline Seam_straightening_result straighten_piece_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                        std::vector<Flattened_patch>& pieces,
                                                        const Developable_patch_options& patch_options,
                                                        Seam_straightening_options options = {}) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  options.test = internal::stage_test(patch_options);
  const Seam_straightening_result result = internal::with_tester(patch_options, [&](const auto& tester) {
    return straighten_seams(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options);
  });
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("seam straightening");
  return result;
}

/// Stage 10 after remove_unneeded_seams(): pieces relaxed, both sides of every seam brought to
/// one length (splitting pieces that cannot follow, see finalize_pieces(), then merging the
/// tiny pieces that leaves where the seams still agree, see absorb_small_final_pieces()), with
/// the same tester and threshold. Updates "e:seam", "v:seam" and "f:patch".
inline Final_flattening_result finalize_flattening(Prepared_mesh& prepared, Structural_seams& structural,
                                                   std::vector<Flattened_patch>& pieces,
                                                   const Developable_patch_options& patch_options,
                                                   Final_flattening_options options = {}) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  options.test = internal::stage_test(patch_options);
  options.local = patch_options.local;
  const Final_flattening_result result = internal::with_tester(patch_options, [&](const auto& tester) {
    Final_flattening_result r = finalize_pieces(mesh, m.seams, m.seam_vertices, m.weight, pieces, tester, options);
    absorb_small_final_pieces(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options, r);
    return r;
  });
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("final flattening");
  return result;
}

}  // namespace plushseg
