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
#include <plushseg/dart_lines.h>
#include <plushseg/seam_curves.h>
#include <plushseg/seam_straightening.h>
#include <plushseg/local_seams.h>
#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>
#include <plushseg/mirror_halves.h>
#include <plushseg/mirror_symmetry.h>
#include <plushseg/outline_teeth.h>
#include <plushseg/internal/cheapest_path.h>
#include <plushseg/patches.h>
#include <plushseg/piece_splitting.h>
#include <plushseg/progress.h>
#include <plushseg/sdf_seams.h>
#include <plushseg/simplification.h>
#include <plushseg/seam_removal.h>
#include <plushseg/skeleton.h>

#include <chrono>
#include <limits>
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
/// non-manifold vertex resolves to its first copy. On make_mirror_symmetric()'s mesh (with its
/// "v:mirror_vertex"), a vertex of the half the mirror image replaced is the vertex nearest
/// its input point, and each chain is followed by its mirror image (after all the chains).
/// \throw Input_error if an index is out of range or its vertex was removed during repair.
PLUSHSEG_DECL std::vector<std::vector<Vertex_index>> working_vertex_chains(
    const Prepared_mesh& prepared, const std::vector<std::vector<std::size_t>>& chains);

/// Stages 1–4 on a prepared mesh: conformal factor and extrema, curvature, skeleton and bone
/// weights, appearance weight, candidate seams, hard seams.
/// \throw Input_error for unusable seam chains or user skeletons; Solver_error if a solve
///        fails (a failing skeletonisation is not an error: it is skipped with a note).
PLUSHSEG_DECL Structural_seams generate_structural_seams(Prepared_mesh& prepared,
                                                  const Structural_seam_options& options = {},
                                                  const Progress_callback& progress = {});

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
PLUSHSEG_DECL Structural_seams transfer_seams(Prepared_mesh& original, const Prepared_mesh& simplified,
                                       const Structural_seams& simplified_seams,
                                       const Structural_seam_options& options = {});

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
PLUSHSEG_DECL Local_seam_result generate_developable_patches(Prepared_mesh& prepared,
                                                      Structural_seams& structural,
                                                      const Developable_patch_options& options = {},
                                                      const Progress_callback& progress = {});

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
PLUSHSEG_DECL Seam_removal_result remove_unneeded_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                 Local_seam_result&& developable,
                                                 const Developable_patch_options& patch_options,
                                                 const Seam_removal_pipeline_options& options = {},
                                                 const Progress_callback& progress = {});

/// Stage 9b after remove_unneeded_seams(): the seams between pieces re-traced between their
/// junctions, by default as the smoothest edge path near each (or the cheapest under W, see
/// Seam_path_objective), where both pieces still pass (see seam_straightening.h), then the
/// teeth of the outlines moved across (`teeth`: see outline_teeth.h; set
/// `teeth.max_sweeps = 0` to keep them), with the same tester and threshold. Updates
/// "e:seam", "v:seam" and "f:patch"; hard seams stay.
PLUSHSEG_DECL Seam_straightening_result straighten_piece_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                        std::vector<Flattened_patch>& pieces,
                                                        const Developable_patch_options& patch_options,
                                                        Seam_straightening_options options = {},
                                                        Outline_teeth_options teeth = {},
                                                        Outline_teeth_result* teeth_result = nullptr);

/// Stage 9d after straighten_piece_seams(): branching pieces cut at their necks where both
/// parts keep the piece's layout, the part cut off given to a neighbour where their union
/// passes (see piece_splitting.h), with the same tester and threshold. Updates "e:seam",
/// "v:seam" and "f:patch"; hard seams stay.
PLUSHSEG_DECL Piece_splitting_result split_branching_pieces(Prepared_mesh& prepared, Structural_seams& structural,
                                                         std::vector<Flattened_patch>& pieces,
                                                         const Developable_patch_options& patch_options,
                                                         Piece_splitting_options options = {});

/// Stage 9e after split_branching_pieces(): the seams between pieces re-traced as smooth
/// curves off the mesh's edges, the working mesh refined along them (seam_curves.h), and every
/// piece flattened again with the same tester and threshold; a piece that no longer passes
/// gives back its curves (or parts of them, Seam_curve_options::part_edges), the one that
/// moved most of its area first, until it passes; on its old outline it keeps its old layout. Hard seams and the seams
/// inside a piece keep their edges. Adds vertices (with "v:input_point" interpolated and no
/// "v:input_index") and faces (with their parent's "f:input_index") to the working mesh;
/// updates "e:seam", "v:seam" and "f:patch". Deterministic for any `threads`.
PLUSHSEG_DECL Seam_curve_result smooth_piece_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                   std::vector<Flattened_patch>& pieces,
                                                   const Developable_patch_options& patch_options,
                                                   const Seam_curve_options& options = {},
                                                   std::size_t threads = 0);

/// Before smooth_piece_seams(): the scraps seam removal left merged into a neighbour, as
/// finalize_flattening() merges them (absorb_small_final_pieces(): whole, with darts, cut anew
/// or shared out, each union passing the test and able to follow its seams), so that the
/// curves are traced along the seams that stay. On the refined mesh the same unions fail more
/// often, on its small corner faces (measured at stop 51: armadillo at 30 cm ended in 144
/// pieces, 49 of them scraps, instead of 154 and 54). Where a seam the merges taken touch
/// then disagrees, the pass is undone and tried again as there
/// (Final_flattening_options::max_absorption_rounds); seams that disagree between pieces no
/// merge touched do not undo it, as they disagreed before. Updates "e:seam", "v:seam" and
/// "f:patch"; Final_flattening_result counts what it merged.
PLUSHSEG_DECL Final_flattening_result absorb_scraps(Prepared_mesh& prepared, Structural_seams& structural,
                                                    std::vector<Flattened_patch>& pieces,
                                                    const Developable_patch_options& patch_options,
                                                    Final_flattening_options options = {});

