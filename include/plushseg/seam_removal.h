// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 9 of DESIGN.md: seam removal (paper §3.3). The seam set, over-segmenting and with
// every piece developable, is pruned: a seam segment goes when the piece formed without it
// (two pieces merged, or a dart closed) still passes the developability test. Hard seams are
// never removed.
//
// Two policies, each a template parameter with a written concept (docs/concepts.md):
// - SegmentImportance: how natural a segment looks; the least important goes first.
//   Models: Mean_unnaturalness (default: mean of 1 − W over its edges, DESIGN.md) and
//   Total_unnaturalness (the sum, not divided by the edge count).
// - RemovalStrategy: the order in which removals are tried. Models: Greedy_removal (the
//   paper's: least important segment first), Smallest_first_removal (the smallest piece
//   merges first, which leaves fewer pieces; then the greedy pass) and Compact_first_removal
//   (default: the merges that keep shapes best first; then the greedy pass).
// A merge passes when its piece passes the developability test and the shape defect it adds
// (piece_shape.h; a PieceShapePolicy is the third policy) stays within a budget: developable
// pieces grow arms and hooks around their neighbours otherwise. Every strategy ends by
// absorbing scraps (tiny pieces, or pieces under 0.5 % of the surface) wherever that passes.
#pragma once

#include <plushseg/developability.h>
#include <plushseg/internal/edge_paths.h>
#include <plushseg/internal/parallel.h>
#include <plushseg/internal/seam_overlay.h>
#include <plushseg/internal/speculation.h>
#include <plushseg/internal/union_find.h>
#include <plushseg/local_seams.h>
#include <plushseg/patches.h>
#include <plushseg/piece_shape.h>
#include <plushseg/progress.h>
#include <plushseg/seam_graph.h>

#include <algorithm>
#include <array>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <shared_mutex>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

namespace plushseg {

using Edge_weight_map = Surface_mesh::Property_map<Edge_index, double>;

/// Importance of a segment: the mean of (1 − W) over its edges. W is low where a seam looks
/// natural, so a natural segment is important and stays; dividing by the edge count keeps
/// short segments from always being the least important (paper §3.3).
struct Mean_unnaturalness {
  static constexpr const char* name = "mean";
  double operator()(const Surface_mesh& mesh, const std::vector<Halfedge_index>& halfedges,
                    Edge_weight_map weights) const {
    double sum = 0;
    for (Halfedge_index h : halfedges) sum += 1 - weights[mesh.edge(h)];
    return halfedges.empty() ? 0.0 : sum / static_cast<double>(halfedges.size());
  }
};

/// Importance as the sum of (1 − W): long segments are kept before short ones.
struct Total_unnaturalness {
  static constexpr const char* name = "total";
  double operator()(const Surface_mesh& mesh, const std::vector<Halfedge_index>& halfedges,
                    Edge_weight_map weights) const {
    double sum = 0;
    for (Halfedge_index h : halfedges) sum += 1 - weights[mesh.edge(h)];
    return sum;
  }
};

template <class T, class = void>
struct is_segment_importance : std::false_type {};
template <class T>
struct is_segment_importance<
    T, std::enable_if_t<std::is_convertible_v<
           decltype(std::declval<const T&>()(std::declval<const Surface_mesh&>(),
                                             std::declval<const std::vector<Halfedge_index>&>(),
                                             std::declval<Edge_weight_map>())),
           double>>> : std::true_type {};
template <class T>
inline constexpr bool is_segment_importance_v = is_segment_importance<T>::value;

struct Seam_removal_options {
  Developability_options test;
  /// Pieces with fewer faces are merged into a neighbour at the end wherever that passes.
  std::size_t small_piece_faces = 10;
  /// So are pieces under this share of the surface's area: scraps nobody wants to cut.
  double small_piece_area = 0.005;
  /// And pieces narrower than this (piece_width(), in the layouts' units; 0: any width): on the
  /// sheet, twice the seam allowance, or the allowances of the two sides meet.
  double min_piece_width = 0;
  /// What shape may cost. A piece's shape defect is its area times 1 − its shape quality
  /// (PieceShapePolicy); a merge that raises the pieces' total defect by more than this share of
  /// the surface's area is refused, however developable (a merge that absorbs a scrap costs
  /// little: its area is small; one that gives a large piece an arm or a hook costs much).
  /// Infinity: no budget (the shape policy's floor still applies; with Any_shape, shape is not
  /// weighed at all, as in the paper). Measured with the whole pipeline
  /// (pieces, area-weighted solidity): 0.002 gave bear 89 / 0.82, triceratops 110 / 0.62;
  /// 0.005: 75 / 0.79, 81 / 0.57; 0.01: 43 / 0.67, 73 / 0.50; without the budget 44 / 0.55.
  double shape_budget = 0.01;
  /// Worker threads for evaluating candidate merges (0: all). Results do not depend on it.
  std::size_t threads = 0;
  /// A merge that fails with δ above this many times h is remembered, and any later merge
  /// whose piece contains that one (as much or less cut) is refused without a flattening: a
  /// flattening of the larger piece, restricted to those faces, would be one of the smaller
  /// piece. The margin keeps near misses, which another start might pass, open. 0: never.
  double contained_failure_margin = 2.0;
  /// A scrap that no neighbour can absorb is cut anew with one of them: their union, which
  /// fails, cut in two across its layout as local seams cut (internal::peel_patch()), where
  /// both parts pass and neither is a scrap. The pieces stay as many; the scrap is gone.
  bool recut_scraps = true;
  /// A scrap that no neighbour can absorb as it is may be absorbed with darts: the union,
  /// which fails, slit from its outline into the cone points the merge put inside it
  /// (internal::dart_patch()), up to this many darts (0: none). Tried after dissolve_scraps and
  /// before recut_scraps, as it leaves one piece fewer. Measured with the whole pipeline
  /// (pieces, triceratops / dino / cow): 0 darts 73 / 89 / 71, 1: 76 / 89 / 69, 2: 68 / 84 / 66.
  std::size_t scrap_darts = 2;
  /// Whether those darts are tried on the merges across one of several runs of seam that a
  /// scrap shares with a neighbour too (the union across all of them is no disc). Off here, on
  /// in the final absorption (Final_flattening_options::scrap_darts_across_runs): there the
  /// nine models at 30 cm end with 599 pieces and 28 scraps instead of 611 and 38; in seam
  /// removal as well, with 605 and 27, but spot's darted scrap leaves a piece whose seams
  /// cannot be equalised and is split, 55 → 60 pieces.
  bool scrap_darts_across_runs = false;
  /// A merge of two pieces (compact and smallest strategies) that fails may still pass with
  /// darts: the union slit from its outline into the cone points the merge put inside it
  /// (internal::dart_patch()), up to this many darts (0: none), where the darted piece's shape
  /// passes as a merge's must (shape budget, floor). Tried at the merge's turn, only where the
  /// union fails by at most `merge_dart_margin` × h (two darts seldom relieve more). It leaves
  /// fewer pieces at a higher outline ratio. Measured with the whole pipeline on the nine toys
  /// (pieces, scraps, mean solidity, mean outline ratio, seam length / √area), neck gain 0.005
  /// (Piece_splitting_options::min_gain): none 583, 64, 0.800, 1.228, 22.08; 2 darts within
  /// 2 h 538, 54, 0.800, 1.249, 21.56 (dino 75 → 66 pieces, its scraps 23 → 12). With the
  /// neck gain at 0.003, the default, 2 darts within 1.5 h: 594, 49, 0.816, 1.214, 22.01,
  /// against 624, 63, 0.814, 1.212, 22.40 without; within 2 h 601, 60, 0.816, 1.209, 22.03;
  /// within 1.2 h 611, 66, 0.815, 1.217.
  std::size_t merge_darts = 2;
  double merge_dart_margin = 1.5;
  /// A scrap that no neighbour can absorb as it is may be shared out among its neighbours,
  /// each face to the nearest (Removal_state::dissolve()), where each grown neighbour passes.
  /// Tried first of the three. Measured so (without darts): 78 / 91 / 72 pieces without, 73 /
  /// 89 / 71 with it.
  bool dissolve_scraps = true;
  /// A scrap's union with a neighbour that is within h but whose layout's outline crosses
  /// itself where the sides of a dart (the neighbour's, or the scrap's) cross, is tried again
  /// with those darts sewn shut: a dart whose sides cross opens nothing.
  bool close_crossing_darts = true;
  /// Rounds in which neighbours are divided anew where that leaves better shapes, after the
  /// strategy and before the scraps are absorbed (internal::reshape_neighbour_pairs(),
  /// Removal_state::reshape(); 0: none). Measured on the seven bundled toys and two kept back
  /// (mean solidity, mean outline ratio, total pieces, total seam length / √area): none 0.746,
  /// 1.273, 677, 214.2; 6 rounds 0.765, 1.263, 678, 211.6 (bear 0.775 → 0.816, spot 0.782 →
  /// 0.830); seam removal on bear 0.24 → 0.55 s.
  std::size_t reshape_rounds = 6;
  /// Only pairs where one of the two pieces' shape quality (PieceShapePolicy::quality()) is at
  /// most this are tried: reshaping every pair gave a mean solidity of 0.770 for 0.76 s of
  /// removal on bear.
  double reshape_quality = 0.7;
  /// A pair is divided anew when that lowers the two pieces' total shape defect by at least
  /// this share of the surface's area (0.0005 gave 0.004 less mean solidity).
  double reshape_gain = 0.0002;
  /// Chords tried per pair, the most promising first (each two flattenings at most; 2 gave
  /// 0.002 less mean solidity).
  std::size_t reshape_chords = 4;
  /// Once pairs were reshaped, the greedy pass runs again on the seams of the pieces that
  /// changed, and the reshaping after it: redrawn pieces often merge where they could not
  /// (nine toys: 11 pieces fewer, seam length 211.6 → 210.4, mean solidity 0.765 → 0.763), but
  /// it doubles removal's time on bear again.
  bool remove_after_reshape = false;
};

/// What keeps a scrap on the sheet: what stopped its union with the neighbour that came
/// nearest to taking it whole (absorb_small_pieces()).
enum class Scrap_obstacle {
  area_change,    ///< every union's δ is over h (Scrap_left::delta: the lowest, or a lower bound)
  self_overlap,   ///< a union within h whose layout's outline crosses or touches itself
  flipped_faces,  ///< a union within h whose layout flips a face
  tester_rule,    ///< a union within h that the tester refuses for a rule of its own
  shape,          ///< a union that passes but is refused for its shape (a narrow piece's rule)
  seam_lengths,   ///< a union that passes but whose seam sides equalising cannot pull to length
  no_union        ///< no neighbour whose union with it is a disc (or only hard seams between)
};

/// The name report.json gives an obstacle ("area change", "self-overlap", ...).
inline const char* obstacle_name(Scrap_obstacle o) {
  switch (o) {
    case Scrap_obstacle::area_change: return "area change";
    case Scrap_obstacle::self_overlap: return "self-overlap";
    case Scrap_obstacle::flipped_faces: return "flipped faces";
    case Scrap_obstacle::tester_rule: return "tester's rule";
    case Scrap_obstacle::shape: return "shape";
    case Scrap_obstacle::seam_lengths: return "seam lengths";
    case Scrap_obstacle::no_union: return "no union";
  }
  return "";
}

/// A scrap (or narrow piece) still there after absorb_small_pieces(), by its faces, and its
/// nearest union: what stopped it, its δ, and a face of that neighbour along their seam.
struct Scrap_left {
  std::vector<Face_index> faces;
  Scrap_obstacle obstacle = Scrap_obstacle::no_union;
  /// The nearest union's δ; infinity where none was flattened (no union, or seam lengths
  /// judged in an earlier pass).
  double delta = std::numeric_limits<double>::infinity();
  Face_index neighbour_face;  ///< null_face() with no union
};

struct Seam_removal_result {
  std::vector<Flattened_patch> pieces;
  /// The scraps the last absorption left, each with what stopped it (absorb_small_pieces()).
  std::vector<Scrap_left> scraps_left;
  std::size_t segments_before = 0;
  std::size_t segments_after = 0;
  std::size_t hard_segments = 0;
  std::size_t tests = 0;             ///< flattenings run
  std::size_t rejected_early = 0;    ///< merges refused by the bound before any view was built
  std::size_t rejected_containing_failure = 0;  ///< refused as containing a failed piece, not tested
  std::size_t refused_for_shape = 0;  ///< refused for shape (tested or predicted)
  double shape_budget = 0;          ///< as used (Seam_removal_options::shape_budget)
  double min_solidity = 0, max_outline_ratio = 0;  ///< the shape policy's floor, when it has one
  std::size_t removed_segments = 0;  ///< removals that passed, in any pass
  std::size_t absorbed_small = 0;    ///< scraps merged into a neighbour at the end
  std::size_t recut_small = 0;       ///< scraps cut anew with a neighbour (recut_scraps)
  std::size_t darted_small = 0;      ///< scraps absorbed with darts (scrap_darts)
  std::size_t darted_merges = 0;     ///< merges that passed with darts (merge_darts)
  std::size_t dissolved_small = 0;   ///< scraps shared out among neighbours (dissolve_scraps)
  /// Scraps' unions that passed once crossing darts were sewn shut (close_crossing_darts),
  /// whether or not the union taken was one.
  std::size_t closed_dart_unions = 0;
  std::size_t reshaped_pairs = 0;    ///< neighbours divided anew for shape (reshape_rounds)
  std::string strategy;
};

/// A seam segment between junctions (seam_graph.h), split further where hard and removable
/// edges meet, with its importance and the pieces on its two sides.
struct Removal_segment {
  std::vector<Halfedge_index> halfedges;
  std::vector<Edge_index> edges;  // sorted
  double importance = 0;
  double length = 0;
  bool hard = false;
  int piece_a = -1, piece_b = -1;  // the pieces on its two sides (equal for a dart)
};

/// What a removal would give: whether the piece formed without those seams passes, its δ (or
/// the bound that rejected it early), and the piece with its flattening when it passes.
struct Removal_evaluation {
  bool passes = false;
  bool early_reject = false;
  bool contains_failure = false;  ///< refused as containing a piece known to fail
  double delta = 0;
  std::size_t failures_known = 0;  ///< Removal_state::failures_known() when it was evaluated
  std::size_t failures_forgotten = 0;  ///< how often the failures learnt had been set aside then
  bool outdated = false;  ///< not evaluated: a or b had changed when a job ahead started it
  std::size_t applied_before = 0;  ///< merges applied before it was evaluated
  std::size_t version_a = 0, version_b = 0;  ///< the pieces' versions it was evaluated on
  bool flattened = false;      ///< the tester ran (not refused by a bound, a known failure or the shape)
  bool shape_refused = false;  ///< refused by the shape budget (Seam_removal_options::shape_budget)
  Piece_shape shape;      ///< the piece's shape: on its flattening, or predicted when refused untested
  double defect_change = 0;  ///< what the merge adds to the pieces' total shape defect
  std::vector<Edge_index> darts;  ///< sorted: seams the merge adds (evaluate_with_darts())
  std::size_t dart_tests = 0;     ///< flattenings evaluate_with_darts() ran
  bool with_darts = false;        ///< made by evaluate_with_darts()
  /// With a cold retry that failed: its result, from which darts and recuts start
  /// (evaluate_with_darts(), recut()).
  Developability_result cold_failure;
  /// Without a cold retry, when asked for (evaluate_in_versions(), `keep_failure`): the failed
  /// test's result, from which merge darts start.
  Developability_result failure;
  Flattened_patch piece;  // filled when it passes
};

/// What cutting two neighbours anew would give (Removal_state::recut(), Removal_state::
/// reshape()): their union without the seams between them, cut in two again, both parts
/// passing and neither a scrap.
struct Recut_evaluation {
  bool passes = false;
  std::vector<Edge_index> removed;  ///< sorted: the seams between the two pieces
  std::vector<Edge_index> cut;      ///< sorted: the new seam
  std::array<Flattened_patch, 2> parts;  ///< by their lowest face
  std::array<Piece_shape, 2> shapes;
  double defect = 0;  ///< the parts' total shape defect
  double delta = 0;   ///< the larger of the parts' δ
  std::size_t tests = 0;
};

/// What dissolving a scrap into its neighbours would give (Removal_state::dissolve()): each of
/// its faces given to the nearest neighbour, every neighbour that grows passing the test.
struct Dissolve_evaluation {
  bool passes = false;
  std::vector<Edge_index> removed;  ///< sorted: seams that go
  std::vector<Edge_index> added;    ///< sorted: seams that come, between neighbours, inside the scrap
  std::vector<int> grown;           ///< the neighbours that grow
  std::vector<Flattened_patch> pieces;  ///< their new flattenings, in that order
  std::vector<Piece_shape> shapes;      ///< and shapes
  double defect_change = 0;  ///< what it adds to the pieces' total shape defect
  double delta = 0;          ///< the largest δ of the grown pieces
  std::size_t tests = 0;
};

/// The state a removal strategy works on: the pieces (each a disc with a passing flattening),
/// the seams, and the operations a strategy composes. Strategies see the seams only through
/// segments(); they decide the order in which evaluate() is tried and apply() what passes.
/// evaluate() is const and may be called from several threads at once, also while one thread
/// calls apply() or learn_failure(): it reads the state under a shared lock, then flattens
/// without it; still_valid() says whether the result is what evaluating now would give.
///
/// Every piece's shape (ShapePolicy, a model of PieceShapePolicy) is measured on its layout;
/// evaluate() refuses a developable merge whose shape defect change (defect_change()) exceeds
/// Seam_removal_options::shape_budget.
///
/// \pre `tester` outlives the state (it is held by reference).
template <class Tester, class ShapePolicy = Compact_shape>
class Removal_state {
  PLUSHSEG_REQUIRE_PIECE_SHAPE_POLICY(ShapePolicy);

