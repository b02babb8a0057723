// SPDX-License-Identifier: GPL-3.0-or-later
#include "report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace plushseg::tool {

Json preparation_json(const Preparation_report& r) {
  Json j;
  j["input_vertices"] = r.input_vertices;
  j["input_faces"] = r.input_faces;
  j["polygons_triangulated"] = r.polygons_triangulated;
  j["triangles_from_polygons"] = r.triangles_from_polygons;
  j["duplicate_vertices_merged"] = r.duplicate_vertices_merged;
  j["degenerate_faces_removed"] = r.degenerate_faces_removed;
  j["duplicate_faces_removed"] = r.duplicate_faces_removed;
  j["isolated_vertices_removed"] = r.isolated_vertices_removed;
  j["non_manifold_vertices_split"] = r.non_manifold_vertices_split;
  j["faces_reoriented"] = r.faces_reoriented;
  j["vertices"] = r.vertices;
  j["faces"] = r.faces;
  j["edges"] = r.edges;
  j["border_edges"] = r.border_edges;
  j["components"] = r.components;
  j["euler_characteristic"] = r.euler_characteristic;
  j["closed"] = r.closed;
  return j;
}

Json structural_parameters_json(const Structural_seam_options& o) {
  Json j;
  j["extrema_max_count"] = o.extrema.max_count;  // 0: floor(sqrt(|V|))
  j["extrema_ring"] = o.extrema.ring;
  j["extrema_tolerance"] = o.extrema.tolerance;
  j["weight_composition"] =
      o.weight.composition == Appearance_weight_options::Composition::product ? "product" : "sum";
  j["alpha_geodesic"] = o.weight.geodesic;
  j["beta_skeleton"] = o.weight.skeleton;
  j["gamma_curvature"] = o.weight.curvature;
  j["skeleton"] = o.user_skeleton ? "user" : (o.use_skeleton ? "mean curvature flow" : "none");
  j["skeleton_max_faces"] = o.skeleton.max_faces;
  j["bone_tolerance"] = o.skeleton.bone_tolerance;
  j["min_branch_length"] = o.skeleton.min_branch_length;
  j["bone_heat_constant"] = o.bone_weights.heat_constant;
  j["label_seams"] = o.label_seams;
  j["seam_chains"] = o.seam_chains.size();
  j["sdf_seams"] = o.sdf_seams;
  if (o.sdf_seams) {
    j["sdf_clusters"] = o.sdf.clusters;
    j["sdf_smoothing_lambda"] = o.sdf.smoothing_lambda;
  }
  // No thread count: results do not depend on it, and the report is the same for any.
  return j;
}

Json structural_seams_json(const Structural_seams& s, const Surface_mesh& mesh,
                           const Normalization& normalization) {
  auto point = [](const Point_3& p) { return Json::array({p.x(), p.y(), p.z()}); };
  const auto input_point = input_point_map(mesh);
  const auto input_index = input_vertex_index_map(mesh);
  Json j;
  j["extrema"] = s.extrema.size();
  j["extrema_max_count"] = static_cast<std::size_t>(
      std::floor(std::sqrt(static_cast<double>(mesh.number_of_vertices()))));
  j["bones"] = s.skeleton.bones.size();
  j["path_seam_edges"] = s.path_seam_edges;
  j["chain_seam_edges"] = s.chain_seam_edges;
  j["label_seam_edges"] = s.label_seam_edges;
  j["sdf_seam_edges"] = s.sdf_seam_edges;
  j["seam_edges"] = s.seam_edges;
  j["hard_seam_edges"] = s.hard_seam_edges;
  j["notes"] = s.notes;
  Json extrema = Json::array();
  // No φ on a mesh whose extrema were carried over from a simplified copy.
  const auto [phi, has_phi] = mesh.property_map<Vertex_index, double>("v:conformal_factor");
  for (Vertex_index v : s.extrema) {
    Json& x = extrema.emplace_back(Json{{"vertex", input_index[v]}, {"point", point(input_point[v])}});
    if (has_phi) x["conformal_factor"] = phi[v];
  }
  j["extrema_vertices"] = extrema;
  Json bones = Json::array();
  for (const Bone& b : s.skeleton.bones)
    bones.push_back({{"head", point(normalization.to_input(b.head))},
                     {"tail", point(normalization.to_input(b.tail))}});
  j["bone_segments"] = bones;
  return j;
}