/// Stage 10 after remove_unneeded_seams(): pieces relaxed, both sides of every seam brought to
/// one length (splitting pieces that cannot follow, see finalize_pieces(), then merging the
/// tiny pieces that leaves where the seams still agree, see absorb_small_final_pieces(),
/// dividing neighbours anew for shape, see reshape_final_pieces(), and moving the teeth left
/// across, see move_final_outline_teeth()), with the same tester and threshold. Updates
/// "e:seam", "v:seam" and "f:patch".
PLUSHSEG_DECL Final_flattening_result finalize_flattening(Prepared_mesh& prepared, Structural_seams& structural,
                                                   std::vector<Flattened_patch>& pieces,
                                                   const Developable_patch_options& patch_options,
                                                   Final_flattening_options options = {});

struct Mirror_pair_merge_options {
  /// A union that fails whole tried again with a centre dart.
  bool centre_darts = true;
  /// After the pairs: the mirror pairs and the pieces their own mirror image beside a piece its
  /// own mirror image joined to it where the union passes and keeps its shape. Measured
  /// (pieces, before → after): triceratops 63 → 59, bear 55 → 51, cow 51 → 49, spot 49 → 44,
  /// scorpion 103 → 101, fish 20 → 18; the others unchanged (docs/measurements.md).
  bool absorb_into_symmetric_pieces = true;
  /// Last: each piece its own mirror image that cannot be cut on the fold (its layout does not
  /// mirror exactly, one half folds over the other, or a deep centre dart leaves a fold shorter
  /// than min_fold_share of the piece along it) is cut in two along the plane, as a pattern
  /// maker adds a centre seam: a mirror pair, drawn once and cut twice, instead of a whole
  /// piece drawn in full. Each half keeps its part of the piece's layout (the other half its
  /// mirror image), where that passes the test.
  bool split_unfoldable = true;
  /// Last too, where finite: each piece its own mirror image that could go on the fold cut in
  /// two along the plane, as above, where that lowers its shape defect, area × (1 − quality)
  /// (Compact_shape), by at least this share of the surface (0.003 is the price of a cut at a
  /// neck, Piece_splitting_options::min_gain). Infinity (the default): none is cut for shape.
  /// The sheet draws a piece on the fold as its half, the very outline each half would have,
  /// so the cut only adds a piece to cut and a centre seam to sew; with 0.003 the twelve
  /// measured models end with 819 pieces instead of 805, at a mean solidity of 0.830 instead
  /// of 0.825 measured on the whole pieces (docs/measurements.md, stop 55).
  double split_gain = std::numeric_limits<double>::infinity();
  /// The shortest fold worth laying on the fabric's fold, as a share of the piece's extent
  /// along it (the sheet refuses shorter folds too).
  double min_fold_share = 0.3;
};

struct Mirror_pair_merge_result {
  std::size_t merged = 0;  ///< pairs joined into one piece
  std::size_t darted = 0;  ///< of those, the ones joined with a centre dart
  std::size_t absorbed = 0;  ///< unions with a piece its own mirror image (Mirror_pair_merge_options)
  std::size_t split = 0;     ///< pieces their own mirror image cut in two, as they could not be folded
  std::size_t split_for_shape = 0;  ///< cut in two as their halves are better shaped (split_gain)
};

/// After mirror_kept_half(): each piece and its mirror image that meet along the mirror plane
/// become one piece, its own mirror image (a head gusset, a belly), where their union is a
/// disc whose fresh layout (LSCM, then ARAP with every seam side pulled to its 3D length, as
/// the final flattening equalises) passes the test and has every side within half the allowed
/// mismatch. A union that fails whole is tried with the plane seam kept from one end of their
/// common run (one path of two edges or more): a centre dart, as symmetric as the piece, the
/// shortest that passes up to three quarters of the run. A pair that meets along several runs
/// (a ring: a collar round a neck) is joined along one of them, the longest first, the others
/// staying seams, whole or with such a dart. The plane stays a seam only where a merge fails. Then each piece that is its own mirror image takes in the mirror pairs and such
/// pieces beside it, the smallest first, where the union passes the same way (one piece, its
/// own mirror image, so one test covers both sides) and keeps its shape (Compact_shape, as
/// seam removal judges merges: well shaped, or no worse than the larger part; scraps of up to
/// `options.small_piece_faces` faces not judged); hard seams off the plane stay. Last, a piece
/// its own mirror image that cannot be cut on the fold, or whose halves are better shaped by
/// more than the price of a piece, is cut in two along the plane
/// (Mirror_pair_merge_options::split_unfoldable, split_gain). Pieces keep their order, a union in its first
/// piece's place. Updates "e:seam", "v:seam", "e:hard_seam"
/// and "f:patch".
PLUSHSEG_DECL Mirror_pair_merge_result merge_mirror_pairs(Prepared_mesh& prepared, std::vector<Flattened_patch>& pieces,
                                                          const Developable_patch_options& patch_options,
                                                          Final_flattening_options options = {},
                                                          const Mirror_pair_merge_options& merge = {});

}  // namespace plushseg

#ifndef PLUSHSEG_SEPARATE_COMPILATION
#include <plushseg/internal/pipeline_impl.h>
#endif