 public:
  using tester_type = Tester;
  using shape_policy_type = ShapePolicy;

  Removal_state(const Surface_mesh& mesh, Seam_edge_map seams, Seam_vertex_map seam_vertices,
                Surface_mesh::Property_map<Edge_index, bool> hard, Edge_weight_map weights,
                std::vector<Flattened_patch> pieces, const Tester& tester,
                const Seam_removal_options& options, const ShapePolicy& shape_policy = {})
      : mesh_(mesh), seams_(seams), seam_vertices_(seam_vertices), hard_(hard), weights_(weights),
        tester_(tester), options_(options), shape_policy_(shape_policy), face_piece_(mesh.number_of_faces(), -1),
        touched_at_(mesh.number_of_vertices(), 0) {
    for (Flattened_patch& p : pieces) add_piece(std::move(p));
    for (const Flattened_patch& p : pieces_) total_area_ += p.area;
    for (Edge_index e : mesh.edges())
      if (seams[e]) seam_edges_.push_back(e);
  }

  template <class Importance>
  std::vector<Removal_segment> segments(const Importance& importance) const {
    std::vector<Removal_segment> out;
    for (const auto& s : extract_seam_segments(mesh_, seams_, seam_edges_)) {
      // Split at changes between hard and removable edges.
      Removal_segment current;
      auto flush = [&] {
        if (current.halfedges.empty()) return;
        current.importance = importance(mesh_, current.halfedges, weights_);
        std::sort(current.edges.begin(), current.edges.end());
        const Halfedge_index h = current.halfedges.front();
        auto piece_on = [&](Halfedge_index g) { return mesh_.is_border(g) ? -1 : face_piece_[mesh_.face(g)]; };
        current.piece_a = piece_on(h);
        current.piece_b = piece_on(mesh_.opposite(h));
        // A mesh border is a cut that cannot be sewn shut.
        if (current.piece_a < 0 || current.piece_b < 0) current.hard = true;
        out.push_back(std::move(current));
        current = Removal_segment();
      };
      const auto sides = [&](Halfedge_index g) {
        const Halfedge_index o = mesh_.opposite(g);
        return std::pair(mesh_.is_border(g) ? -1 : face_piece_[mesh_.face(g)],
                         mesh_.is_border(o) ? -1 : face_piece_[mesh_.face(o)]);
      };
      for (Halfedge_index h : s.halfedges) {
        const bool hard = hard_[mesh_.edge(h)];
        // Also where the pieces on either side change: a segment can pass a border vertex, or
        // a vertex where pieces touch only at a corner, without meeting another seam.
        if (!current.halfedges.empty() && (hard != current.hard || sides(h) != sides(current.halfedges.front())))
          flush();
        current.hard = hard;
        current.halfedges.push_back(h);
        current.edges.push_back(mesh_.edge(h));
        current.length += edge_length(mesh_.edge(h));
      }
      flush();
    }
    return out;
  }

  /// What the shape of a merge of a and b is held to, read from the state (under the lock):
  /// a piece whose shape is not acceptable (an arm, a hook) is refused unless it is no worse
  /// than the larger of the two. A scrap's merge too: absorb_small_pieces() takes in the
  /// scraps left once the merges are done, shape aside, into pieces grown by then, where a
  /// scrap adds a tooth at most. Let through here (as it was until stop 53), two scraps' spiky
  /// union went on growing, each merge no worse than its larger part: on cow, 102 of the 106
  /// merges that made a piece beyond the floor were a scrap's, and the surface in pieces of
  /// solidity under 0.6 was 11 %, now 6 % (docs/measurements.md).
  struct Shape_rule {
    double larger_quality = 0;
  };
  Shape_rule shape_rule(int a, int b) const {
    const int larger = a == b || pieces_[a].area >= pieces_[b].area ? a : b;
    return {shape_policy_.quality(shape_[larger])};
  }
  /// Whether a merged piece of `shape`, which adds `change` to the pieces' total shape defect,
  /// is refused for shape: over `allowed`, or not acceptable as `rule` says.
  bool refuses_shape(const Shape_rule& rule, const Piece_shape& shape, double change, double allowed) const {
    return change > allowed ||
           (!shape_policy_.acceptable(shape) && shape_policy_.quality(shape) < rule.larger_quality - 0.01);
  }

  // The piece formed by removing `edges` (all between pieces a and b, or inside a if a == b).
  /// `cold_retry`: when the warm-started test fails, test once more from the tester's own
  /// start (it sometimes lands in a better layout; worth it where few merges remain); such a
  /// last try also ignores the failures learnt (learn_failure()) and the shape budget.
  Removal_evaluation evaluate(std::vector<Edge_index> edges, int a, int b, bool cold_retry = false) const {
    return evaluate_in_versions(std::move(edges), a, b, nullptr, cold_retry);
  }
  /// evaluate(), for an evaluation started ahead of its turn: if a or b is no longer in the
  /// version given (`versions`: a's, then b's), nothing is evaluated and the result is
  /// `outdated`. `keep_failure`: a failed test's result stays in the evaluation's `failure`.
  Removal_evaluation evaluate_in_versions(std::vector<Edge_index> edges, int a, int b,
                                          const std::pair<std::size_t, std::size_t>* versions,
                                          bool cold_retry = false, bool keep_failure = false) const {
    Removal_evaluation ev;
    std::sort(edges.begin(), edges.end());
    // What is read from the state, under the lock; the flattening after it reads none.
    std::shared_lock<std::shared_mutex> lock(mutex_);
    if (versions && (!alive_[a] || !alive_[b] || *versions != std::pair(version_[a], version_[b]))) {
      ev.outdated = true;
      return ev;
    }
    ev.failures_known = failures_.size();
    ev.failures_forgotten = failures_forgotten_;
    ev.applied_before = applied_;
    ev.version_a = version_[a];
    ev.version_b = version_[b];
    if (!cold_retry && contains_failed_piece(edges, a, b)) {
      ev.contains_failure = true;
      return ev;
    }
    const Flattened_patch& pa = pieces_[a];
    double removed_length = 0;
    for (Edge_index e : edges) removed_length += edge_length(e);
    // The bound first, from the pieces' own totals (a dart's two sides both leave the outline).
    const double area = pa.area + (a != b ? pieces_[b].area : 0.0);
    const double perimeter = perimeter_[a] + (a != b ? perimeter_[b] : 0.0) - 2 * removed_length;
    if (options_.test.measure == Area_measure::absolute && area > 0) {
      const double bound = 1 - perimeter * perimeter / (4 * M_PI * area);
      if (bound > Tester::bound_factor * options_.test.threshold) {
        ev.early_reject = true;
        ev.delta = bound;
        return ev;
      }
    }
    std::vector<Face_index> faces = faces_of(a, b);
    const Patch_view view = view_without(edges, faces);
    if (!view.is_disc()) return ev;
    Developability_result r;
    // The shape budget, in area: what the merge may add to the pieces' total shape defect.
    const bool weigh_shape = !cold_retry && a != b;
    const double budget = options_.shape_budget * total_area_;
    const double defect_before = defect(a) + (a != b ? defect(b) : 0.0);
    auto defect_after = [&](const Piece_shape& shape) { return area * (1 - shape_policy_.quality(shape)); };
    const Shape_rule rule = shape_rule(a, b);
    auto shape_refused = [&](const Piece_shape& shape, double change, double allowed) {
      return refuses_shape(rule, shape, change, allowed);
    };
    if constexpr (supports_warm_start<Tester>::value) {
      std::vector<Eigen::Vector2d> start = warm_start(view, a, b);
      lock.unlock();
      if (weigh_shape) {
        // The two layouts side by side already show the merged piece's shape; flattening
        // changes it little, so a merge far over the budget is not worth a test.
        ev.shape = shape_policy_(view, start);
        ev.defect_change = defect_after(ev.shape) - defect_before;
        if (shape_refused(ev.shape, ev.defect_change, 2 * budget)) {
          ev.shape_refused = true;
          return ev;
        }
      }
      r = tester_(view, options_.test, std::move(start));
      if (!r.passes && cold_retry) r = tester_(view, options_.test);
    } else {
      lock.unlock();
      r = tester_(view, options_.test);
    }
    ev.flattened = true;
    ev.delta = r.delta;
    ev.passes = r.passes;
    if (!r.passes) {
      if (cold_retry) ev.cold_failure = std::move(r);
      else if (keep_failure) ev.failure = std::move(r);
      return ev;
    }
    ev.shape = shape_policy_(view, r.uv);
    ev.defect_change = defect_after(ev.shape) - defect_before;
    if (weigh_shape && shape_refused(ev.shape, ev.defect_change, budget)) {
      ev.passes = false;
      ev.shape_refused = true;
      return ev;
    }
    ev.piece = make_flattened_patch(view, std::move(faces), std::move(r), area);
    return ev;
  }

