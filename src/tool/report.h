// SPDX-License-Identifier: GPL-3.0-or-later
//
// report.json: what the tool read, what it did, with which parameters, and how long each stage
// took. Keys keep their insertion order so that reports diff cleanly.
#pragma once

#include <plushseg/pipeline.h>
#include <plushseg_io/pattern_sheet.h>
#include <plushseg_io/patterns_obj.h>
#include <plushseg_io/sheet_drawing.h>
#include <plushseg_io/sheet_labels.h>

#include <nlohmann/json.hpp>

#include <string>

namespace plushseg::tool {

using Json = nlohmann::ordered_json;

Json preparation_json(const Preparation_report& report);
Json structural_parameters_json(const Structural_seam_options& options);
Json structural_seams_json(const Structural_seams& seams, const Surface_mesh& mesh,
                           const Normalization& normalization);
Json timings_json(const std::vector<Stage_timing>& timings);
/// The developability stage: options and counts (with the seam edges of S removed with the
/// slivers they bounded).
Json local_seams_json(const Local_seam_result& result, const Developable_patch_options& options,
                      std::size_t sliver_seam_edges);
/// The seam removal stage: strategy, segment counts before and after, tests.
Json seam_removal_json(const Seam_removal_result& result, std::size_t pieces_before,
                       std::size_t pieces_after);
/// Lengths on the sheet: working units to millimetres, and the seam allowance.
struct Piece_units {
  double millimetres_per_working_unit = 1;
  double allowance_mm = 6;
};
/// Per piece its faces, 3D area, δ and flipped faces as the written patterns measure
/// (`measures`), the tester that passed it, and its shape (`check.shapes`: solidity, outline
/// ratio, narrowest neck or strip in mm); with the worst δ, total flips and the shape totals
/// (area-weighted means, spiky, small and narrow pieces).
Json pieces_json(const std::vector<Flattened_patch>& pieces, const std::vector<io::Piece_measure>& measures,
                 const Pattern_check& check, const Developable_patch_options& options, const Piece_units& units);

/// Seam straightening: segments moved, and their summed W before and after.
Json seam_straightening_json(const Seam_straightening_result& result);
/// Outline teeth: found, moved, sweeps, and the seams' 3D length before and after.
Json outline_teeth_json(const Outline_teeth_result& result);
/// Neck splitting: pieces tried, chords traced, cuts made on their own and with the part cut
/// off given to a neighbour, flattenings, and the seam length added.
Json piece_splitting_json(const Piece_splitting_result& result);
Json seam_curves_json(const Seam_curve_result& result);
/// What a scrap absorption did (absorb_scraps(), and the final flattening's): scraps merged
/// whole, cut anew, with darts, shared out; unions that passed with a crossing dart sewn shut;
/// passes.
Json scrap_absorption_json(const Final_flattening_result& result);
/// The final flattening: what it did, the scraps it left (by their index in `pieces`) with what
/// stopped each one's nearest union, and the checks every run makes on the written layouts.
Json final_flattening_json(const Final_flattening_result& result, const Pattern_check& check,
                           const std::vector<Flattened_patch>& pieces);
/// The mirror plane (input coordinates: its unit normal and the point of it nearest the
/// working frame's centre), its residual and the decision, each start ICP refined, whether
/// the layout was made symmetric (`halves`: the cut that made the mesh so; `layout_side`: the
/// half whose pieces became the layout, Mirror_half_remap::layout_side) or why not
/// (`note`), and, with the pieces, how much of the layout mirrors onto itself.
Json symmetry_json(const std::string& mode, const Mirror_symmetry& symmetry, const Layout_symmetry* layout,
                   const Mirror_pair_merge_result& merged_pairs, const Mirror_half_report* halves, int layout_side, const std::string& note, const Normalization& normalization);
/// The sewing sheet: units, scale, allowance, size, pages, pieces with their cut counts.
Json sheet_json(const io::Pattern_sheet& sheet, const io::Sheet_options& options, const io::Page_format& page,
                std::size_t pages);

}  // namespace plushseg::tool