Json timings_json(const std::vector<Stage_timing>& timings) {
  Json j = Json::object();
  double total = 0;
  for (const Stage_timing& t : timings) {
    j[t.stage] = t.seconds;
    total += t.seconds;
  }
  j["total"] = total;
  return j;
}

Json local_seams_json(const Local_seam_result& r, const Developable_patch_options& o, std::size_t sliver_seam_edges) {
  Json j;
  j["tester"] = tester_name(o.tester);
  j["measure"] = o.local.test.measure == Area_measure::absolute ? "absolute" : "expansion";
  j["threshold"] = o.local.test.threshold;
  j["tests"] = r.tests;
  j["rejected_by_bound"] = r.rejected_by_bound;
  j["split_method"] = o.local.split == Split_method::straight ? "straight" : "isoline";
  j["peel"] = o.local.peel == Peel_direction::along ? "along" : "across";
  j["merged_sliver_seam_edges"] = sliver_seam_edges;
  j["darts"] = r.darts;
  j["straight_splits"] = r.straight_splits;
  j["isoline_splits"] = r.isoline_splits;
  j["chord_splits"] = r.chord_splits;
  j["halving_splits"] = r.halving_splits;
  j["local_seam_edges"] = r.local_seam_edges;
  j["disc_cut_edges"] = r.disc_cut_edges;
  return j;
}

Json seam_removal_json(const Seam_removal_result& r, std::size_t pieces_before,
                       std::size_t pieces_after) {
  Json j;
  j["strategy"] = r.strategy;
  j["pieces_before"] = pieces_before;
  j["pieces_after"] = pieces_after;
  j["segments_before"] = r.segments_before;
  j["segments_after"] = r.segments_after;
  j["hard_segments"] = r.hard_segments;
  j["removed_segments"] = r.removed_segments;
  j["absorbed_small_pieces"] = r.absorbed_small;
  j["recut_small_pieces"] = r.recut_small;
  j["darted_small_pieces"] = r.darted_small;
  j["dissolved_small_pieces"] = r.dissolved_small;
  j["closed_dart_unions"] = r.closed_dart_unions;
  j["darted_merges"] = r.darted_merges;
  j["reshaped_pairs"] = r.reshaped_pairs;
  j["tests"] = r.tests;
  j["rejected_by_bound"] = r.rejected_early;
  j["rejected_containing_failure"] = r.rejected_containing_failure;
  j["refused_for_shape"] = r.refused_for_shape;
  j["shape_budget"] = r.shape_budget;
  j["min_solidity"] = r.min_solidity;
  j["max_outline_ratio"] = r.max_outline_ratio;
  return j;
}