  /// The pieces a and b (a ≠ b) merged across `edges` where their union fails the test, with
  /// darts (internal::dart_patch(), up to `local.max_darts`): slits from the outline into the
  /// cone points the merge put inside. Passes when the union with its darts passes and, with
  /// `weigh_shape`, its shape passes as a merge's must (refuses_shape(), the shape budget; for
  /// scraps, which are worse left on the sheet, it is not weighed). The darts come in the
  /// evaluation's `darts`. `whole`, when it is the union's failed test (Removal_evaluation::
  /// cold_failure or failure), spares that test. Thread-safe as evaluate() is, but holds the
  /// shared lock throughout.
  Removal_evaluation evaluate_with_darts(std::vector<Edge_index> edges, int a, int b, const Local_seam_options& local,
                                         Developability_result whole = {}, bool weigh_shape = false) const {
    Removal_evaluation ev;
    ev.with_darts = true;
    std::sort(edges.begin(), edges.end());
    std::shared_lock<std::shared_mutex> lock(mutex_);
    ev.failures_known = failures_.size();
    ev.failures_forgotten = failures_forgotten_;
    ev.applied_before = applied_;
    ev.version_a = version_[a];
    ev.version_b = version_[b];
    std::vector<Face_index> faces = faces_of(a, b);
    const Patch_view view = view_without(edges, faces);
    if (!view.is_disc() || local.max_darts == 0) return ev;
    if (whole.passes || whole.face_area_change.size() != view.number_of_faces()) {
      whole = tester_(view, options_.test);
      ev.dart_tests = 1;
    }
    ev.flattened = true;
    ev.delta = whole.delta;
    if (whole.passes) return ev;  // evaluate() with its cold retry takes it without darts
    const internal::Seam_edge_overlay<> without{seams_, &edges};
    internal::Tested_split split = internal::dart_patch(mesh_, without, faces, std::move(whole), tester_, local);
    ev.dart_tests += split.tests;
    if (split.cut.empty() || split.passed.size() != 1) return ev;
    const std::vector<Edge_index> none;
    const internal::Seam_edge_overlay<internal::Seam_edge_overlay<>> dart_seams{without, &none, &split.cut};
    const internal::Seam_vertices_of<decltype(dart_seams)> dart_vertices{&mesh_, dart_seams};
    const Patch_view darted(mesh_, dart_seams, dart_vertices, split.passed.front().faces);
    ev.passes = true;
    ev.delta = split.passed.front().delta;
    ev.shape = shape_policy_(darted, split.passed.front().uv);
    ev.defect_change = defect_change(a, b, ev.shape);
    if (weigh_shape && refuses_shape(shape_rule(a, b), ev.shape, ev.defect_change, options_.shape_budget * total_area_)) {
      ev.passes = false;
      ev.shape_refused = true;
      return ev;
    }
    ev.darts = std::move(split.cut);
    ev.piece = std::move(split.passed.front());
    return ev;
  }

  /// The patch that merging a and b across `edges` would make (a alone, `edges` inside it, if
  /// a == b): the view an evaluation of that merge flattened, whose wedges its piece's
  /// layout is indexed by.
  Patch_view merged_view(std::vector<Edge_index> edges, int a, int b) const {
    std::sort(edges.begin(), edges.end());
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return view_without(edges, faces_of(a, b));
  }

  // Applies a passing evaluation: the seams go, b (if different) joins a, the darts come.
  void apply(const std::vector<Edge_index>& edges, int a, int b, Removal_evaluation&& ev) {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    ++applied_;
    // The seams at these vertices change: so do the junctions of every piece there.
    for (const auto* list : {&edges, &std::as_const(ev.darts)})
      for (Edge_index e : *list)
        for (int k = 0; k < 2; ++k) touched_at_[mesh_.vertex(e, k)] = applied_;
    for (Edge_index e : edges) set_seam(mesh_, seams_, seam_vertices_, e, false);
    seam_edges_.erase(std::remove_if(seam_edges_.begin(), seam_edges_.end(),
                                     [&](Edge_index e) { return !seams_[e]; }),
                      seam_edges_.end());
    if (!ev.darts.empty()) {
      for (Edge_index e : ev.darts) set_seam(mesh_, seams_, seam_vertices_, e, true);
      seam_edges_.insert(seam_edges_.end(), ev.darts.begin(), ev.darts.end());
      std::sort(seam_edges_.begin(), seam_edges_.end());  // in the mesh's order, as built
      // A failure learnt proves something only while pieces are as cut as before. An
      // evaluation made before may have been refused by one: it is no longer what evaluating
      // now would give (still_valid()).
      for (auto& list : failures_of_piece_) list.clear();
      ++failures_forgotten_;
    }
    if (a != b) {
      for (Face_index f : pieces_[b].faces) face_piece_[f] = a;
      pieces_[b] = Flattened_patch();
      alive_[b] = 0;
      // A failure is filed under the piece holding its first face.
      failures_of_piece_[a].insert(failures_of_piece_[a].end(), failures_of_piece_[b].begin(),
                                   failures_of_piece_[b].end());
      failures_of_piece_[b].clear();
    }
    pieces_[a] = std::move(ev.piece);
    shape_[a] = ev.shape;  // measured on the piece's flattening
    perimeter_[a] = perimeter_of(pieces_[a]);
    ++version_[a];
  }

  /// The pieces a and b (a ≠ b) cut anew: their union without `edges` (the seams between
  /// them), which fails the test, cut in two across its layout (internal::peel_patch(), with
  /// `local`), the part that the cut leaves untested tested too. It passes when both parts pass
  /// and each has at least small_piece_faces faces, small_piece_area of the surface and
  /// min_piece_width; a union too small for two such parts is not tested. `whole`, when it is
  /// the union's failed test from a cold start (Removal_evaluation::cold_failure), spares that
  /// test. Thread-safe as evaluate() is, but holds the shared lock throughout.
  Recut_evaluation recut(std::vector<Edge_index> edges, int a, int b, const Local_seam_options& local,
                         Developability_result whole = {}) const {
    Recut_evaluation out;
    std::sort(edges.begin(), edges.end());
    std::shared_lock<std::shared_mutex> lock(mutex_);
    if (pieces_[a].faces.size() + pieces_[b].faces.size() < 2 * options_.small_piece_faces ||
        pieces_[a].area + pieces_[b].area < 2 * options_.small_piece_area * total_area_)
      return out;
    const Patch_view view = view_without(edges, faces_of(a, b));
    if (!view.is_disc()) return out;
    if (whole.passes || whole.uv.size() != view.number_of_wedges()) {
      whole = tester_(view, options_.test);
      ++out.tests;
    }
    if (whole.passes || whole.uv.size() != view.number_of_wedges()) return out;
    const internal::Seam_edge_overlay<> without{seams_, &edges};
    internal::Tested_split split = internal::peel_patch(mesh_, without, view, whole.uv, tester_, local);
    out.tests += split.tests;
    if (split.cut.empty() || split.passed.empty()) return out;
    const std::vector<Edge_index> none;
    const internal::Seam_edge_overlay<internal::Seam_edge_overlay<>> cut_seams{without, &none, &split.cut};
    const internal::Seam_vertices_of<decltype(cut_seams)> cut_vertices{&mesh_, cut_seams};
    if (split.passed.size() == 1) {  // a peeled part passed: the rest must pass too
      const std::vector<Face_index>& peeled = split.passed.front().faces;  // sorted
      std::vector<Face_index> rest;
      for (Face_index f : view.faces())
        if (!std::binary_search(peeled.begin(), peeled.end(), f)) rest.push_back(f);
      std::sort(rest.begin(), rest.end());
      if (!Patch_view(mesh_, cut_seams, cut_vertices, rest).is_disc()) return out;
      Flattened_patch piece;
      if (!internal::test_with_cut(mesh_, without, split.cut, std::move(rest), tester_, options_.test, nullptr,
                                   piece, out.tests))
        return out;
      split.passed.push_back(std::move(piece));
    }
    if (split.passed.size() != 2) return out;
    accept_parts(std::move(edges), std::move(split.cut), std::move(split.passed), out);
    return out;
  }

  /// The pieces a and b (a ≠ b) divided anew along a chord of their joined layout (b's
  /// flattening moved onto a's along the seam they share, as for a merge's warm start), where
  /// that promises better shapes. The chords run between corners of the union's outline: its
  /// junctions with two other seams, and the two ends of the seam between a and b. The pieces
  /// around therefore keep every seam side whole, as their flattenings hold it. Each chord is
  /// scored by the shapes of the two polygons it cuts the outline into; the `reshape_chords`
  /// best that leave each part at least half the smaller piece's area, lower the two pieces'
  /// shape defect by at least `min_gain` and are no longer than the seam between a and b are
  /// traced along the mesh's edges (internal::hug_line_between()), scored again on the faces
  /// and tested, both parts from a cold start. Passes as recut() does. Two flattenings per
  /// chord at most; thread-safe as evaluate() is.
  Recut_evaluation reshape(std::vector<Edge_index> edges, int a, int b, double min_gain) const {
    Recut_evaluation out;
    std::sort(edges.begin(), edges.end());
    std::shared_lock<std::shared_mutex> lock(mutex_);
    const Patch_view view = view_without(edges, faces_of(a, b));
    if (!view.is_disc()) return out;
    const std::vector<Eigen::Vector2d> layout = warm_start(view, a, b);
    const internal::Layout_frame frame(view, layout);
    double removed_length = 0;
    for (Edge_index e : edges) removed_length += edge_length(e);
    const double area_3d = pieces_[a].area + pieces_[b].area;
    const double wanted = defect(a) + defect(b) - min_gain;
    const std::size_t min_part = std::min(pieces_[a].faces.size(), pieces_[b].faces.size()) / 2 + 1;
    // The parts' total shape defect on the joined layout (scaled to 3D area); infinity when the
    // cut does not leave two discs of min_part faces.
    auto predicted_defect = [&](const std::vector<Edge_index>& cut) {
      if (cut.empty() || !internal::splits_into_two_discs(view, cut, min_part))
        return std::numeric_limits<double>::infinity();
      const std::vector<std::vector<int>> parts = internal::parts_after_cut(view, cut);
      std::vector<char> first(view.number_of_faces(), 0), second(view.number_of_faces(), 0);
      for (int f : parts[0]) first[static_cast<std::size_t>(f)] = 1;
      for (int f : parts[1]) second[static_cast<std::size_t>(f)] = 1;
      const Piece_shape x = internal::part_shape(view, layout, first), y = internal::part_shape(view, layout, second);
      return area_3d / std::max(x.area + y.area, 1e-300) *
             (x.area * (1 - shape_policy_.quality(x)) + y.area * (1 - shape_policy_.quality(y)));
    };
    auto length_of = [&](const std::vector<Edge_index>& cut) {
      double length = 0;
      for (Edge_index e : cut) length += edge_length(e);
      return length;
    };
    // Tests both parts of `cut` from a cold start (the joined layout folds the two pieces
    // onto each other); fills `out` when both pass. The part that grew most beyond the piece
    // it mostly was is tested first: it is the one likely to fail.
    const internal::Seam_edge_overlay<> without{seams_, &edges};
    auto test_parts = [&](std::vector<Edge_index> cut) {
      std::vector<std::vector<int>> part_faces = internal::parts_after_cut(view, cut);
      auto growth = [&](const std::vector<int>& part) {
        double from_a = 0, from_b = 0;
        for (int f : part) (face_piece_[view.faces()[static_cast<std::size_t>(f)]] == a ? from_a : from_b) += frame.area[f];
        return from_a >= from_b ? from_b : from_a;  // what it took from the other piece
      };
      if (part_faces.size() == 2 && growth(part_faces[1]) > growth(part_faces[0])) std::swap(part_faces[0], part_faces[1]);
      std::vector<Flattened_patch> parts;
      for (const std::vector<int>& part : part_faces) {
        std::vector<Face_index> faces;
        for (int f : part) faces.push_back(view.faces()[static_cast<std::size_t>(f)]);
        std::sort(faces.begin(), faces.end());
        Flattened_patch piece;
        if (!internal::test_with_cut(mesh_, without, cut, std::move(faces), tester_, options_.test, nullptr, piece,
                                     out.tests))
          return;
        parts.push_back(std::move(piece));
      }
      accept_parts(edges, std::move(cut), std::move(parts), out);
    };

    // The corners of the union's outline: where it meets two other seams (junctions, the
    // pieces around keep their seam sides whole), and the ends of the seam between a and b.
    const std::vector<Halfedge_index>& loop = view.boundary_loops().front();
    const std::size_t n = loop.size();
    std::vector<int> wedge(n);
    std::vector<Eigen::Vector2d> at(n);
    std::vector<std::size_t> corners;
    for (std::size_t i = 0; i < n; ++i) {
      wedge[i] = view.wedge_at_source(loop[i]);
      at[i] = layout[static_cast<std::size_t>(wedge[i])];
      const Vertex_index v = mesh_.source(loop[i]);
      int degree = 0;
      bool on_removed = false;
      for (Halfedge_index h : CGAL::halfedges_around_target(mesh_.halfedge(v), mesh_)) {
        const Edge_index e = mesh_.edge(h);
        if (std::binary_search(edges.begin(), edges.end(), e)) on_removed = true;
        else if (seams_[e] || mesh_.is_border(e)) ++degree;
      }
      if (degree >= 3 || on_removed) corners.push_back(i);
    }
    // A chord from corner i to corner j (i < j) cuts the outline into the arcs i..j and j..i.
    const internal::Outline_arcs arcs(at);
    struct Chord {
      double defect;
      std::size_t from, to;
    };
    std::vector<Chord> chords;
    const double least_part = 0.5 * std::min(pieces_[a].area, pieces_[b].area) / area_3d;  // share of the union
    for (std::size_t x = 0; x < corners.size(); ++x)
      for (std::size_t y = x + 1; y < corners.size(); ++y) {
        const std::size_t i = corners[x], j = corners[y];
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // along the outline
        if ((at[j] - at[i]).norm() > removed_length) continue;
        const Piece_shape first = arcs.shape(i, j), second = arcs.shape(j, i);
        const double total = first.area + second.area;
        if (!(total > 0) || std::min(first.area, second.area) < least_part * total) continue;
        const double predicted = area_3d / total *
                                 (first.area * (1 - shape_policy_.quality(first)) +
                                  second.area * (1 - shape_policy_.quality(second)));
        if (predicted < wanted) chords.push_back({predicted, i, j});
      }
    std::stable_sort(chords.begin(), chords.end(), [](const Chord& x, const Chord& y) { return x.defect < y.defect; });
    // The most promising few, traced along the mesh's edges and tested.
    for (std::size_t k = 0; k < chords.size() && k < options_.reshape_chords; ++k) {
      const Eigen::Vector2d from = at[chords[k].from], to = at[chords[k].to];
      if (!((to - from).norm() > 0)) continue;
      const Eigen::Vector2d d = (to - from).normalized(), normal(-d.y(), d.x());
      std::vector<Edge_index> cut = internal::hug_line_between(view, layout, frame, {normal, normal.dot(from)},
                                                               wedge[chords[k].from], wedge[chords[k].to]);
      if (cut.empty() || cut == edges || length_of(cut) > removed_length || !(predicted_defect(cut) < wanted)) continue;
      test_parts(std::move(cut));
      if (out.passes) return out;
    }
    return out;
  }

