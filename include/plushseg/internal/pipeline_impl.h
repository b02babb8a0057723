// SPDX-License-Identifier: GPL-3.0-or-later
//
// Implementation of pipeline.h: the stages composed with the default policies (compiled once
// in separate-compilation mode: src/instances/).
#pragma once

#include <plushseg/pipeline.h>

#include <map>
#include <optional>
#include <set>

namespace plushseg {

PLUSHSEG_DECL std::vector<std::vector<Vertex_index>> working_vertex_chains(
    const Prepared_mesh& prepared, const std::vector<std::vector<std::size_t>>& chains) {
  const Surface_mesh& mesh = prepared.mesh;
  const auto input = input_vertex_index_map(mesh);
  std::vector<Vertex_index> working(prepared.report.input_vertices, Surface_mesh::null_vertex());
  for (Vertex_index v : mesh.vertices())
    if (input[v] < working.size() && working[input[v]] == Surface_mesh::null_vertex()) working[input[v]] = v;
  // A symmetric mesh (make_mirror_symmetric()) has the input's vertices on one half only: a
  // chain vertex of the other half is the vertex nearest its input point, and every chain
  // has its mirror image too.
  const auto [mirror, symmetric] = mesh.property_map<Vertex_index, Vertex_index>(internal::mirror_vertex_name());
  const auto input_point = input_point_map(mesh);
  const auto nearest = [&](std::size_t i) {
    Vertex_index best;
    double closest = std::numeric_limits<double>::infinity();
    for (Vertex_index v : mesh.vertices())
      if (const double d = CGAL::squared_distance(input_point[v], prepared.input_points[i]); d < closest) {
        closest = d;
        best = v;
      }
    return best;
  };
  std::vector<std::vector<Vertex_index>> result;
  for (const auto& chain : chains) {
    auto& out = result.emplace_back();
    for (std::size_t i : chain) {
      if (i >= working.size())
        throw Input_error("seam chain vertex " + std::to_string(i) + " is out of range (the mesh has " +
                          std::to_string(working.size()) + " vertices)");
      if (working[i] == Surface_mesh::null_vertex() && symmetric && i < prepared.input_points.size())
        working[i] = nearest(i);
      if (working[i] == Surface_mesh::null_vertex())
        throw Input_error("seam chain vertex " + std::to_string(i) +
                          " was removed while repairing the mesh");
      out.push_back(working[i]);
    }
  }
  if (symmetric) {
    const std::size_t given = result.size();
    for (std::size_t c = 0; c < given; ++c) {
      std::vector<Vertex_index> image;
      for (Vertex_index v : result[c]) image.push_back(mirror[v] != Vertex_index() ? mirror[v] : v);
      if (image != result[c]) result.push_back(std::move(image));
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

PLUSHSEG_DECL Structural_seams generate_structural_seams(Prepared_mesh& prepared,
                                                  const Structural_seam_options& options,
                                                  const Progress_callback& progress) {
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

PLUSHSEG_DECL Structural_seams transfer_seams(Prepared_mesh& original, const Prepared_mesh& simplified,
                                       const Structural_seams& simplified_seams,
                                       const Structural_seam_options& options) {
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

PLUSHSEG_DECL Local_seam_result generate_developable_patches(Prepared_mesh& prepared,
                                                      Structural_seams& structural,
                                                      const Developable_patch_options& options,
                                                      const Progress_callback& progress) {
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

PLUSHSEG_DECL Seam_removal_result remove_unneeded_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                 Local_seam_result&& developable,
                                                 const Developable_patch_options& patch_options,
                                                 const Seam_removal_pipeline_options& options,
                                                 const Progress_callback& progress) {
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

PLUSHSEG_DECL Seam_straightening_result straighten_piece_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                        std::vector<Flattened_patch>& pieces,
                                                        const Developable_patch_options& patch_options,
                                                        Seam_straightening_options options,
                                                        Outline_teeth_options teeth,
                                                        Outline_teeth_result* teeth_result) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  options.test = internal::stage_test(patch_options);
  const Seam_straightening_result result = internal::with_tester(patch_options, [&](const auto& tester) {
    return straighten_seams(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options);
  });
  teeth.test = options.test;
  const Outline_teeth_result moved = move_outline_teeth(mesh, m.seams, m.seam_vertices, m.hard, pieces, teeth);
  if (teeth_result) *teeth_result = moved;
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("seam straightening");
  return result;
}

PLUSHSEG_DECL Piece_splitting_result split_branching_pieces(Prepared_mesh& prepared, Structural_seams& structural,
                                                         std::vector<Flattened_patch>& pieces,
                                                         const Developable_patch_options& patch_options,
                                                         Piece_splitting_options options) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  options.test = internal::stage_test(patch_options);
  const Piece_splitting_result result = internal::with_tester(patch_options, [&](const auto& tester) {
    return split_pieces_at_necks(mesh, m.seams, m.seam_vertices, m.hard, pieces, tester, options);
  });
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("piece splitting");
  return result;
}

PLUSHSEG_DECL Seam_curve_result smooth_piece_seams(Prepared_mesh& prepared, Structural_seams& structural,
                                                   std::vector<Flattened_patch>& pieces,
                                                   const Developable_patch_options& patch_options,
                                                   const Seam_curve_options& options, std::size_t threads) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  internal::label_faces_by_piece(mesh, pieces);
  auto patch = mesh.property_map<Face_index, std::size_t>("f:patch").first;
  // Seams that stay whatever the labels: hard seams, darts and the cuts inside a piece.
  auto kept = mesh.add_property_map<Edge_index, bool>("e:kept_seam", false).first;
  for (Edge_index e : mesh.edges()) {
    const Halfedge_index h = mesh.halfedge(e);
    const bool inside = !mesh.is_border(e) && patch[mesh.face(h)] == patch[mesh.face(mesh.opposite(h))];
    kept[e] = m.hard[e] || (m.seams[e] && inside);
  }
  // Each face's piece and face before the refinement (new faces copy their parent's).
  auto original = mesh.add_property_map<Face_index, std::size_t>("f:piece_before_curves", 0).first;
  auto before = mesh.add_property_map<Face_index, std::size_t>("f:face_before_curves", 0).first;
  for (Face_index f : mesh.faces()) {
    original[f] = patch[f];
    before[f] = f;
  }
  const internal::Layout_transfer transfer(mesh, pieces);
  std::vector<double> old_delta(pieces.size());
  for (std::size_t p = 0; p < pieces.size(); ++p) old_delta[p] = pieces[p].delta;
  auto moved_by = mesh.add_property_map<Face_index, int>("f:moved_by_curve", -1).first;
  Seam_curve_result result = smooth_seam_curves(mesh, patch, kept, m.seams, m.seam_vertices, options, &moved_by);
  // The darts as straight lines; each piece's darts, while they stay so.
  auto old_dart = mesh.add_property_map<Edge_index, std::size_t>("e:dart_before_lines", no_dart).first;
  auto new_dart = mesh.add_property_map<Edge_index, std::size_t>("e:dart_line", no_dart).first;
  std::vector<std::set<std::size_t>> straight_darts(pieces.size());
  if (options.straight_darts) {
    Dart_line_options dart_options;
    dart_options.snap_fraction = options.snap_fraction;
    dart_options.pinned_angle_defect = options.pinned_angle_defect;
    dart_options.slit_segments = options.straight_slits;
    const std::size_t faces_before = mesh.number_of_faces();
    const Dart_line_result darts =
        straighten_darts(mesh, patch, kept, m.seams, m.seam_vertices, old_dart, new_dart, dart_options);
    result.added_faces += mesh.number_of_faces() - faces_before;
    result.darts = darts.darts;
    result.straight_darts = darts.straightened;
    result.slit_segments = darts.slit_segments;
    result.straight_slits = darts.straightened_slits;
    result.added_vertices += darts.added_vertices;
    for (Edge_index e : mesh.edges())
      if (new_dart[e] != no_dart) straight_darts[patch[mesh.face(mesh.halfedge(e))]].insert(new_dart[e]);
  }

  // Every piece flattened on the refined mesh from its old layout carried over; a piece that
  // fails, and its neighbours where they took or gave faces, back to the old outline, until
  // all pass. A piece on its old outline keeps its old layout, which passed.
  const Developability_options test = internal::stage_test(patch_options);
  Developable_patch_options curve_options = patch_options;
  curve_options.arap.reweight_rounds = options.arap_reweight_rounds;
  Developable_patch_options stiff_options = curve_options;  // 16 times: hardly more
  stiff_options.arap_run_length_weight *= 4;
  Final_flattening_options equalising;  // as finalize_flattening() will pull the seam sides
  equalising.test = test;
  const double side_limit = equalising.max_mismatch / 2;
  equalising.accept_run_error = side_limit;  // can the sides follow? finalize_flattening() pulls them on
  std::vector<char> retest(pieces.size(), 1), restored(pieces.size(), 0);
  for (;;) {
    std::vector<std::vector<Face_index>> faces(pieces.size());
    std::vector<char> changed(pieces.size(), 0);
    for (Face_index f : mesh.faces()) {
      faces[patch[f]].push_back(f);
      if (patch[f] != original[f]) changed[patch[f]] = changed[original[f]] = 1;
    }
    for (std::size_t p = 0; p < pieces.size(); ++p)
      if (!straight_darts[p].empty()) changed[p] = 1;
    std::vector<std::size_t> todo;
    for (std::size_t p = 0; p < pieces.size(); ++p)
      if (retest[p]) todo.push_back(p);
    // The largest pieces first, so that no thread starts one when the others are done (each
    // piece writes only its own slot: the order changes nothing else).
    std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) { return faces[a].size() > faces[b].size(); });
    std::vector<char> failed(pieces.size(), 0);
    internal::with_tester(curve_options, [&](const auto& tester) {
      internal::parallel_for_index(todo.size(), threads, [&](std::size_t i) {
        const std::size_t p = todo[i];
        const Patch_view view(mesh, m.seams, m.seam_vertices, faces[p]);
        const std::vector<Eigen::Vector2d> start = transfer.start(view, p, before);
        // The pieces removal left pass only just (δ and seam lengths both near their limits),
        // and whether ARAP with seam springs reaches a passing layout of the new outline
        // depends on the start and on the springs' stiffness more than on the outline. So the
        // carried layout, with the springs as they were and then four times stiffer, then the
        // same two from scratch, which pass now and then where the carried layout, rough where
        // the outline moved, did not. Bear: 95 of 178 curves went back with the first try
        // alone, 58 with all four; the cheap second try passes a quarter of the time and goes
        // before the costly ones from scratch, which pass one time in ten.
        Developability_result r;
        const bool warm = !start.empty();
        auto from_start = [&](const auto& t) {
          if constexpr (supports_warm_start<std::decay_t<decltype(t)>>::value) return warm ? t(view, test, start) : t(view, test);
          else return t(view, test);
        };
        const bool stiffer = changed[p] && warm && patch_options.tester == Tester_kind::arap;
        auto from_scratch = [&](const auto& t) { return t(view, test); };
        r = from_start(tester);
        if (!r.passes && stiffer) r = internal::with_tester(stiff_options, from_start);
        if (!r.passes && changed[p] && warm) r = tester(view, test);
        if (!r.passes && stiffer) r = internal::with_tester(stiff_options, from_scratch);
        // The re-weighting finds δ ≤ h on the new outline at the cost of the seam sides'
        // lengths: a layout whose sides finalize_flattening() could not pull to length would
        // be split there (bear: 12 pieces more), so that equalising is tried here, and a piece
        // it fails goes back like one that failed the test.
        const std::vector<Run_target> runs = r.passes && changed[p] ? boundary_run_targets(view) : std::vector<Run_target>{};
        if (!runs.empty() && worst_run_error(runs, r.uv) > side_limit) {
          bool flattened = false;
          Developability_result equalised = internal::equalised_layout(view, r.uv, equalising, flattened);
          r.passes = equalised.passes && worst_run_error(runs, equalised.uv) <= side_limit;
          if (r.passes) {
            equalised.tester = r.tester;
            r = std::move(equalised);
          }
        }
        if (!r.passes && !changed[p] && !start.empty()) {  // its old layout, exactly
          r.passes = true;
          r.uv = start;
          r.delta = old_delta[p];
          r.flipped_faces = 0;
          r.boundary_overlaps = 0;
        }
        failed[p] = !r.passes;
        if (r.passes) pieces[p] = make_flattened_patch(view, faces[p], std::move(r));
      });
      return 0;
    });
    // Each failing piece gives back the faces of the one curve (or curve part, with
    // Seam_curve_options::part_edges) that moved most of its area.
    retest.assign(pieces.size(), 0);
    std::vector<std::map<int, double>> moved_area(pieces.size());
    for (Face_index f : mesh.faces())
      if (patch[f] != original[f] && moved_by[f] >= 0)
        for (std::size_t q : {patch[f], original[f]})
          if (failed[q]) moved_area[q][moved_by[f]] += internal::face_area(mesh, f);
    std::set<int> undone;
    bool any = false;
    for (std::size_t q = 0; q < pieces.size(); ++q) {
      if (failed[q] && !straight_darts[q].empty()) {  // its darts first: they cost no neighbour
        for (std::size_t k : straight_darts[q]) restore_dart(mesh, kept, old_dart, new_dart, k);
        result.restored_darts += straight_darts[q].size();
        straight_darts[q].clear();
        retest[q] = 1;
        any = true;
        continue;
      }
      if (!failed[q] || moved_area[q].empty()) continue;
      restored[q] = 1;
      undone.insert(std::max_element(moved_area[q].begin(), moved_area[q].end(),
                                     [](const auto& x, const auto& y) { return x.second < y.second; })
                        ->first);
    }
    result.undone_curves += undone.size();
    for (Face_index f : mesh.faces())
      if (patch[f] != original[f] && (undone.count(moved_by[f]) || moved_by[f] < 0)) {
        retest[patch[f]] = retest[original[f]] = 1;
        patch[f] = original[f];
        moved_by[f] = -1;
        any = true;
      }
    if (!any) break;
    seams_from_labels(mesh, patch, kept, m.seams, m.seam_vertices);
  }
  result.restored_pieces = static_cast<std::size_t>(std::count(restored.begin(), restored.end(), 1));
  mesh.remove_property_map(kept);
  mesh.remove_property_map(original);
  mesh.remove_property_map(before);
  mesh.remove_property_map(moved_by);
  mesh.remove_property_map(old_dart);
  mesh.remove_property_map(new_dart);
  timer.lap("seam curves");
  return result;
}

namespace internal {

// The final stages' test, set in `options` as well: the tester re-weights too
// (Final_flattening_options::arap_reweight_rounds), since on the seam curves' refined mesh the
// scraps' unions and fresh layouts fail on the small corner faces.
inline Developable_patch_options final_stage_test(const Developable_patch_options& patch_options,
                                                  Final_flattening_options& options) {
  options.test = stage_test(patch_options);
  options.local = patch_options.local;
  Developable_patch_options tester = patch_options;
  tester.arap.reweight_rounds = std::max(tester.arap.reweight_rounds, options.arap_reweight_rounds);
  return tester;
}

}  // namespace internal

PLUSHSEG_DECL Final_flattening_result absorb_scraps(Prepared_mesh& prepared, Structural_seams& structural,
                                                    std::vector<Flattened_patch>& pieces,
                                                    const Developable_patch_options& patch_options,
                                                    Final_flattening_options options) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  Final_flattening_result result;
  internal::with_tester(internal::final_stage_test(patch_options, options), [&](const auto& tester) {
    absorb_small_final_pieces(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options, result);
    return 0;
  });
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("scrap absorption");
  return result;
}