Json pieces_json(const std::vector<Flattened_patch>& pieces, const std::vector<io::Piece_measure>& measures,
                 const Pattern_check& check, const Developable_patch_options& o, const Piece_units& units) {
  const bool absolute = o.local.test.measure == Area_measure::absolute;
  Json j;
  double worst = 0, total_area = 0;
  std::size_t flipped = 0, small = 0, narrow = 0, necked = 0;
  for (const io::Piece_measure& m : measures) total_area += m.area;
  const double narrow_width = 2 * units.allowance_mm;  // narrower: the allowances meet
  Json list = Json::array();
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const io::Piece_measure& m = measures[k];
    const Piece_shape& shape = check.shapes[k];
    const double delta = absolute ? m.max_abs_change : m.max_expansion;
    const double narrowest = shape.narrowest * units.millimetres_per_working_unit;
    const double width = shape.width * units.millimetres_per_working_unit;
    worst = std::max(worst, delta);
    flipped += m.flipped_faces;
    small += pieces[k].faces.size() < 10 || m.area < 0.005 * total_area;
    narrow += width < narrow_width;
    necked += narrowest < narrow_width;
    Json& piece = list.emplace_back(Json{{"piece", k},
                                         {"faces", pieces[k].faces.size()},
                                         {"area", m.area},
                                         {"delta", delta},
                                         {"flipped_faces", m.flipped_faces},
                                         {"tester", pieces[k].tester},
                                         {"solidity", shape.solidity},
                                         {"outline_ratio", shape.outline_ratio}});
    piece["width_mm"] = width;
    // null: no two parts of the outline face each other across the piece
    piece["narrowest_neck_mm"] = std::isfinite(narrowest) ? Json(narrowest) : Json();
  }
  j["count"] = pieces.size();
  j["worst_delta"] = worst;
  j["flipped_faces"] = flipped;
  const Piece_shape_summary& s = check.shape;
  const double narrowest = s.narrowest * units.millimetres_per_working_unit;
  j["shape"] = {{"solidity_mean", s.solidity_mean},
                {"solidity_min", s.solidity_min},
                {"outline_ratio_mean", s.outline_ratio_mean},
                {"outline_ratio_max", s.outline_ratio_max},
                {"pieces_solidity_below_0.6", s.spiky_pieces},
                {"area_share_solidity_below_0.6", s.spiky_area_share},
                {"small_pieces", small},
                {"width_min_mm", s.width_min * units.millimetres_per_working_unit},
                {"pieces_narrower_than_two_allowances", narrow},
                {"narrowest_neck_mm", std::isfinite(narrowest) ? Json(narrowest) : Json()},
                {"pieces_with_a_neck_under_two_allowances", necked}};
  j["list"] = list;
  return j;
}

Json outline_teeth_json(const Outline_teeth_result& r) {
  return Json{{"teeth", r.teeth},
              {"moved", r.moved},
              {"sweeps", r.sweeps},
              {"seam_length_before", r.seam_length_before},
              {"seam_length_after", r.seam_length_after}};
}

Json piece_splitting_json(const Piece_splitting_result& r) {
  return Json{{"pieces_tried", r.tried},
              {"chords_traced", r.chords_traced},
              {"cuts", r.split},
              {"parts_given_to_a_neighbour", r.exchanged},
              {"tests", r.tests},
              {"seam_length_added", r.seam_length_added}};
}

Json seam_curves_json(const Seam_curve_result& r) {
  return Json{{"segments", r.curves},
              {"smoothed", r.smoothed_curves},
              {"kept_hard_or_crease", r.hard_curves},
              {"kept_for_discs", r.kept_curves},
              {"pieces_that_gave_curves_back", r.restored_pieces},
              {"curves_given_back", r.undone_curves},
              {"darts", r.darts},
              {"straight_darts", r.straight_darts},
              {"other_slits", r.slit_segments},
              {"straight_slits", r.straight_slits},
              {"darts_given_back", r.restored_darts},
              {"added_vertices", r.added_vertices},
              {"added_faces", r.added_faces}};
}

Json scrap_absorption_json(const Final_flattening_result& r) {
  return Json{{"absorbed_small_pieces", r.absorbed_small},
              {"recut_small_pieces", r.recut_small},
              {"darted_small_pieces", r.darted_small},
              {"dissolved_small_pieces", r.dissolved_small},
              {"closed_dart_unions", r.closed_dart_unions},
              {"absorption_rounds", r.absorption_rounds}};
}

Json seam_straightening_json(const Seam_straightening_result& r) {
  Json j;
  j["segments"] = r.segments;
  j["tried"] = r.tried;
  j["straightened"] = r.straightened;
  j["tests"] = r.tests;
  j["weight_before"] = r.cost_before;
  j["weight_after"] = r.cost_after;
  // Roughness: length over smoothed length (the evaluator's seam jaggedness), moved segments.
  j["roughness_before"] = r.smoothed_length_before > 0 ? r.length_before / r.smoothed_length_before : 1.0;
  j["roughness_after"] = r.smoothed_length_after > 0 ? r.length_after / r.smoothed_length_after : 1.0;
  return j;
}