  /// Piece p dissolved into its neighbours: each of its faces goes to the neighbour nearest
  /// to it across p (distances between face centroids, from the seams p shares with each, not
  /// across hard seams), so new seams run between the neighbours inside p. Where a scrap sits
  /// on a cone point (a horn's tip, a claw), no neighbour can take all of it, but each can take
  /// its side and the point stays on a seam. Every neighbour that grows is tested (warm from
  /// its layout and p's, then cold); where one fails, its share goes to the others
  /// once (at least two left). Thread-safe as evaluate() is, but holds the shared lock throughout.
  Dissolve_evaluation dissolve(int p) const {
    Dissolve_evaluation out;
    std::shared_lock<std::shared_mutex> lock(mutex_);
    const std::vector<Face_index>& faces = pieces_[p].faces;  // sorted
    const int n = static_cast<int>(faces.size());
    auto local = [&](Face_index f) {
      const auto it = std::lower_bound(faces.begin(), faces.end(), f);
      return it != faces.end() && *it == f ? static_cast<int>(it - faces.begin()) : -1;
    };
    auto centroid = [&](Face_index f) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (Vertex_index v : mesh_.vertices_around_face(mesh_.halfedge(f))) {
        const auto& x = mesh_.point(v);
        c += Eigen::Vector3d(x.x(), x.y(), x.z()) / 3;
      }
      return c;
    };
    auto point = [&](Vertex_index v) {
      const auto& x = mesh_.point(v);
      return Eigen::Vector3d(x.x(), x.y(), x.z());
    };
    // The faces of p, then one source node per neighbour, joined to the faces along their seams.
    std::vector<int> neighbours;
    internal::Adjacency graph(static_cast<std::size_t>(n));
    std::vector<std::tuple<int, int, double>> seeds;  // (neighbour, face, length)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d c = centroid(faces[static_cast<std::size_t>(i)]);
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh_.halfedge(faces[static_cast<std::size_t>(i)]), mesh_)) {
        const Edge_index e = mesh_.edge(h);
        const Halfedge_index o = mesh_.opposite(h);
        if (mesh_.is_border(o) || hard_[e]) continue;
        const Face_index g = mesh_.face(o);
        const double length = (centroid(g) - c).norm();
        if (const int j = local(g); j >= 0) {
          graph[static_cast<std::size_t>(i)].push_back({j, length, -1});
        } else {
          const double half = (0.5 * (point(mesh_.source(h)) + point(mesh_.target(h))) - c).norm();
          seeds.emplace_back(face_piece_[g], i, half);
          neighbours.push_back(face_piece_[g]);
        }
      }
    }
    std::sort(neighbours.begin(), neighbours.end());
    neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
    if (neighbours.size() < 2) return out;
    std::vector<char> allowed(neighbours.size(), 1);
    // Two rounds: further ones passed once over nine toys, for a twentieth of the tests.
    for (int round = 0; round < 2; ++round) {
      std::size_t left = 0;
      for (char x : allowed) left += x;
      if (left < 2) return out;
      internal::Adjacency search = graph;
      std::vector<int> sources;
      for (std::size_t k = 0; k < neighbours.size(); ++k) {
        search.emplace_back();
        if (allowed[k]) sources.push_back(n + static_cast<int>(k));
      }
      for (const auto& [q, i, length] : seeds) {
        const std::size_t k = static_cast<std::size_t>(
            std::lower_bound(neighbours.begin(), neighbours.end(), q) - neighbours.begin());
        search[static_cast<std::size_t>(n) + k].push_back({i, length, -1});
      }
      const internal::Search_tree tree = internal::shortest_paths(search, sources);
      std::vector<int> label(static_cast<std::size_t>(n), -1);  // the neighbour each face goes to
      for (int i = 0; i < n; ++i) {
        if (!tree.reached(i)) return out;
        int v = i;
        while (tree.parent_node[static_cast<std::size_t>(v)] >= 0) v = tree.parent_node[static_cast<std::size_t>(v)];
        label[static_cast<std::size_t>(i)] = neighbours[static_cast<std::size_t>(v - n)];
      }
      auto piece_of = [&](Face_index f) {
        const int i = local(f);
        return i >= 0 ? label[static_cast<std::size_t>(i)] : face_piece_[f];
      };
      std::vector<Edge_index> removed, added;
      for (Face_index f : faces)
        for (Halfedge_index h : CGAL::halfedges_around_face(mesh_.halfedge(f), mesh_)) {
          const Edge_index e = mesh_.edge(h);
          const Halfedge_index o = mesh_.opposite(h);
          const bool seam = mesh_.is_border(o) || hard_[e] || piece_of(f) != piece_of(mesh_.face(o));
          if (seams_[e] && !seam) removed.push_back(e);
          if (!seams_[e] && seam) added.push_back(e);
        }
      for (auto* list : {&removed, &added}) {
        std::sort(list->begin(), list->end());
        list->erase(std::unique(list->begin(), list->end()), list->end());
      }
      std::vector<int> grown;
      std::vector<std::vector<Face_index>> grown_faces;
      for (std::size_t k = 0; k < neighbours.size(); ++k) {
        std::vector<Face_index> mine;
        for (int i = 0; i < n; ++i)
          if (label[static_cast<std::size_t>(i)] == neighbours[k]) mine.push_back(faces[static_cast<std::size_t>(i)]);
        if (mine.empty()) continue;
        mine.insert(mine.end(), pieces_[neighbours[k]].faces.begin(), pieces_[neighbours[k]].faces.end());
        std::sort(mine.begin(), mine.end());
        grown.push_back(neighbours[k]);
        grown_faces.push_back(std::move(mine));
      }
      const internal::Seam_edge_overlay<> new_seams{seams_, &removed, &added};
      const internal::Seam_vertices_of<decltype(new_seams)> new_vertices{&mesh_, new_seams};
      std::vector<Flattened_patch> tested(grown.size());
      std::vector<char> passed(grown.size(), 0);
      std::vector<std::size_t> tests(grown.size(), 0);
      internal::parallel_for_index(grown.size(), options_.threads, [&](std::size_t k) {
        const Patch_view view(mesh_, new_seams, new_vertices, grown_faces[k]);
        if (!view.is_disc()) return;
        Developability_result r;
        if constexpr (supports_warm_start<Tester>::value) {
          r = tester_(view, options_.test, internal::joined_layout(view, pieces_[grown[k]], &pieces_[p]));
          ++tests[k];
          if (!r.passes) r = tester_(view, options_.test), ++tests[k];
        } else {
          r = tester_(view, options_.test);
          ++tests[k];
        }
        if (!r.passes) return;
        tested[k] = make_flattened_patch(view, grown_faces[k], std::move(r));
        passed[k] = 1;
      });
      for (std::size_t t : tests) out.tests += t;
      bool all = true;
      for (std::size_t k = 0; k < grown.size(); ++k)
        if (!passed[k]) {
          all = false;
          allowed[static_cast<std::size_t>(std::lower_bound(neighbours.begin(), neighbours.end(), grown[k]) -
                                           neighbours.begin())] = 0;
        }
      if (!all) continue;
      out.defect_change = -defect(p);
      for (std::size_t k = 0; k < grown.size(); ++k) {
        const Patch_view view(mesh_, new_seams, new_vertices, tested[k].faces);
        out.shapes.push_back(shape_policy_(view, tested[k].uv));
        out.defect_change += tested[k].area * (1 - shape_policy_.quality(out.shapes.back())) - defect(grown[k]);
        out.delta = std::max(out.delta, tested[k].delta);
      }
      out.removed = std::move(removed);
      out.added = std::move(added);
      out.grown = std::move(grown);
      out.pieces = std::move(tested);
      out.passes = true;
      return out;
    }
    return out;
  }

  /// Applies a passing dissolve() of p: its faces go to the neighbours that grow, with their
  /// new flattenings, and the seams change as it says.
  void apply(int p, Dissolve_evaluation&& ev) {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    ++applied_;
    change_seams(ev.removed, ev.added);
    for (std::size_t k = 0; k < ev.grown.size(); ++k) place_piece(ev.grown[k], std::move(ev.pieces[k]), ev.shapes[k]);
    pieces_[p] = Flattened_patch();
    alive_[p] = 0;
    for (auto& list : failures_of_piece_) list.clear();
  }

  /// Applies a passing recut() or reshape() of a and b: the seams between them go, the cut comes, and the
  /// two parts take their places (the one with the lower first face takes the lower index).
  void apply(int a, int b, Recut_evaluation&& ev) {
    std::unique_lock<std::shared_mutex> lock(mutex_);
    ++applied_;
    change_seams(ev.removed, ev.cut);
    const int ids[2] = {std::min(a, b), std::max(a, b)};
    for (int k = 0; k < 2; ++k) place_piece(ids[k], std::move(ev.parts[k]), ev.shapes[k]);
    // A failure learnt proves something only while pieces grow: these two have shrunk.
    for (auto& list : failures_of_piece_) list.clear();
  }

  /// Remembers a merge that failed clearly (δ above Seam_removal_options::
  /// contained_failure_margin × h) in the current pieces, so that evaluate() refuses every
  /// later merge containing it. Strategies call it in the order they decide, so that what is
  /// refused does not depend on how many evaluations ran ahead.
  void learn_failure(std::vector<Edge_index> edges, int a, int b, const Removal_evaluation& ev) {
    const double margin = options_.contained_failure_margin;
    if (ev.passes || ev.early_reject || ev.contains_failure || !(margin > 0) ||
        !(ev.delta > margin * options_.test.threshold))
      return;
    std::sort(edges.begin(), edges.end());
    const Face_index none;
    std::unique_lock<std::shared_mutex> lock(mutex_);
    failures_.push_back({pieces_[a].faces.front(), a != b ? pieces_[b].faces.front() : none, std::move(edges)});
    failures_of_piece_[a].push_back(failures_.size() - 1);
  }
  std::size_t failures_known() const { return failures_.size(); }

  /// True when the piece formed by removing `edges` (sorted) between a and b contains a piece
  /// that failed (learn_failure()) and keeps none of the seams that failure had removed: all
  /// the faces of the failed piece are in a or b, and each edge it removed is gone or in
  /// `edges`, so the failed piece is at most as cut as before.
  bool contains_failed_piece(const std::vector<Edge_index>& edges, int a, int b) const {
    auto inside = [&](Face_index f) { return f == Face_index() || face_piece_[f] == a || face_piece_[f] == b; };
    for (int p : {a, b}) {
      for (std::size_t i : failures_of_piece_[p]) {
        const Failure& fail = failures_[i];
        if (!inside(fail.face_a) || !inside(fail.face_b)) continue;
        bool all_gone = true;
        for (Edge_index e : fail.removed)
          if (seams_[e] && !std::binary_search(edges.begin(), edges.end(), e)) {
            all_gone = false;
            break;
          }
        if (all_gone) return true;
      }
      if (a == b) break;
    }
    return false;
  }

  /// Whether an evaluation made earlier (ahead of its turn) is what evaluating now would give:
  /// false when a or b has changed since, when a merge since changed the seams at one of
  /// their vertices, when a failure learnt since refuses that merge, or when a merge with
  /// darts has since set the failures learnt aside (one that refused it proves nothing now).
  /// Call it from the thread that applies.
  bool still_valid(const Removal_evaluation& ev, std::vector<Edge_index> edges, int a, int b) const {
    if (ev.outdated || ev.version_a != version_[a] || ev.version_b != version_[b]) return false;
    if (ev.failures_forgotten != failures_forgotten_) return false;
    if (ev.applied_before != applied_)
      for (int p : {a, b})
        for (Face_index f : pieces_[p].faces)
          for (Vertex_index v : mesh_.vertices_around_face(mesh_.halfedge(f)))
            if (touched_at_[v] > ev.applied_before) return false;
    if (ev.contains_failure || ev.failures_known == failures_.size()) return true;
    std::sort(edges.begin(), edges.end());
    return !contains_failed_piece(edges, a, b);
  }

  std::size_t version(int p) const { return version_[p]; }
  /// Piece p's shape, measured on its layout.
  const Piece_shape& shape(int p) const { return shape_[p]; }
  /// Piece p's width (piece_width()) on its layout, measured when first asked.
  double width(int p) const {
    std::unique_lock<std::mutex> lock(width_mutex_);
    if (width_version_[p] != version_[p] + 1) {
      const Patch_view view(mesh_, seams_, seam_vertices_, pieces_[p].faces);
      width_[p] = piece_width(view, pieces_[p].uv);
      width_version_[p] = version_[p] + 1;
    }
    return width_[p];
  }
  const ShapePolicy& shape_policy() const { return shape_policy_; }
  /// Piece p's shape defect: its area times how far its shape falls short of the best.
  double defect(int p) const { return pieces_[p].area * (1 - shape_policy_.quality(shape_[p])); }
  /// What merging a and b into a piece of shape `shape` adds to the pieces' total defect.
  double defect_change(int a, int b, const Piece_shape& shape) const {
    return (pieces_[a].area + pieces_[b].area) * (1 - shape_policy_.quality(shape)) - defect(a) - defect(b);
  }
  /// The surface's area: the sum of the pieces' 3D areas.
  double total_area() const { return total_area_; }

  /// The shape of the piece that merging a and b across `edges` would give, predicted without
  /// a flattening: b's layout turned and moved onto a's along the shared seam (least squares
  /// over its vertices), the outline the two outlines less twice the seam.
  Piece_shape predicted_shape(int a, int b, const std::vector<Edge_index>& edges) const {
    std::vector<Vertex_index> shared;
    double seam_length = 0;
    for (Edge_index e : edges) {
      shared.push_back(mesh_.vertex(e, 0));
      shared.push_back(mesh_.vertex(e, 1));
      seam_length += edge_length(e);
    }
    std::sort(shared.begin(), shared.end());
    shared.erase(std::unique(shared.begin(), shared.end()), shared.end());
    const Flattened_patch &pa = pieces_[a], &pb = pieces_[b];
    auto on_seam = [&](const Flattened_patch& p) {
      std::vector<Eigen::Vector2d> uv(shared.size());
      std::vector<char> set(shared.size(), 0);
      for (std::size_t w = 0; w < p.wedge_vertices.size(); ++w) {
        const auto it = std::lower_bound(shared.begin(), shared.end(), p.wedge_vertices[w]);
        if (it == shared.end() || *it != p.wedge_vertices[w]) continue;
        const std::size_t i = static_cast<std::size_t>(it - shared.begin());
        if (!set[i]) uv[i] = p.uv[w], set[i] = 1;
      }
      return std::pair(uv, set);
    };
    const auto [ua, sa] = on_seam(pa);
    const auto [ub, sb] = on_seam(pb);
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> pairs;  // (b's, a's)
    for (std::size_t i = 0; i < shared.size(); ++i)
      if (sa[i] && sb[i]) pairs.emplace_back(ub[i], ua[i]);
    const internal::Rigid_motion_2 onto_a = internal::fit_rigid_motion(pairs);
    std::vector<Eigen::Vector2d> points(pa.uv);
    for (const Eigen::Vector2d& x : pb.uv) points.push_back(onto_a(x));
    Piece_shape shape;
    shape.area = shape_[a].area + shape_[b].area;
    shape.outline = std::max(0.0, shape_[a].outline + shape_[b].outline - 2 * seam_length);
    internal::measure_hull(shape, points);
    return shape;
  }
  bool alive(int p) const { return alive_[p] != 0; }
  std::size_t pieces() const { return pieces_.size(); }
  const Surface_mesh& mesh() const { return mesh_; }
  /// Whether e is a hard seam, which no merge removes.
  bool is_hard(Edge_index e) const { return hard_[e]; }
  const Flattened_patch& piece(int p) const { return pieces_[p]; }
  std::vector<Flattened_patch> take_pieces() {
    std::vector<Flattened_patch> out;
    for (std::size_t p = 0; p < pieces_.size(); ++p)
      if (alive_[p]) out.push_back(std::move(pieces_[p]));
    std::sort(out.begin(), out.end(), [](const Flattened_patch& x, const Flattened_patch& y) {
      return x.faces.front() < y.faces.front();
    });
    return out;
  }

 private:
  struct Failure {
    Face_index face_a, face_b;  // a face of each failed piece (face_b null for a dart)
    std::vector<Edge_index> removed;  // sorted
  };
  void add_piece(Flattened_patch&& p) {
    const int id = static_cast<int>(pieces_.size());
    for (Face_index f : p.faces) face_piece_[f] = id;
    {
      const Patch_view view(mesh_, seams_, seam_vertices_, p.faces);
      shape_.push_back(view.number_of_wedges() == p.uv.size() ? shape_policy_(view, p.uv) : Piece_shape{});
    }
    perimeter_.push_back(perimeter_of(p));
    width_.push_back(0);
    width_version_.push_back(0);  // not measured yet
    pieces_.push_back(std::move(p));
    alive_.push_back(1);
    version_.push_back(0);
    failures_of_piece_.emplace_back();
  }
  // The seams `removed` go and `added` come (in that order: a new cut may run along a removed
  // seam), and every vertex on them is marked touched by the change being applied. Under the
  // unique lock.
  void change_seams(const std::vector<Edge_index>& removed, const std::vector<Edge_index>& added) {
    for (const auto* list : {&removed, &added})
      for (Edge_index e : *list)
        for (int k = 0; k < 2; ++k) touched_at_[mesh_.vertex(e, k)] = applied_;
    for (Edge_index e : removed) set_seam(mesh_, seams_, seam_vertices_, e, false);
    for (Edge_index e : added) set_seam(mesh_, seams_, seam_vertices_, e, true);
    seam_edges_.clear();
    for (Edge_index e : mesh_.edges())
      if (seams_[e]) seam_edges_.push_back(e);
  }
  // Piece `id` becomes `piece`, of shape `shape`. Under the unique lock.
  void place_piece(int id, Flattened_patch&& piece, const Piece_shape& shape) {
    for (Face_index f : piece.faces) face_piece_[f] = id;
    pieces_[id] = std::move(piece);
    shape_[id] = shape;
    perimeter_[id] = perimeter_of(pieces_[id]);
    ++version_[id];
  }
  // Fills a passing `out` from two parts that passed with `cut` in place of `removed` (both
  // sorted), when neither is a scrap (small_piece_faces, small_piece_area, min_piece_width).
  void accept_parts(std::vector<Edge_index> removed, std::vector<Edge_index> cut, std::vector<Flattened_patch> parts,
                    Recut_evaluation& out) const {
    const internal::Seam_edge_overlay<> without{seams_, &removed};
    const std::vector<Edge_index> none;
    const internal::Seam_edge_overlay<internal::Seam_edge_overlay<>> cut_seams{without, &none, &cut};
    const internal::Seam_vertices_of<decltype(cut_seams)> cut_vertices{&mesh_, cut_seams};
    std::sort(parts.begin(), parts.end(),
              [](const Flattened_patch& x, const Flattened_patch& y) { return x.faces.front() < y.faces.front(); });
    for (int k = 0; k < 2; ++k) {
      Flattened_patch& part = parts[static_cast<std::size_t>(k)];
      const Patch_view part_view(mesh_, cut_seams, cut_vertices, part.faces);
      if (part.faces.size() < options_.small_piece_faces || part.area < options_.small_piece_area * total_area_ ||
          (options_.min_piece_width > 0 && piece_width(part_view, part.uv) < options_.min_piece_width))
        return;
      out.shapes[k] = shape_policy_(part_view, part.uv);
      out.defect += part.area * (1 - shape_policy_.quality(out.shapes[k]));
      out.delta = std::max(out.delta, part.delta);
      out.parts[k] = std::move(part);
    }
    out.removed = std::move(removed);
    out.cut = std::move(cut);
    out.passes = true;
  }
  // The faces of a and b (a alone for a dart), sorted.
  std::vector<Face_index> faces_of(int a, int b) const {
    std::vector<Face_index> faces = pieces_[a].faces;
    if (a != b) {
      faces.insert(faces.end(), pieces_[b].faces.begin(), pieces_[b].faces.end());
      std::sort(faces.begin(), faces.end());
    }
    return faces;
  }
  // The patch of `faces` on the seams without `edges` (sorted).
  Patch_view view_without(const std::vector<Edge_index>& edges, const std::vector<Face_index>& faces) const {
    // Seam vertices whose flag changes: endpoints of removed edges left with no seam.
    std::vector<std::pair<Vertex_index, bool>> changed;
    for (Edge_index e : edges)
      for (int k = 0; k < 2; ++k) {
        const Vertex_index v = mesh_.vertex(e, k);
        bool any = false;
        for (Halfedge_index h : CGAL::halfedges_around_target(mesh_.halfedge(v), mesh_)) {
          const Edge_index g = mesh_.edge(h);
          any = any || (seams_[g] && !std::binary_search(edges.begin(), edges.end(), g));
        }
        changed.emplace_back(v, any);
      }
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    const internal::Seam_edge_overlay<> edge_map{seams_, &edges};
    const internal::Seam_vertex_overlay vertex_map{seam_vertices_, &changed};
    return Patch_view(mesh_, edge_map, vertex_map, faces);
  }
  double edge_length(Edge_index e) const {
    return std::sqrt(CGAL::squared_distance(mesh_.point(mesh_.vertex(e, 0)), mesh_.point(mesh_.vertex(e, 1))));
  }
  double perimeter_of(const Flattened_patch& p) const {
    double length = 0;
    for (Face_index f : p.faces)
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh_.halfedge(f), mesh_))
        if (seams_[mesh_.edge(h)] || mesh_.is_border(mesh_.opposite(h))) length += edge_length(mesh_.edge(h));
    return length;
  }
  // The two pieces' flattenings put side by side: b rotated and moved onto a along the seam
  // they share (least squares over the shared wedges).
  std::vector<Eigen::Vector2d> warm_start(const Patch_view& view, int a, int b) const {
    return internal::joined_layout(view, pieces_[a], a != b ? &pieces_[b] : nullptr);
  }

  const Surface_mesh& mesh_;
  Seam_edge_map seams_;
  Seam_vertex_map seam_vertices_;
  Surface_mesh::Property_map<Edge_index, bool> hard_;
  Edge_weight_map weights_;
  const Tester& tester_;
  Seam_removal_options options_;
  std::vector<Flattened_patch> pieces_;
  ShapePolicy shape_policy_;
  double total_area_ = 0;

  std::vector<Piece_shape> shape_;
  mutable std::vector<double> width_;               // by width(), for version width_version_ − 1
  mutable std::vector<std::size_t> width_version_;
  mutable std::mutex width_mutex_;
  std::vector<Edge_index> seam_edges_;  // the current seams, kept in step by apply()
  std::vector<double> perimeter_;
  std::vector<char> alive_;
  std::vector<std::size_t> version_;
  std::vector<int> face_piece_;
  std::vector<Failure> failures_;
  std::vector<std::vector<std::size_t>> failures_of_piece_;  // indices in failures_
  std::size_t applied_ = 0;                // merges applied so far
  std::size_t failures_forgotten_ = 0;     // times the failures learnt were set aside (apply())
  std::vector<std::size_t> touched_at_;    // per vertex: the merge that last changed its seams
  mutable std::shared_mutex mutex_;        // evaluate() reads under it, apply() writes
};