PLUSHSEG_DECL Final_flattening_result finalize_flattening(Prepared_mesh& prepared, Structural_seams& structural,
                                                   std::vector<Flattened_patch>& pieces,
                                                   const Developable_patch_options& patch_options,
                                                   Final_flattening_options options) {
  Surface_mesh& mesh = prepared.mesh;
  internal::Stage_timer timer(structural.timings);
  const internal::Seam_maps m(mesh);
  const Final_flattening_result result = internal::with_tester(internal::final_stage_test(patch_options, options), [&](const auto& tester) {
    Final_flattening_result r = finalize_pieces(mesh, m.seams, m.seam_vertices, m.weight, pieces, tester, options);
    absorb_small_final_pieces(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options, r);
    reshape_final_pieces(mesh, m.seams, m.seam_vertices, m.hard, m.weight, pieces, tester, options, r);
    move_final_outline_teeth(mesh, m.seams, m.seam_vertices, m.hard, pieces, options, r);
    return r;
  });
  internal::label_faces_by_piece(mesh, pieces);
  timer.lap("final flattening");
  return result;
}

PLUSHSEG_DECL Mirror_pair_merge_result merge_mirror_pairs(Prepared_mesh& prepared,
                                                          std::vector<Flattened_patch>& pieces,
                                                          const Developable_patch_options& patch_options,
                                                          Final_flattening_options options,
                                                          const Mirror_pair_merge_options& merge) {
  Surface_mesh& mesh = prepared.mesh;
  const internal::Seam_maps m(mesh);
  options.test = internal::stage_test(patch_options);
  const auto side = internal::required_property_map<Face_index, int>(mesh, internal::mirror_side_name());
  std::vector<std::size_t> piece_of(mesh.number_of_faces(), pieces.size());
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces) piece_of[f] = k;
  // mirror_kept_half() puts every piece of the kept half right before its image.
  if (pieces.size() % 2 != 0)
    throw Invalid_argument("merge_mirror_pairs: the pieces are not as mirror_kept_half() leaves them");
  std::vector<char> gone(pieces.size(), 0);
  const auto shared_edges = [&](std::size_t p, std::size_t q) {
    std::vector<Edge_index> shared;
    for (Face_index f : pieces[p].faces)
      for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
        const Halfedge_index o = mesh.opposite(h);
        if (!mesh.is_border(o) && piece_of[mesh.face(o)] == q) shared.push_back(mesh.edge(h));
      }
    return shared;
  };
  // The union of `faces` laid out with the seams `between` open but for `closed` (a dart);
  // the seams as they were after.
  std::vector<char> was_hard(mesh.number_of_edges(), 0);
  const auto open_seams = [&](const std::vector<Edge_index>& between, const std::vector<Edge_index>& closed) {
    for (Edge_index e : between) {
      was_hard[e] = m.hard[e];
      m.hard[e] = false;
      set_seam(mesh, m.seams, m.seam_vertices, e, false);
    }
    for (Edge_index e : closed) {
      m.hard[e] = was_hard[e];
      set_seam(mesh, m.seams, m.seam_vertices, e, true);
    }
  };
  const auto close_seams = [&](const std::vector<Edge_index>& between) {
    for (Edge_index e : between) {
      m.hard[e] = was_hard[e];
      set_seam(mesh, m.seams, m.seam_vertices, e, true);
    }
  };
  // (Not a structured binding: a lambda may not capture one in C++17.)
  const auto found_mirror_vertex = mesh.property_map<Vertex_index, Vertex_index>(internal::mirror_vertex_name());
  const auto mirror_vertex = found_mirror_vertex.first;
  const bool has_mirror_vertex = found_mirror_vertex.second;
  const auto union_layout = [&](const std::vector<Face_index>& faces, const std::vector<Edge_index>& between,
                                const std::vector<Edge_index>& closed) {
    open_seams(between, closed);
    Developability_result r;
    const Patch_view view(mesh, m.seams, m.seam_vertices, faces);
    if (view.is_disc()) {
      const Patch_geometry g(view);
      const Flattening start = flatten_lscm(view, g);
      bool flattened = false;
      if (start.ok) {
        r = internal::equalised_layout(view, start.uv, options, flattened);
        r.passes = r.passes && worst_run_error(boundary_run_targets(view), r.uv) <= options.max_mismatch / 2;
      }
      // The union is its own mirror image: its layout made so too, where that still passes,
      // so that its outline mirrors onto itself exactly (the sheet folds it).
      if (r.passes && has_mirror_vertex) {
        Developability_result mirrored;
        mirrored.uv = internal::mirror_symmetric_layout(view, mirror_vertex, r.uv);
        if (!mirrored.uv.empty()) {
          measure_flattening(view, g, options.test, mirrored);
          if (mirrored.passes && worst_run_error(boundary_run_targets(view), mirrored.uv) <= options.max_mismatch / 2)
            r = std::move(mirrored);
        }
      }
    }
    close_seams(between);
    return r;
  };
  // The union of a and b in a's place, b gone.
  const auto join = [&](std::size_t a, std::size_t b, std::vector<Face_index> faces,
                        const std::vector<Edge_index>& between, const std::vector<Edge_index>& closed,
                        Developability_result layout) {
    open_seams(between, closed);
    layout.tester = pieces[a].tester;
    const Patch_view view(mesh, m.seams, m.seam_vertices, faces);
    pieces[a] = make_flattened_patch(view, std::move(faces), std::move(layout), pieces[a].area + pieces[b].area);
    gone[b] = 1;
    for (Face_index f : pieces[a].faces) piece_of[f] = a;
  };
  Mirror_pair_merge_result result;
  // whole[a]: piece a is its own mirror image (a joined pair, in its first piece's place).
  std::vector<char> whole(pieces.size(), 0);
  // Each piece its own mirror image joined to the mirror pairs and such pieces beside it, the
  // smallest first, where the union passes as one piece (its own mirror image again: one test
  // covers both sides) and keeps its shape as seam removal judges it (Compact_shape: well
  // shaped, or no worse than the larger part; a scrap's union is not judged). Seams off the
  // plane that are hard stay.
  const auto absorb_into_whole_pieces = [&] {
    const Compact_shape judge;
    const auto shape_quality = [&](std::size_t k) {
      return judge.quality(judge(Patch_view(mesh, m.seams, m.seam_vertices, pieces[k].faces), pieces[k].uv));
    };
    // Unions that failed, by their parts' face counts (a part that grows is tried again).
    std::set<std::vector<std::size_t>> failed;
    for (bool again = true; again;) {
      again = false;
      for (std::size_t s = 0; s < pieces.size(); ++s) {
        if (gone[s] || !whole[s]) continue;
        std::set<std::size_t> beside;
        for (Face_index f : pieces[s].faces)
          for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
            const Halfedge_index o = mesh.opposite(h);
            if (mesh.is_border(o)) continue;
            const std::size_t q = piece_of[mesh.face(o)];
            if (q != s) beside.insert(whole[q] ? q : q - q % 2);
          }
        std::vector<std::vector<std::size_t>> partners;
        for (std::size_t q : beside) partners.push_back(whole[q] ? std::vector<std::size_t>{q} : std::vector<std::size_t>{q, q + 1});
        const auto area = [&](const std::vector<std::size_t>& parts) {
          double sum = 0;
          for (std::size_t k : parts) sum += pieces[k].area;
          return sum;
        };
        std::stable_sort(partners.begin(), partners.end(),
                         [&](const auto& x, const auto& y) { return area(x) < area(y); });
        for (const std::vector<std::size_t>& partner : partners) {
          std::vector<std::size_t> all = partner;
          all.insert(all.begin(), s);
          std::vector<std::size_t> key;
          for (std::size_t k : all) key.insert(key.end(), {k, pieces[k].faces.size()});
          if (failed.count(key)) continue;
          std::vector<Edge_index> between;
          bool hard = false;
          for (std::size_t i = 0; i < all.size(); ++i)
            for (std::size_t j = i + 1; j < all.size(); ++j)
              for (Edge_index e : shared_edges(all[i], all[j])) {
                between.push_back(e);
                const Halfedge_index h = mesh.halfedge(e);
                hard = hard || (m.hard[e] && side[mesh.face(h)] == side[mesh.face(mesh.opposite(h))]);
              }
          std::vector<Face_index> faces;
          std::size_t scrap_faces = 0;
          for (std::size_t k : all) faces.insert(faces.end(), pieces[k].faces.begin(), pieces[k].faces.end());
          for (std::size_t k : partner) scrap_faces = std::max(scrap_faces, pieces[k].faces.size());
          Developability_result layout;
          if (!hard) layout = union_layout(faces, between, {});
          if (layout.passes) {
            const double larger_quality = shape_quality(area(partner) > pieces[s].area ? partner.front() : s);
            open_seams(between, {});
            const Patch_view view(mesh, m.seams, m.seam_vertices, faces);
            const Piece_shape shape = judge(view, layout.uv);
            if (scrap_faces <= options.small_piece_faces || judge.acceptable(shape) ||
                judge.quality(shape) >= larger_quality) {
              layout.tester = pieces[s].tester;
              pieces[s] = make_flattened_patch(view, std::move(faces), std::move(layout), pieces[s].area + area(partner));
              for (std::size_t k : partner) gone[k] = 1;
              for (Face_index f : pieces[s].faces) piece_of[f] = s;
              ++result.absorbed;
              again = true;
              break;
            }
            close_seams(between);
          }
          failed.insert(std::move(key));
        }
      }
    }
  };
  // Each piece its own mirror image that cannot be cut on the fold cut in two along the plane,
  // the plane edges inside it hard seams again: half 0 keeps its part of the layout where that
  // passes (the piece's δ holds for each half of a symmetric layout, but a half's seam sides
  // may end at a new junction), half 1 is its mirror image.
  //
  // So is a piece whose halves are better shaped than the whole by the price of a piece
  // (Mirror_pair_merge_options::split_gain): one piece fewer is not worth a branching one
  // (triceratops' back, with the legs' tops it took in: solidity 0.66, each half 0.80).
  double total_area = 0;
  for (const Flattened_patch& p : pieces) total_area += p.area;
  const auto split_along_plane = [&] {
    std::vector<Face_index> image_face(mesh.number_of_faces());
    std::vector<Vertex_index> image_vertex(mesh.number_of_vertices());
    for (Face_index f : mesh.faces()) image_face[f] = internal::mirror_image_face(mesh, mirror_vertex, f);
    for (Vertex_index v : mesh.vertices()) image_vertex[v] = mirror_vertex[v];
    const Compact_shape judge;
    for (std::size_t s = 0; s + 1 < pieces.size(); s += 2) {
      if (gone[s] || !whole[s] || !gone[s + 1]) continue;
      const Flattened_patch& piece = pieces[s];
      const Patch_view whole_view(mesh, m.seams, m.seam_vertices, piece.faces);
      const bool foldable =
          internal::foldable_layout(whole_view, mirror_vertex, side, piece.uv, merge.min_fold_share);
      if (foldable && !(merge.split_gain < std::numeric_limits<double>::infinity())) continue;
      if (!foldable && !merge.split_unfoldable) continue;
      std::map<Face_index, std::size_t> local;
      for (std::size_t i = 0; i < piece.faces.size(); ++i) local[piece.faces[i]] = i;
      std::array<std::vector<Face_index>, 2> halves;
      for (Face_index f : piece.faces) halves[side[f] == 0 ? 0 : 1].push_back(f);
      std::vector<Edge_index> plane;
      for (Face_index f : halves[0])
        for (Halfedge_index h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
          const Halfedge_index o = mesh.opposite(h);
          // (Not a centre dart's edges: they are seams already, and stay.)
          if (!mesh.is_border(o) && piece_of[mesh.face(o)] == s && side[mesh.face(o)] != 0 && !m.seams[mesh.edge(h)])
            plane.push_back(mesh.edge(h));
        }
      const auto reopen = [&] {
        for (Edge_index e : plane) {
          m.hard[e] = false;
          set_seam(mesh, m.seams, m.seam_vertices, e, false);
        }
      };
      for (Edge_index e : plane) {
        m.hard[e] = true;
        set_seam(mesh, m.seams, m.seam_vertices, e, true);
      }
      const Patch_view view(mesh, m.seams, m.seam_vertices, halves[0]);
      if (plane.empty() || !view.is_disc() || !Patch_view(mesh, m.seams, m.seam_vertices, halves[1]).is_disc()) {
        reopen();
        continue;
      }
      Developability_result layout;
      layout.uv.assign(view.number_of_wedges(), Eigen::Vector2d::Zero());
      for (std::size_t i = 0; i < halves[0].size(); ++i) {
        const std::size_t whole_face = local[halves[0][i]];
        for (int k = 0; k < 3; ++k)  // corner k: the same halfedge in both views
          layout.uv[static_cast<std::size_t>(view.wedges(i)[k])] =
              piece.uv[static_cast<std::size_t>(piece.corner_wedges[whole_face][k])];
      }
      if (foldable) {  // cut only for the halves' shape: the defect area × (1 − quality) they save
        const double saved = piece.area * (judge.quality(judge(view, layout.uv)) - judge.quality(judge(whole_view, piece.uv)));
        if (!(saved >= merge.split_gain * total_area)) {
          reopen();
          continue;
        }
      }
      measure_flattening(view, Patch_geometry(view), options.test, layout);
      const std::vector<Run_target> runs = boundary_run_targets(view);
      if (layout.passes && worst_run_error(runs, layout.uv) > options.max_mismatch / 2) {
        // The centre seam was no seam in the piece's layout: its sides pulled to length.
        bool flattened = false;
        layout = internal::equalised_layout(view, layout.uv, options, flattened);
        if (!layout.passes) {  // afresh, as a union is laid out
          const Flattening start = flatten_lscm(view, Patch_geometry(view));
          if (start.ok) layout = internal::equalised_layout(view, start.uv, options, flattened);
        }
      }
      if (!layout.passes || worst_run_error(runs, layout.uv) > options.max_mismatch / 2) {
        reopen();
        continue;
      }
      if (std::any_of(halves[0].begin(), halves[0].end(), [&](Face_index f) { return image_face[f] == Face_index(); })) {
        reopen();
        continue;
      }
      layout.tester = piece.tester;
      Flattened_patch half = make_flattened_patch(view, halves[0], std::move(layout));
      Flattened_patch image = internal::carry_piece(mesh, half, mesh, image_face, image_vertex, true);
      std::vector<Face_index> expected = halves[1], carried = image.faces;
      std::sort(expected.begin(), expected.end());
      std::sort(carried.begin(), carried.end());
      if (carried != expected) {
        reopen();
        continue;
      }
      pieces[s] = std::move(half);
      pieces[s + 1] = std::move(image);
      for (Face_index f : pieces[s + 1].faces) piece_of[f] = s + 1;
      gone[s + 1] = 0;
      whole[s] = 0;
      ++(foldable ? result.split_for_shape : result.split);
    }
  };
  for (std::size_t a = 0; a + 1 < pieces.size(); a += 2) {
    const std::size_t b = a + 1;
    if (side[pieces[a].faces.front()] != 0 || side[pieces[b].faces.front()] != 1 ||
        pieces[a].faces.size() != pieces[b].faces.size())
      throw Invalid_argument("merge_mirror_pairs: the pieces are not as mirror_kept_half() leaves them");
    const std::vector<Edge_index> shared = shared_edges(a, b);
    if (shared.empty()) continue;
    std::vector<Face_index> faces = pieces[a].faces;
    faces.insert(faces.end(), pieces[b].faces.begin(), pieces[b].faces.end());
    std::optional<std::vector<Edge_index>> dart;  // the plane edges that stay seams
    Developability_result layout = union_layout(faces, shared, {});
    if (layout.passes) dart.emplace();
    // Failing whole, the union may pass with the plane seam kept from one end of the run: a
    // centre dart, symmetric like the piece, where the pair's curvature gathers (a nose, a
    // chin). The shortest that passes from either end, up to three quarters of the run: the
    // first quarter that passes, then bisection below it. (Not bisection over the whole run:
    // a dart longer than the curvature needs does not open, its sides touch in the layout.)
    // A pair that meets along several runs (a collar, at the front and the back of a neck)
    // makes a ring: it is joined along one run, the longest first, the others staying seams
    // (a centre-back seam), whole or with such a dart.
    std::vector<std::vector<Edge_index>> runs;
    if (!dart && merge.centre_darts) runs = internal::edges_as_open_paths(mesh, shared);
    std::stable_sort(runs.begin(), runs.end(), [](const auto& x, const auto& y) { return x.size() > y.size(); });
    for (std::size_t r = 0; r < runs.size() && !dart; ++r) {
      const std::vector<Edge_index>& run = runs[r];
      std::vector<Edge_index> apart;  // the other runs
      for (std::size_t o = 0; o < runs.size(); ++o)
        if (o != r) apart.insert(apart.end(), runs[o].begin(), runs[o].end());
      if (!apart.empty()) {
        Developability_result joined = union_layout(faces, shared, apart);
        if (joined.passes) {
          dart = apart;
          layout = std::move(joined);
          break;
        }
      }
      std::size_t dart_length = 0;  // along `run`
      for (bool from_start : {true, false}) {
        if (run.size() < 2) break;
        const auto part = [&](std::size_t length) {
          const auto n = static_cast<std::ptrdiff_t>(length);
          std::vector<Edge_index> kept = from_start ? std::vector<Edge_index>(run.begin(), run.begin() + n)
                                                    : std::vector<Edge_index>(run.end() - n, run.end());
          kept.insert(kept.end(), apart.begin(), apart.end());
          return kept;
        };
        const std::size_t longest = dart ? dart_length - 1 : run.size();
        std::size_t fails = 0, passes = 0;
        Developability_result shortest;
        for (std::size_t quarter = 1; quarter < 4 && passes == 0; ++quarter) {
          const std::size_t length = run.size() * quarter / 4;
          if (length > longest) break;
          if (length <= fails) continue;
          shortest = union_layout(faces, shared, part(length));
          (shortest.passes ? passes : fails) = length;
        }
        if (passes == 0) continue;
        while (passes - fails > 1) {
          const std::size_t middle = (fails + passes) / 2;
          Developability_result trial = union_layout(faces, shared, part(middle));
          if (!trial.passes) {
            fails = middle;
            continue;
          }
          passes = middle;
          shortest = std::move(trial);
        }
        dart = part(passes);
        dart_length = passes;
        layout = std::move(shortest);
      }
    }
    if (!dart) continue;
    join(a, b, std::move(faces), shared, *dart, std::move(layout));
    ++result.merged;
    result.darted += !dart->empty();
    whole[a] = 1;
  }
  if (merge.absorb_into_symmetric_pieces) absorb_into_whole_pieces();
  if (has_mirror_vertex) split_along_plane();
  std::vector<Flattened_patch> kept;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (!gone[k]) kept.push_back(std::move(pieces[k]));
  pieces = std::move(kept);
  internal::label_faces_by_piece(mesh, pieces);
  return result;
}

}  // namespace plushseg