Json final_flattening_json(const Final_flattening_result& r, const Pattern_check& check,
                           const std::vector<Flattened_patch>& pieces) {
  Json j;
  j["worst_seam_mismatch_before"] = r.worst_mismatch_before;
  j["split_rounds"] = r.split_rounds;
  j["split_pieces"] = r.split_pieces;
  j["relaid_pieces"] = r.relaid_pieces;
  j["equalised_pieces"] = r.equalised_pieces;
  j["kept_pieces"] = r.kept_pieces;
  j.update(scrap_absorption_json(r));
  j["scraps_left_alone"] = r.scraps_left_alone;
  j["reshaped_pairs"] = r.reshaped_pairs;
  j["reshapes_given_back"] = r.reshapes_given_back;
  j["teeth"] = r.teeth;
  j["moved_teeth"] = r.moved_teeth;
  j["teeth_given_back"] = r.teeth_given_back;
  // The scraps left, each once, and what stopped the union that came nearest to taking it.
  std::map<Face_index, std::size_t> piece_of;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces) piece_of[f] = k;
  Json scraps = Json::array();
  std::set<std::size_t> listed;
  for (const Scrap_left& left : r.scraps_left) {
    // The piece that holds most of the scrap's faces (the final steps may move a few).
    std::map<std::size_t, std::size_t> held;
    for (Face_index f : left.faces)
      if (const auto k = piece_of.find(f); k != piece_of.end()) ++held[k->second];
    if (held.empty()) continue;
    const auto most = [](const auto& a, const auto& b) { return a.second < b.second; };
    const std::size_t piece = std::max_element(held.begin(), held.end(), most)->first;
    if (!listed.insert(piece).second) continue;
    const auto neighbour = piece_of.find(left.neighbour_face);
    Json s;
    s["piece"] = piece;
    s["obstacle"] = obstacle_name(left.obstacle);
    s["nearest_union_delta"] = std::isfinite(left.delta) ? Json(left.delta) : Json(nullptr);
    const bool other = neighbour != piece_of.end() && neighbour->second != piece;
    s["neighbour"] = other ? Json(neighbour->second) : Json(nullptr);
    scraps.push_back(s);
  }
  j["scraps_left"] = scraps;
  // Checked on the layouts written, every run.
  j["checks"] = {{"flipped_faces", check.flipped_faces},
                 {"self_overlapping_pieces", check.self_overlapping_pieces},
                 {"worst_seam_mismatch", check.worst_seam_mismatch},
                 {"worst_delta", check.worst_delta},
                 {"passed", check.passed()}};
  return j;
}