namespace internal {

// An evaluation whose turn has come: counted (a test, or a merge refused untested), and
// learnt from when it failed. Strategies call it in decision order.
template <class State>
void decide_evaluation(State& state, const std::vector<Edge_index>& edges, int a, int b,
                       const Removal_evaluation& ev, Seam_removal_result& result) {
  if (ev.contains_failure) {
    ++result.rejected_containing_failure;
    return;
  }
  if (ev.shape_refused) ++result.refused_for_shape;
  if (ev.shape_refused && !ev.flattened) return;
  ++result.tests;
  if (ev.early_reject) ++result.rejected_early;
  if (!ev.passes) state.learn_failure(edges, a, b, ev);
}

// The paper's pass: the least important removable segment first; a segment that fails is
// tried again only once a piece on its side has changed.
//
// `settled(a, b)` may say that the pieces on a segment's sides were already found not to
// merge (in their current versions), so that the pass does not test that again.
template <class State, class Importance, class Settled>
void greedy_pass(State& state, const Importance& importance,
                 Seam_removal_result& result, const Settled& settled, std::size_t threads = 1) {
  // Segments are evaluated ahead, on the other threads, in the order the one-at-a-time pass
  // would take them; the first that passes is applied and the evaluations after it are
  // dropped, so the result and the counts do not depend on the number of threads.
  using Job = Speculative_job<Removal_evaluation>;
  run_with_threads(threads, [&] {
    Speculation speculation(threads != 1);
    const std::size_t window = speculation.parallel() ? 4 * (threads == 0 ? worker_count() : threads) : 1;
    std::set<std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>> failed;
    for (;;) {
      std::vector<Removal_segment> segments = state.segments(importance);
      std::vector<std::size_t> order(segments.size());
      std::iota(order.begin(), order.end(), std::size_t(0));
      std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return segments[x].importance < segments[y].importance;
      });
      auto key_of = [&](const Removal_segment& s) {
        return std::make_tuple(static_cast<std::size_t>(s.edges.front()), s.edges.size(),
                               state.version(s.piece_a), state.version(s.piece_b));
      };
      std::vector<std::size_t> open;
      for (std::size_t i : order) {
        const Removal_segment& s = segments[i];
        if (s.hard || failed.count(key_of(s)) || (s.piece_a != s.piece_b && settled(s.piece_a, s.piece_b))) continue;
        open.push_back(i);
      }
      std::vector<std::shared_ptr<Job>> jobs(open.size());
      std::size_t launched = 0;  // jobs[0, launched) exist
      auto launch_up_to = [&](std::size_t end) {
        for (; launched < std::min(end, open.size()); ++launched) {
          const Removal_segment& s = segments[open[launched]];  // copied: a job may outlive the list
          const std::pair versions(state.version(s.piece_a), state.version(s.piece_b));
          jobs[launched] = std::make_shared<Job>([&state, edges = s.edges, a = s.piece_a, b = s.piece_b,
                                                  versions](Removal_evaluation& ev) {
            try {
              ev = state.evaluate_in_versions(edges, a, b, &versions);
            } catch (...) {  // evaluated again at its turn, where the error is reported
              ev.outdated = true;
            }
          });
          speculation.launch(jobs[launched]);
        }
      };
      bool removed = false;
      for (std::size_t k = 0; k < open.size() && !removed; ++k) {
        launch_up_to(k + window);
        std::size_t next = k + 1;
        Speculation::finish(*jobs[k], [&] {
          for (; next < std::min(k + window, open.size()); ++next)
            if (jobs[next]->try_run()) return true;
          return false;
        });
        Removal_segment& s = segments[open[k]];
        Removal_evaluation ev = std::move(jobs[k]->result());
        if (!state.still_valid(ev, s.edges, s.piece_a, s.piece_b))  // what the serial pass would see
          ev = state.evaluate(s.edges, s.piece_a, s.piece_b);
        decide_evaluation(state, s.edges, s.piece_a, s.piece_b, ev, result);
        if (!ev.passes) {
          failed.insert(key_of(s));
          continue;
        }
        state.apply(s.edges, s.piece_a, s.piece_b, std::move(ev));
        ++result.removed_segments;
        removed = true;
      }
      for (const auto& job : jobs)
        if (job) job->cancel();
      if (!removed) return;
    }
  });
}