Json symmetry_json(const std::string& mode, const Mirror_symmetry& symmetry, const Layout_symmetry* layout,
                   const Mirror_pair_merge_result& merged_pairs, const Mirror_half_report* halves, int layout_side, const std::string& note, const Normalization& normalization) {
  auto vector = [](const Vector_3& v) { return Json::array({v.x(), v.y(), v.z()}); };
  // Working = scale · R (input − centre) with R's rows the axes: a working direction n is
  // Rᵀ n in the input.
  auto input_direction = [&normalization](const Vector_3& n) {
    const auto& a = normalization.axes;
    return n.x() * a[0] + n.y() * a[1] + n.z() * a[2];
  };
  auto plane_json = [&](const Mirror_plane& plane) {
    const Point_3 on = normalization.to_input(CGAL::ORIGIN + plane.offset * plane.normal);
    return Json{{"normal", vector(input_direction(plane.normal))},
                {"point", Json::array({on.x(), on.y(), on.z()})}};
  };
  Json j;
  j["mode"] = mode;
  j["plane"] = plane_json(symmetry.plane);
  j["residual"] = symmetry.residual;
  j["max_residual"] = Mirror_symmetry_options{}.max_residual;
  j["symmetric"] = symmetry.symmetric;
  Json candidates = Json::array();
  for (const Mirror_candidate& c : symmetry.candidates) {
    Json x = plane_json(c.plane);
    x["start_normal"] = vector(input_direction(c.start_normal));
    x["residual"] = c.residual;
    x["iterations"] = c.iterations;
    x["cut_length"] = c.cut_length;
    candidates.push_back(x);
  }
  j["candidates"] = candidates;
  j["layout_made_symmetric"] = halves != nullptr;
  if (halves)
    j["halves"] = {{"kept_side", halves->kept_side},
                   {"kept_vertices", halves->kept_vertices},
                   {"plane_vertices", halves->plane_vertices},
                   {"snapped_vertices", halves->snapped_vertices},
                   {"split_edges", halves->split_edges},
                   {"kept_faces", halves->kept_faces},
                   {"layout_from", layout_side == 0 ? "kept half" : "mirrored half"},
                   {"merged_mirror_pairs", merged_pairs.merged},
                   {"merged_with_centre_dart", merged_pairs.darted},
                   {"absorbed_into_symmetric_pieces", merged_pairs.absorbed},
                   {"split_unfoldable_pieces", merged_pairs.split},
                   {"split_for_shape", merged_pairs.split_for_shape}};
  if (!note.empty()) j["note"] = note;
  if (layout)
    j["layout"] = {{"mirrored_area_fraction", layout->mirrored_area_fraction},
                   {"mirror_pairs", layout->mirror_pairs},
                   {"self_mirrored", layout->self_mirrored},
                   {"pieces_to_draw", layout->pieces_to_draw}};
  return j;
}

Json sheet_json(const io::Pattern_sheet& sheet, const io::Sheet_options& options, const io::Page_format& page,
                std::size_t pages) {
  Json j;
  j["units"] = "mm";
  j["millimetres_per_input_unit"] = options.millimetres_per_input_unit;
  j["allowance"] = options.allowance;
  j["notch_spacing"] = options.notch_spacing;
  j["width"] = sheet.width;
  j["height"] = sheet.height;
  j["page"] = page.name;
  j["pdf_pages"] = pages;
  j["pattern_pieces"] = sheet.pieces.size();
  j["fabric_pieces"] = sheet.pieces_to_cut;
  j["worst_seam_mismatch"] = sheet.worst_mismatch;
  j["pieces_disjoint"] = io::pieces_are_disjoint(sheet);
  Json list = Json::array();
  const io::Text_measure measure = io::sheet_text_measure();
  std::size_t labelled_total = 0, sides_total = 0;
  for (const io::Sheet_piece& piece : sheet.pieces) {
    std::size_t notches = piece.notches.size(), darts = 0, labelled = 0;
    for (const auto& side : piece.seams) darts += side.dart;
    // As the sheet draws them: sides that are not darts and carry their label.
    for (const io::Sheet_label& label : io::place_piece_labels(piece, measure))
      labelled += label.side >= 0 && !piece.seams[static_cast<std::size_t>(label.side)].dart;
    labelled_total += labelled;
    sides_total += piece.seams.size() - darts;
    list.push_back({{"name", piece.name},
                    {"copies", piece.copies},
                    {"mirrored_copy", piece.mirrored_copy},
                    {"on_fold", piece.on_fold},
                    {"same_as", piece.also},
                    {"faces", piece.faces},
                    {"area_mm2", piece.area},
                    {"seam_sides", piece.seams.size()},
                    {"dart_sides", darts},
                    {"labelled_sides", labelled},
                    {"notches", notches}});
  }
  j["seam_sides"] = sides_total;  // not counting darts
  j["labelled_seam_sides"] = labelled_total;
  j["pieces"] = list;
  return j;
}

}  // namespace plushseg::tool