// A dart of a patch (a slit: a run of seam with the patch on both sides, from the outline into
// the patch) whose sides cross or touch in a layout: its edges in order from its tip where it
// is one path (else as found), and the positions along it of the edges whose sides cross.
struct Crossing_dart {
  std::vector<Edge_index> edges;
  bool from_tip = false;
  std::vector<std::size_t> crossing;  // sorted positions in `edges`
};

// The darts of `view` whose sides cross or touch in the layout `uv` (a dart whose sides cross
// opens nothing there: the piece it is in no longer needs that part where a scrap joined it).
inline std::vector<Crossing_dart> crossing_darts(const Patch_view& view, const std::vector<Eigen::Vector2d>& uv) {
  const Surface_mesh& mesh = view.mesh();
  const auto in_patch = [&](Halfedge_index h) { return !mesh.is_border(h) && view.local_face(mesh.face(h)) >= 0; };
  const auto slit = [&](Halfedge_index h) { return in_patch(h) && in_patch(mesh.opposite(h)); };
  std::vector<Edge_index> slits;
  for (const auto& loop : view.boundary_loops())
    for (Halfedge_index h : loop)
      if (slit(h)) slits.push_back(mesh.edge(h));
  std::sort(slits.begin(), slits.end());
  slits.erase(std::unique(slits.begin(), slits.end()), slits.end());
  if (slits.empty()) return {};
  // Slits that share a vertex are one dart.
  std::map<Vertex_index, std::size_t> vertex_index;
  for (Edge_index e : slits)
    for (int k = 0; k < 2; ++k) vertex_index.emplace(mesh.vertex(e, k), vertex_index.size());
  Union_find components(vertex_index.size());
  for (Edge_index e : slits) components.unite(vertex_index[mesh.vertex(e, 0)], vertex_index[mesh.vertex(e, 1)]);
  std::set<Edge_index> crossing_edges;
  std::set<std::size_t> crossing;
  for (const auto& [g, h] : boundary_overlap_pairs(view, uv))
    for (Halfedge_index x : {g, h})
      if (slit(x)) {
        crossing_edges.insert(mesh.edge(x));
        crossing.insert(components.find(vertex_index[mesh.source(x)]));
      }
  std::map<std::size_t, std::vector<Edge_index>> by_dart;
  for (Edge_index e : slits) {
    const std::size_t c = components.find(vertex_index[mesh.vertex(e, 0)]);
    if (crossing.count(c)) by_dart[c].push_back(e);
  }
  std::vector<Crossing_dart> out;
  for (auto& [c, edges] : by_dart) {
    Crossing_dart dart;
    // Ordered from the tip: the end where the patch's outline does not pass.
    std::map<Vertex_index, std::size_t> degree;
    for (Edge_index e : edges)
      for (int k = 0; k < 2; ++k) ++degree[mesh.vertex(e, k)];
    Vertex_index tip;
    for (const auto& [v, d] : degree) {
      if (d != 1) continue;
      bool on_outline = false;
      for (Halfedge_index h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh))
        on_outline = on_outline || (in_patch(h) != in_patch(mesh.opposite(h)));
      if (!on_outline) tip = v;
    }
    if (tip != Vertex_index()) {
      std::vector<Edge_index> path = edges_as_open_path(mesh, edges, tip);
      if (!path.empty()) {
        edges = std::move(path);
        dart.from_tip = true;
      }
    }
    for (std::size_t i = 0; i < edges.size(); ++i)
      if (crossing_edges.count(edges[i])) dart.crossing.push_back(i);
    dart.edges = std::move(edges);
    out.push_back(std::move(dart));
  }
  return out;
}

// The ways to sew the crossing darts shut: each dart whole; then, where the darts are paths,
// each only from its tip through its last crossing edge (the part nearer the outline stays a
// dart: sewn from the outline, the rest would be a slit inside the piece). Each sorted.
inline std::vector<std::vector<Edge_index>> crossing_dart_closures(const std::vector<Crossing_dart>& darts) {
  std::vector<std::vector<Edge_index>> out(2);
  for (const Crossing_dart& dart : darts) {
    out[0].insert(out[0].end(), dart.edges.begin(), dart.edges.end());
    const std::size_t tip_part = dart.from_tip && !dart.crossing.empty() ? dart.crossing.back() + 1 : dart.edges.size();
    out[1].insert(out[1].end(), dart.edges.begin(), dart.edges.begin() + static_cast<std::ptrdiff_t>(tip_part));
  }
  for (auto& closure : out) std::sort(closure.begin(), closure.end());
  if (out[1] == out[0]) out.pop_back();  // the same closure is tried once
  return out;
}

// What stopped a scrap's union with a neighbour, as evaluated (Scrap_obstacle); a union that
// passed is judged by the caller (shape, seam lengths).
inline Scrap_obstacle failed_union_obstacle(const Removal_evaluation& ev, double threshold) {
  if (ev.flattened && !ev.passes) {
    // The cold retry's result says why a layout within h failed, where there was one.
    const Developability_result& why = ev.cold_failure.uv.empty() ? ev.failure : ev.cold_failure;
    return ev.delta > threshold           ? Scrap_obstacle::area_change
           : why.boundary_overlaps > 0    ? Scrap_obstacle::self_overlap
           : why.flipped_faces > 0        ? Scrap_obstacle::flipped_faces
                                          : Scrap_obstacle::tester_rule;
  }
  if (ev.early_reject || ev.contains_failure) return Scrap_obstacle::area_change;
  if (ev.shape_refused) return Scrap_obstacle::shape;
  return Scrap_obstacle::no_union;
}

// Scrap `faces` as left, with the union nearest to taking it among `evaluations` (each merge
// across `edges[k]`, stopped by `stopped[k]`): one that passed, then one within h, then the
// lowest δ measured or bounded.
inline Scrap_left nearest_scrap_union(const Surface_mesh& mesh, std::vector<Face_index> faces,
                                      const std::vector<Removal_evaluation>& evaluations,
                                      const std::vector<const std::vector<Edge_index>*>& edges,
                                      const std::vector<Scrap_obstacle>& stopped) {
  auto rank = [&](std::size_t k) {
    switch (stopped[k]) {
      case Scrap_obstacle::shape: return evaluations[k].passes ? 0 : 2;  // else refused untested
      case Scrap_obstacle::seam_lengths: return 0;
      case Scrap_obstacle::self_overlap:
      case Scrap_obstacle::flipped_faces:
      case Scrap_obstacle::tester_rule: return 1;
      case Scrap_obstacle::area_change: return 2;
      case Scrap_obstacle::no_union: return 3;
    }
    return 3;
  };
  auto measured = [&](std::size_t k) {
    const Removal_evaluation& ev = evaluations[k];
    return ev.flattened || ev.early_reject ? ev.delta : std::numeric_limits<double>::infinity();
  };
  Scrap_left left;
  left.faces = std::move(faces);
  std::size_t nearest = stopped.size();
  for (std::size_t k = 0; k < stopped.size(); ++k)
    if (nearest == stopped.size() || rank(k) < rank(nearest) ||
        (rank(k) == rank(nearest) && measured(k) < measured(nearest)))
      nearest = k;
  if (nearest == stopped.size() || stopped[nearest] == Scrap_obstacle::no_union) return left;
  left.obstacle = stopped[nearest];
  left.delta = measured(nearest);
  // The neighbour's face across their seam, which the later steps leave where it is.
  const Halfedge_index h = mesh.halfedge(edges[nearest]->front());
  const bool own = std::find(left.faces.begin(), left.faces.end(), mesh.face(h)) != left.faces.end();
  left.neighbour_face = own ? mesh.face(mesh.opposite(h)) : mesh.face(h);
  return left;
}

// Whether piece p of `state` is a scrap by its size (small_piece_faces, small_piece_area).
template <class State>
bool is_scrap_by_size(const State& state, int p, const Seam_removal_options& options) {
  return state.piece(p).faces.size() < options.small_piece_faces ||
         state.piece(p).area < options.small_piece_area * state.total_area();
}

// Whether absorb_small_pieces() takes piece p of `state` in: a scrap by its size, or narrower
// than min_piece_width.
template <class State>
bool is_scrap_or_narrow(const State& state, int p, const Seam_removal_options& options) {
  return is_scrap_by_size(state, p, options) || (options.min_piece_width > 0 && state.width(p) < options.min_piece_width);
}

// Scraps (fewer than small_piece_faces faces, or under small_piece_area of the surface):
// each merges into the neighbour that passes and keeps shapes best (the least shape defect
// added, then the lowest δ), the shape budget aside: a scrap left on the sheet is worse.
// Pieces narrower than min_piece_width but no scraps by their size go only where the shape
// passes.
// `left_alone`: pieces of the state as it was made (their indices) that stay as they are.
// `follows`, when given, must also accept a plain merge's piece (on the merged patch) before it
// is applied; the next best neighbour is tried where it does not.
template <class State, class Importance>
void absorb_small_pieces(State& state, const Importance& importance,
                         const Seam_removal_options& options, Seam_removal_result& result,
                         const std::vector<int>& left_alone = {},
                         const std::function<bool(const Patch_view&, const Flattened_patch&)>& follows = {}) {
  std::set<std::pair<int, std::size_t>> tried;  // (piece, version)
  for (int p : left_alone) tried.insert({p, 0});
  // Per scrap tried and left: the nearest union's obstacle, δ and neighbour; and its version.
  std::map<int, std::pair<std::size_t, Scrap_left>> obstacles;
  for (int p : left_alone) {
    Scrap_left left;
    left.faces = state.piece(p).faces;
    left.obstacle = Scrap_obstacle::seam_lengths;
    obstacles[p] = {0, left};
  }
  auto scrap_by_size = [&](int p) { return is_scrap_by_size(state, p, options); };
  auto small = [&](int p) { return is_scrap_or_narrow(state, p, options); };
  for (;;) {
    const std::vector<Removal_segment> segments = state.segments(importance);
    // The smallest scrap first.
    std::vector<int> order;
    for (int p = 0; p < static_cast<int>(state.pieces()); ++p)
      if (state.alive(p) && small(p) && !tried.count({p, state.version(p)})) order.push_back(p);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return state.piece(x).area < state.piece(y).area; });
    bool merged = false;
    for (std::size_t i = 0; i < order.size() && !merged; ++i) {
      const int p = order[i];
      tried.insert({p, state.version(p)});
      std::map<int, std::vector<Edge_index>> shared;
      std::map<int, std::vector<const Removal_segment*>> shared_segments;
      for (const Removal_segment& s : segments) {
        if (s.hard || s.piece_a == s.piece_b) continue;
        for (const auto& [x, y] : {std::pair(s.piece_a, s.piece_b), std::pair(s.piece_b, s.piece_a)})
          if (x == p) {
            shared[y].insert(shared[y].end(), s.edges.begin(), s.edges.end());
            shared_segments[y].push_back(&s);
          }
      }
      // Pairs that failed during removal are tried again, from a cold start too: a tiny
      // piece left on the sheet is worse than one more flattening. The neighbours are
      // evaluated side by side and decided in order.
      std::vector<std::pair<int, const std::vector<Edge_index>*>> neighbours;
      for (const auto& [q, edges] : shared) neighbours.emplace_back(q, &edges);
      std::vector<std::pair<int, const std::vector<Edge_index>*>> merges = neighbours;
      auto evaluate_merges = [&](std::size_t from) {
        std::vector<Removal_evaluation> out(merges.size() - from);
        parallel_for_index(out.size(), options.threads, [&](std::size_t k) {
          const int q = merges[from + k].first;
          out[k] = state.evaluate(*merges[from + k].second, std::min(p, q), std::max(p, q), true);
        });
        return out;
      };
      std::vector<Removal_evaluation> evaluations = evaluate_merges(0);
      // Where the union is no disc, p and q share more than one run of seam (p wedged between
      // q and others): merged across one of those runs alone, the union is a disc, and the
      // other runs are sewn to each other.
      for (std::size_t k = 0; k < neighbours.size(); ++k) {
        const Removal_evaluation& ev = evaluations[k];
        const auto& runs = shared_segments[neighbours[k].first];
        if (ev.flattened || ev.early_reject || ev.shape_refused || ev.contains_failure || runs.size() < 2) continue;
        for (const Removal_segment* s : runs) merges.emplace_back(neighbours[k].first, &s->edges);
      }
      if (merges.size() > neighbours.size())
        for (Removal_evaluation& ev : evaluate_merges(neighbours.size())) evaluations.push_back(std::move(ev));
      int best = -1;
      const std::vector<Edge_index>* best_edges = nullptr;
      Removal_evaluation best_ev;
      std::vector<std::size_t> passing;
      for (std::size_t k = 0; k < merges.size(); ++k) {
        ++result.tests;
        if (evaluations[k].passes) passing.push_back(k);
      }
      // The least shape defect added, then the lowest δ; the first of equals.
      const auto rank_passing = [&] {
        std::stable_sort(passing.begin(), passing.end(), [&](std::size_t x, std::size_t y) {
          const Removal_evaluation &ex = evaluations[x], &ey = evaluations[y];
          return ex.defect_change < ey.defect_change || (ex.defect_change == ey.defect_change && ex.delta < ey.delta);
        });
      };
      rank_passing();
      // A piece that is a scrap by its width alone is no scrap by its size: it goes only where
      // the union's shape (or, dissolved, each grown neighbour's) passes as a merge's must
      // (refuses_shape()). Else the union wraps round a neighbour, or the seams it shares on
      // other runs close it into a ring (triceratops: a leg's pieces and the toes between them
      // merged into one of 4 % of the surface, its outline 2.8 times its hull's); a narrow
      // piece left is the lesser harm.
      const bool narrow_only = !scrap_by_size(p);
      auto shape_passes = [&](int q, const Piece_shape& shape) {
        if (!narrow_only) return true;
        return !state.refuses_shape(state.shape_rule(std::min(p, q), std::max(p, q)), shape, 0.0,
                                    std::numeric_limits<double>::infinity());
      };
      // What stopped each union, for a scrap that stays (Scrap_left).
      std::vector<Scrap_obstacle> stopped(merges.size());
      for (std::size_t k = 0; k < merges.size(); ++k)
        stopped[k] = failed_union_obstacle(evaluations[k], options.test.threshold);
      // A union within h whose layout crosses itself where a dart of the neighbour's (or
      // the scrap's) no longer opens: tried again with those darts sewn shut, whole or in part.
      std::deque<std::vector<Edge_index>> closed_darts;
      if (options.close_crossing_darts) {
        for (std::size_t k = 0; k < merges.size(); ++k) {
          if (stopped[k] != Scrap_obstacle::self_overlap) continue;
          const Removal_evaluation& ev = evaluations[k];
          const Developability_result& why = ev.cold_failure.uv.empty() ? ev.failure : ev.cold_failure;
          const int q = merges[k].first;
          const Patch_view view = state.merged_view(*merges[k].second, std::min(p, q), std::max(p, q));
          if (why.uv.size() != view.number_of_wedges()) continue;
          const std::vector<std::vector<Edge_index>> closures = crossing_dart_closures(crossing_darts(view, why.uv));
          for (const std::vector<Edge_index>& closure : closures) {
            // A hard seam inside the union (between the scrap and the neighbour, or a cut the
            // caller made) is a slit like a dart, and stays open.
            if (closure.empty() ||
                std::any_of(closure.begin(), closure.end(), [&](Edge_index e) { return state.is_hard(e); }))
              continue;
            std::vector<Edge_index> edges = *merges[k].second;
            edges.insert(edges.end(), closure.begin(), closure.end());
            std::sort(edges.begin(), edges.end());
            Removal_evaluation again = state.evaluate(edges, std::min(p, q), std::max(p, q), true);
            ++result.tests;
            if (!again.passes) continue;
            closed_darts.push_back(std::move(edges));
            merges[k].second = &closed_darts.back();
            evaluations[k] = std::move(again);
            stopped[k] = Scrap_obstacle::no_union;
            passing.push_back(k);
            ++result.closed_dart_unions;
            break;
          }
        }
        rank_passing();
      }
      for (std::size_t k : passing) {
        const int q = merges[k].first;
        if (!shape_passes(q, evaluations[k].shape)) {
          stopped[k] = Scrap_obstacle::shape;
          continue;
        }
        if (follows &&
            !follows(state.merged_view(*merges[k].second, std::min(p, q), std::max(p, q)), evaluations[k].piece)) {
          stopped[k] = Scrap_obstacle::seam_lengths;
          continue;
        }
        best = q;
        best_edges = merges[k].second;
        best_ev = std::move(evaluations[k]);
        break;
      }
      if (best >= 0) {
        state.apply(*best_edges, std::min(p, best), std::max(p, best), std::move(best_ev));
        ++result.absorbed_small;
        merged = true;
        continue;
      }
      {
        std::vector<const std::vector<Edge_index>*> edges;
        for (const auto& merge : merges) edges.push_back(merge.second);
        obstacles[p] = {state.version(p),
                        nearest_scrap_union(state.mesh(), state.piece(p).faces, evaluations, edges, stopped)};
      }
      if (options.dissolve_scraps) {
        // No neighbour takes all of it: perhaps each takes its side.
        Dissolve_evaluation dissolved = state.dissolve(p);
        result.tests += dissolved.tests;
        bool shapes_pass = true;
        for (std::size_t k = 0; k < dissolved.grown.size(); ++k)
          shapes_pass = shapes_pass && shape_passes(dissolved.grown[k], dissolved.shapes[k]);
        if (dissolved.passes && shapes_pass) {
          state.apply(p, std::move(dissolved));
          ++result.dissolved_small;
          merged = true;
          continue;
        }
      }
      Local_seam_options local;
      local.test = options.test;
      local.threads = 1;
      if (options.scrap_darts > 0) {
        // No neighbour takes it as it is: perhaps one does with a dart or two.
        Local_seam_options darting = local;
        darting.max_darts = options.scrap_darts;
        // Where asked, the merges across one of several runs of seam too.
        const std::size_t dart_merges = options.scrap_darts_across_runs ? merges.size() : neighbours.size();
        std::vector<Removal_evaluation> darted(dart_merges);
        parallel_for_index(dart_merges, options.threads, [&](std::size_t k) {
          const int q = merges[k].first;
          darted[k] = state.evaluate_with_darts(*merges[k].second, std::min(p, q), std::max(p, q), darting,
                                                evaluations[k].cold_failure);
        });
        for (std::size_t k = 0; k < dart_merges; ++k) {
          Removal_evaluation& ev = darted[k];
          result.tests += ev.dart_tests;
          if (ev.passes && shape_passes(merges[k].first, ev.shape) &&
              (best < 0 || ev.defect_change < best_ev.defect_change ||
               (ev.defect_change == best_ev.defect_change && ev.delta < best_ev.delta))) {
            best = merges[k].first;
            best_edges = merges[k].second;
            best_ev = std::move(ev);
          }
        }
        if (best >= 0) {
          state.apply(*best_edges, std::min(p, best), std::max(p, best), std::move(best_ev));
          ++result.darted_small;
          merged = true;
          continue;
        }
      }
      if (!options.recut_scraps) continue;
      // No neighbour takes it: cut it anew with the one that gives the best shapes.
      std::vector<Recut_evaluation> recuts(neighbours.size());
      parallel_for_index(neighbours.size(), options.threads, [&](std::size_t k) {
        const int q = neighbours[k].first;
        recuts[k] = state.recut(*neighbours[k].second, p, q, local, std::move(evaluations[k].cold_failure));
      });
      std::size_t chosen = neighbours.size();
      auto better = [&](const Recut_evaluation& x, const Recut_evaluation& y) {
        return x.defect < y.defect || (x.defect == y.defect && x.delta < y.delta);
      };
      for (std::size_t k = 0; k < neighbours.size(); ++k) {
        result.tests += recuts[k].tests;
        if (recuts[k].passes && (chosen == neighbours.size() || better(recuts[k], recuts[chosen]))) chosen = k;
      }
      if (chosen == neighbours.size()) continue;
      state.apply(p, neighbours[chosen].first, std::move(recuts[chosen]));
      ++result.recut_small;
      merged = true;
    }
    if (!merged) break;
  }
  result.scraps_left.clear();  // every scrap left, as it was last tried
  for (int p = 0; p < static_cast<int>(state.pieces()); ++p) {
    const auto o = obstacles.find(p);
    if (state.alive(p) && small(p) && o != obstacles.end() && o->second.first == state.version(p))
      result.scraps_left.push_back(o->second.second);
  }
}

// Neighbours divided anew where that leaves better shapes (Seam_removal_options::
// reshape_rounds): a pair's union divided along a chord between two corners of its outline
// (Removal_state::reshape()) replaces the two when their total shape defect falls by at least
// reshape_gain of the surface's area. The piece count stays; an arm that one piece grew round
// the other goes, and the seam between them becomes a straight line of the layout, no longer
// than before. In rounds: every pair not tried in its current form is divided anew side by side,
// and the results are applied in order of the gain, each on pieces no earlier one this round
// has changed; so the result does not depend on the number of threads. `keeps`, when given,
// must also accept a division before it is applied.
template <class State, class Importance>
void reshape_neighbour_pairs(State& state, const Importance& importance, const Seam_removal_options& options,
                           Seam_removal_result& result,
                           const std::function<bool(const Recut_evaluation&)>& keeps = {}) {
  std::set<std::tuple<int, std::size_t, int, std::size_t>> tried;  // (a, version, b, version)
  for (std::size_t round = 0; round < options.reshape_rounds; ++round) {
    std::map<std::pair<int, int>, std::vector<Edge_index>> shared;
    std::set<std::pair<int, int>> with_hard;  // a hard seam between them stays inside their union
    for (const Removal_segment& s : state.segments(importance)) {
      if (s.piece_a == s.piece_b) continue;
      const std::pair<int, int> key(std::min(s.piece_a, s.piece_b), std::max(s.piece_a, s.piece_b));
      if (s.hard) with_hard.insert(key);
      else shared[key].insert(shared[key].end(), s.edges.begin(), s.edges.end());
    }
    std::vector<std::pair<std::pair<int, int>, const std::vector<Edge_index>*>> pairs;
    for (const auto& [key, edges] : shared) {
      const auto [a, b] = key;
      if (with_hard.count(key) || tried.count({a, state.version(a), b, state.version(b)})) continue;
      if (std::min(state.shape_policy().quality(state.shape(a)), state.shape_policy().quality(state.shape(b))) >
          options.reshape_quality)
        continue;
      tried.insert({a, state.version(a), b, state.version(b)});
      pairs.emplace_back(key, &edges);
    }
    if (pairs.empty()) return;
    std::vector<Recut_evaluation> recuts(pairs.size());
    parallel_for_index(pairs.size(), options.threads, [&](std::size_t k) {
      recuts[k] = state.reshape(*pairs[k].second, pairs[k].first.first, pairs[k].first.second,
                                options.reshape_gain * state.total_area());
    });
    struct Gain {
      double gain;
      std::size_t k;
    };
    std::vector<Gain> gains;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      result.tests += recuts[k].tests;
      const Recut_evaluation& r = recuts[k];
      if (!r.passes) continue;
      const auto [a, b] = pairs[k].first;
      const double gain = state.defect(a) + state.defect(b) - r.defect;
      if (gain >= options.reshape_gain * state.total_area()) gains.push_back({gain, k});
    }
    std::stable_sort(gains.begin(), gains.end(), [](const Gain& x, const Gain& y) { return x.gain > y.gain; });
    std::set<int> changed;
    for (const Gain& g : gains) {
      const auto [a, b] = pairs[g.k].first;
      if (changed.count(a) || changed.count(b) || (keeps && !keeps(recuts[g.k]))) continue;
      state.apply(a, b, std::move(recuts[g.k]));
      changed.insert(a);
      changed.insert(b);
      ++result.reshaped_pairs;
    }
    if (changed.empty()) return;
  }
}

}  // namespace internal

/// The paper's greedy removal.
struct Greedy_removal {
  static constexpr const char* name = "greedy";
  template <class State, class Importance>
  void operator()(State& state, const Importance& importance,
                  const Seam_removal_options& options, Seam_removal_result& result) const {
    internal::greedy_pass(state, importance, result, [](int, int) { return false; }, options.threads);
  }
};

namespace internal {

// A neighbour of a piece, for merging: the seams they share, and the longest of them.
struct Merge_neighbour {
  int piece;
  double shared_length = 0;
  std::vector<Edge_index> all, longest;
  double longest_length = 0;
};
// Piece p merging with neighbour n.
struct Merge_attempt {
  int p;
  const Merge_neighbour* n;
};
using Merge_neighbours = std::map<int, std::map<int, Merge_neighbour>>;

// Merges in sweeps: every open attempt in the order `order` gives (order(state, neighbours,
// open) returns the attempts for which open(attempt) holds), the first of a piece's that passes
// applied; pieces merged in a sweep wait for the next; sweeps repeat until one merges nothing.
// An attempt removes all the seams the two pieces share, then, if that fails (not by the
// bound), only the longest. Attempts are evaluated a few ahead, in parallel; decisions are
// taken in order, so the result does not depend on the thread count.
template <class State, class Importance, class Order>
void merge_in_sweeps(State& state, const Importance& importance, const Seam_removal_options& options,
                     Seam_removal_result& result, const Order& order) {
  using Neighbour = Merge_neighbour;
  using Attempt = Merge_attempt;
  using Key = std::tuple<int, std::size_t, int, std::size_t>;
  std::set<Key> tried;  // merges that failed, in those versions
  // An attempt is "all shared seams", then, if that fails (not by the bound), "the longest
  // shared seam" alone: one evaluation or two, in that order. Where both fail and the union
  // failed by little, all shared seams with darts (Seam_removal_options::merge_darts), at
  // the attempt's turn (merge_with_darts()).
  using Outcome = std::vector<Removal_evaluation>;
  Local_seam_options darting;
  darting.test = options.test;
  darting.threads = 1;
  darting.max_darts = options.merge_darts;
  // `versions`: those of a and b when an evaluation ahead was launched (null at its turn).
  const bool darts = options.merge_darts > 0;
  auto evaluate_steps = [&state, darts](const std::vector<Edge_index>& all, const std::vector<Edge_index>& longest,
                                        int a, int b, const std::pair<std::size_t, std::size_t>* versions) {
    Outcome steps{state.evaluate_in_versions(all, a, b, versions, false, darts)};
    const Removal_evaluation& first = steps.front();
    if (!first.outdated && !first.passes && !first.early_reject && longest.size() < all.size())
      steps.push_back(state.evaluate_in_versions(longest, a, b, versions));
    return steps;
  };
  // The union with darts, where `steps` failed and the union failed by little: δ, or the bound
  // that rejected it unflattened (darts lengthen the outline the bound is taken from), within
  // the margin. Evaluated at the attempt's turn, on the state as it is then.
  auto merge_with_darts = [&state, &options, &darting, darts](Outcome& steps, const std::vector<Edge_index>& all,
                                                              int a, int b) {
    Removal_evaluation& first = steps.front();
    if (!darts || first.outdated || first.contains_failure || first.shape_refused || steps.back().passes ||
        !(first.delta <= options.merge_dart_margin * options.test.threshold))
      return false;
    Developability_result failure = std::move(first.failure);
    steps.push_back(state.evaluate_with_darts(all, a, b, darting, std::move(failure), true));
    return true;
  };
  auto pieces_of = [](const Attempt& t) {
    return std::pair(std::min(t.p, t.n->piece), std::max(t.p, t.n->piece));
  };
  // The seams step k of an attempt removes.
  auto edges_of = [](const Attempt& t, const Outcome& steps, std::size_t k) {
    return k == 0 || steps[k].with_darts ? &t.n->all : &t.n->longest;
  };
  // Evaluated ahead of its turn, an attempt may have missed a merge or a failure learnt
  // since: then it is evaluated again at its turn, so that every decision and count is the
  // serial one.
  auto still_valid = [&](const Outcome& steps, const Attempt& t) {
    const auto [a, b] = pieces_of(t);
    for (std::size_t k = 0; k < steps.size(); ++k)
      if (!state.still_valid(steps[k], *edges_of(t, steps, k), a, b)) return false;
    return true;
  };
  using Job = Speculative_job<Outcome>;
  run_with_threads(options.threads, [&] {
    Speculation speculation(options.threads != 1);
    // Attempts evaluated ahead: four per thread (Triceratops, removal on two threads).
    const std::size_t window =
        speculation.parallel() ? 4 * (options.threads == 0 ? worker_count() : options.threads) : 1;
    for (;;) {
      const std::vector<Removal_segment> segments = state.segments(importance);
      std::map<int, std::map<int, Neighbour>> neighbours;
      for (const auto& s : segments) {
        if (s.hard || s.piece_a == s.piece_b) continue;
        for (int side = 0; side < 2; ++side) {
          const int p = side ? s.piece_b : s.piece_a, q = side ? s.piece_a : s.piece_b;
          Neighbour& n = neighbours[p][q];
          n.piece = q;
          n.shared_length += s.length;
          n.all.insert(n.all.end(), s.edges.begin(), s.edges.end());
          if (s.length > n.longest_length) {
            n.longest_length = s.length;
            n.longest = s.edges;
          }
        }
      }
      auto key_of = [&](const Attempt& t) {
        const auto [a, b] = pieces_of(t);
        return Key(a, state.version(a), b, state.version(b));
      };
      // Every attempt still open, in the strategy's decision order. The first that passes is
      // applied; evaluating ahead does not change which. p with q and q with p are the same
      // merge (the same edges, in the same order).
      const std::vector<Attempt> attempts =
          order(state, neighbours, [&](const Attempt& t) { return !tried.count(key_of(t)); });
      bool merged = false;
      std::set<int> changed;  // pieces merged in this sweep: their attempts wait for the next
      auto stale = [&](const Attempt& t) { return changed.count(t.p) || changed.count(t.n->piece); };
      auto open = [&](const Attempt& t) { return !stale(t) && !tried.count(key_of(t)); };
      std::map<Key, std::shared_ptr<Job>> ahead;  // one job per merge, launched in order
      auto job_of = [&](const Attempt& t) {
        auto& job = ahead[key_of(t)];
        if (!job) {
          const auto [a, b] = pieces_of(t);
          // The job's own copies of the edges: it may outlive this sweep's lists.
          const std::pair versions(state.version(a), state.version(b));
          job = std::make_shared<Job>([&evaluate_steps, all = t.n->all, longest = t.n->longest, a = a, b = b,
                                       versions](Outcome& steps) {
            try {
              steps = evaluate_steps(all, longest, a, b, &versions);
            } catch (...) {  // evaluated again at its turn, where the error is reported
              steps.assign(1, Removal_evaluation());
              steps.front().outdated = true;
            }
          });
          speculation.launch(job);
        }
        return job;
      };
      for (std::size_t next = 0; next < attempts.size(); ++next) {
        const Attempt& t = attempts[next];
        if (!open(t)) continue;
        const std::shared_ptr<Job> job = job_of(t);
        // The next open attempts are launched too, and run here while a worker runs this one.
        std::vector<std::shared_ptr<Job>> upcoming;
        for (std::size_t i = next + 1; i < attempts.size() && upcoming.size() + 1 < window; ++i)
          if (open(attempts[i])) upcoming.push_back(job_of(attempts[i]));
        Speculation::finish(*job, [&] {
          for (const auto& other : upcoming)
            if (other->try_run()) return true;
          return false;
        });
        Outcome steps = std::move(job->result());
        ahead.erase(key_of(t));
        const auto [a, b] = pieces_of(t);
        if (!still_valid(steps, t)) steps = evaluate_steps(t.n->all, t.n->longest, a, b, nullptr);
        merge_with_darts(steps, t.n->all, a, b);
        for (std::size_t k = 0; k < steps.size(); ++k) {
          if (steps[k].with_darts) {  // not learnt from: the union without them was
            result.tests += steps[k].dart_tests;
            if (steps[k].shape_refused) ++result.refused_for_shape;
            continue;
          }
          decide_evaluation(state, *edges_of(t, steps, k), a, b, steps[k], result);
        }
        Removal_evaluation& last = steps.back();
        if (!last.passes) {
          tried.insert(key_of(t));
          continue;
        }
        if (last.with_darts) ++result.darted_merges;
        state.apply(*edges_of(t, steps, steps.size() - 1), a, b, std::move(last));
        ++result.removed_segments;
        merged = true;
        changed.insert(t.p);
        changed.insert(t.n->piece);
        for (const auto& [key, other] : ahead)  // stale now: not worth starting
          if (changed.count(std::get<0>(key)) || changed.count(std::get<2>(key))) other->cancel();
      }
      for (const auto& [key, job] : ahead) job->cancel();  // for pieces that have changed
      if (!merged) break;
    }
  });
}

}  // namespace internal

/// Merges small pieces first, in sweeps: each piece, smallest (by area) first, tries its
/// neighbours, smallest first, and takes the first merge that passes; pieces merged in a sweep
/// wait for the next sweep; sweeps repeat until one merges nothing. This addresses the paper's
/// observation (§4, "Limitation") that greedy removal strands small pieces among large ones
/// that can no longer merge. Then the greedy pass, for darts and what remains.
struct Smallest_first_removal {
  static constexpr const char* name = "smallest";
  template <class State, class Importance>
  void operator()(State& state, const Importance& importance,
                  const Seam_removal_options& options, Seam_removal_result& result) const {
    internal::merge_in_sweeps(state, importance, options, result,
                              [](const State& s, const internal::Merge_neighbours& neighbours, const auto& open) {
      std::vector<int> pieces;
      for (const auto& [p, list] : neighbours) pieces.push_back(p);
      std::stable_sort(pieces.begin(), pieces.end(), [&](int x, int y) { return s.piece(x).area < s.piece(y).area; });
      std::vector<internal::Merge_attempt> attempts;
      for (int p : pieces) {
        std::vector<const internal::Merge_neighbour*> list;
        for (const auto& [q, n] : neighbours.at(p)) list.push_back(&n);
        // Small with small: the smallest neighbour first (measured against the longest shared
        // seam first: fewer pieces on four of the six meshes, and never more than greedy).
        std::stable_sort(list.begin(), list.end(), [&](const auto* x, const auto* y) {
          return s.piece(x->piece).area < s.piece(y->piece).area;
        });
        for (const internal::Merge_neighbour* n : list)
          if (open(internal::Merge_attempt{p, n})) attempts.push_back({p, n});
      }
      return attempts;
    });
    // Seam by seam: a pair that failed as a whole may still lose one seam (measured: two to
    // five more removals per mesh).
    internal::greedy_pass(state, importance, result, [](int, int) { return false; }, options.threads);
  }
};

/// Merges the pieces whose merge keeps shapes best first, in sweeps as Smallest_first_removal
/// does: every pair of neighbours ranked by the shape defect the merge would add, predicted
/// from the two layouts side by side (Removal_state::predicted_shape(); a scrap joining a large
/// piece adds little, an arm much), smaller merged pieces first where that ties. Then the
/// greedy pass. With the shape budget, the pieces grow where they stay compact.
struct Compact_first_removal {
  static constexpr const char* name = "compact";
  template <class State, class Importance>
  void operator()(State& state, const Importance& importance,
                  const Seam_removal_options& options, Seam_removal_result& result) const {
    internal::merge_in_sweeps(state, importance, options, result,
                              [](const State& s, const internal::Merge_neighbours& neighbours, const auto& open) {
      struct Ranked {
        double defect, area;
        internal::Merge_attempt attempt;
      };
      std::vector<Ranked> ranked;
      for (const auto& [p, list] : neighbours)
        for (const auto& [q, n] : list) {
          if (q < p) continue;  // the same merge as p with q
          const internal::Merge_attempt t{p, &n};
          if (!open(t)) continue;
          ranked.push_back({s.defect_change(p, q, s.predicted_shape(p, q, n.all)),
                            s.piece(p).area + s.piece(q).area, t});
        }
      std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& x, const Ranked& y) {
        return x.defect < y.defect || (x.defect == y.defect && x.area < y.area);
      });
      std::vector<internal::Merge_attempt> attempts;
      for (const Ranked& r : ranked) attempts.push_back(r.attempt);
      return attempts;
    });
    internal::greedy_pass(state, importance, result, [](int, int) { return false; }, options.threads);
  }
};

/// True when S models RemovalStrategy for testers of type Tester, importance Importance and
/// shape policy ShapePolicy.
template <class S, class Tester, class Importance, class ShapePolicy = Compact_shape, class = void>
struct is_removal_strategy : std::false_type {};
template <class S, class Tester, class Importance, class ShapePolicy>
struct is_removal_strategy<
    S, Tester, Importance, ShapePolicy,
    std::void_t<decltype(std::declval<const S&>()(std::declval<Removal_state<Tester, ShapePolicy>&>(),
                                                 std::declval<const Importance&>(),
                                                 std::declval<const Seam_removal_options&>(),
                                                 std::declval<Seam_removal_result&>())),
                decltype(std::string(S::name))>> : std::true_type {};

/// Removes the seams that developability does not need from `seams` (and `seam_vertices`),
/// starting from `pieces` (generate_local_seams(): every piece a disc that passes), weighing
/// the pieces' shapes with `shape_policy` (Seam_removal_options::shape_budget). Every piece
/// that remains passes `tester` at `options.test`; hard seams stay.
/// \pre the pieces are exactly the patches of `seams`.
template <class Tester, class Strategy = Compact_first_removal, class Importance = Mean_unnaturalness,
          class ShapePolicy = Compact_shape>
Seam_removal_result remove_seams(const Surface_mesh& mesh, Seam_edge_map seams,
                                 Seam_vertex_map seam_vertices,
                                 Surface_mesh::Property_map<Edge_index, bool> hard_seams,
                                 Edge_weight_map weights, std::vector<Flattened_patch> pieces,
                                 const Tester& tester, const Seam_removal_options& options = {},
                                 const Strategy& strategy = {}, const Importance& importance = {},
                                 const Progress_callback& progress = {}, const ShapePolicy& shape_policy = {}) {
  PLUSHSEG_REQUIRE_DEVELOPABILITY_TESTER(Tester);
  PLUSHSEG_REQUIRE_PIECE_SHAPE_POLICY(ShapePolicy);
  static_assert(is_segment_importance_v<Importance>,
                "a segment importance needs a const call operator (const Surface_mesh&, const "
                "std::vector<Halfedge_index>&, Edge_weight_map) returning double "
                "(see docs/concepts.md)");
  static_assert(is_removal_strategy<Strategy, Tester, Importance, ShapePolicy>::value,
                "a removal strategy needs `static constexpr const char* name` and a const call "
                "operator (Removal_state<Tester, ShapePolicy>&, const Importance&, const "
                "Seam_removal_options&, Seam_removal_result&) (see docs/concepts.md)");
  Seam_removal_result result;
  result.strategy = Strategy::name;
  result.shape_budget = options.shape_budget;
  if constexpr (std::is_same_v<ShapePolicy, Compact_shape>) {
    result.min_solidity = shape_policy.min_solidity;
    result.max_outline_ratio = shape_policy.max_outline_ratio;
  }
  internal::report_progress(progress, "seam removal", 0.0);
  Removal_state<Tester, ShapePolicy> state(mesh, seams, seam_vertices, hard_seams, weights, std::move(pieces), tester,
                                           options, shape_policy);
  {
    const auto before = state.segments(importance);
    result.segments_before = before.size();
    for (const auto& s : before) result.hard_segments += s.hard;
  }
  strategy(state, importance, options, result);
  internal::report_progress(progress, "seam removal", 0.8);
  std::vector<std::size_t> versions(state.pieces());
  for (std::size_t p = 0; p < versions.size(); ++p) versions[p] = state.version(static_cast<int>(p));
  internal::reshape_neighbour_pairs(state, importance, options, result);
  // Pieces redrawn can often merge where they could not before: the greedy pass again, on the
  // seams of the pieces that changed (the others' merges failed as they are), then reshaping.
  if (options.remove_after_reshape && result.reshaped_pairs > 0) {
    const std::size_t removed = result.removed_segments;
    internal::greedy_pass(state, importance, result,
                          [&](int a, int b) { return state.version(a) == versions[a] && state.version(b) == versions[b]; },
                          options.threads);
    if (result.removed_segments > removed) internal::reshape_neighbour_pairs(state, importance, options, result);
  }
  internal::report_progress(progress, "seam removal", 0.9);
  internal::absorb_small_pieces(state, importance, options, result);
  result.pieces = state.take_pieces();
  result.segments_after = extract_seam_segments(mesh, seams).size();
  internal::report_progress(progress, "seam removal", 1.0);
  return result;
}

}  // namespace plushseg
