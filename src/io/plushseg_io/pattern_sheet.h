// SPDX-License-Identifier: GPL-3.0-or-later
//
// The sewing sheet (stage 11 of DESIGN.md): every piece at true size in millimetres, with its
// sewing line, its cutting line a seam allowance outside (Clipper's polygon offset), notches
// where the two sides of each seam meet at the same arc length, seam labels shared by the two
// sides (A1 ↔ C3), a name and a cut count ("cut 2, one reversed" for mirror-identical
// pieces, drawn once; "on fold" for a symmetric piece drawn as its half), and a grain-line
// arrow; pieces rotated to their smallest bounding box
// and packed without overlap, with a 5 cm check square.
#pragma once

#include <plushseg/local_seams.h>
#include <plushseg/mesh_preparation.h>

#include <string>
#include <utility>
#include <vector>

namespace plushseg::io {

struct Sheet_options {
  double millimetres_per_input_unit = 1.0;  ///< --size, or 1 (file units are millimetres)
  double allowance = 6.0;                   ///< mm
  double notch_spacing = 50.0;              ///< mm, between notches along a seam
  double gap = 6.0;                         ///< mm between packed pieces
  /// mm of the strip the pieces are packed into; 0: about square, in whole page widths
  double sheet_width = 0;
  double page_width = 190;                  ///< printable width of a page, mm (for the above)
  Vector_3 up = Vector_3(0, 1, 0);          ///< the model's up, input coordinates (grain line)
  /// A piece across the mirror plane (faces of both sides of make_mirror_symmetric()'s
  /// "f:mirror_side") whose outline mirrors onto itself across the plane's line in its layout
  /// is drawn as its half, to be placed on the fold of the fabric: cut once, half the drawing.
  bool place_on_fold = true;
  /// mm: how far the outline may lie from its mirror image for that (the sewing line moves
  /// by at most this much where the half is unfolded).
  double fold_tolerance = 0.5;
  /// The shortest fold laid on the fabric's fold, as a share of the piece's extent along it
  /// (a deep centre dart or a notch leaves a stub): as Mirror_pair_merge_options::min_fold_share,
  /// which cuts the pieces that fail it in two.
  double min_fold_share = 0.3;
};

struct Sheet_seam_side {
  std::string label;    ///< "A1": this side
  /// The sides it is sewn to ("C3"); more than one when this piece is cut more than once
  /// (each copy's side goes to its own partner); none on the mesh border (a hem).
  std::vector<std::string> partners;
  bool dart = false;    ///< both sides on this piece: a dart
  std::vector<Point_2> line;  ///< along the sewing line, in the piece's direction
  double length = 0;          ///< mm, in the plane
  double length_3d = 0;       ///< mm, on the model
  std::vector<double> notch_arc;  ///< mm along `line` of this side's notches (its start is one; a dart: none)
  /// On a piece placed on the fold: the side runs on across the fold, and `line` is its half
  /// up to it (unfolded, its mirror half continues it).
  bool to_fold = false;
};

struct Sheet_notch {
  Point_2 at;         ///< on the sewing line
  Vector_2 outward;   ///< unit, towards the cutting line
};

struct Sheet_piece {
  std::string name;  ///< "A", "B", ...
  int copies = 1;
  bool mirrored_copy = false;  ///< the second copy is cut reversed
  std::vector<std::string> also;  ///< names of the identical pieces not drawn
  std::size_t faces = 0;
  double area = 0;  ///< mm², on the model
  std::vector<Point_2> sewing;                 ///< closed, counter-clockwise
  std::vector<std::vector<Point_2>> cutting;   ///< the allowance outline(s)
  std::vector<Sheet_seam_side> seams;
  std::vector<Sheet_notch> notches;
  Point_2 label_at;
  Point_2 grain_from, grain_to;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  ///< of the cutting outline, on the sheet
  /// Drawn as its half, placed on the fold (Sheet_options::place_on_fold): the fold runs from
  /// `fold_from` to `fold_to` along the cutting line's edge, the sewing line's closing edge
  /// lies on it, and neither line is drawn along it. Its sides' labels name both halves (a
  /// side and its mirror image share one), as the copies of a piece cut more than once do; a
  /// centre dart's side names itself.
  bool on_fold = false;
  Point_2 fold_from, fold_to;
};

struct Pattern_sheet {
  std::vector<Sheet_piece> pieces;  ///< the ones drawn, placed
  std::vector<std::size_t> drawn_as;  ///< for every final piece, the drawn piece it is cut from
  std::size_t pieces_to_cut = 0;    ///< counting copies
  double width = 0, height = 0;     ///< mm: what the pieces and the check square take
  Point_2 check_square;             ///< lower-left corner of the 5 cm square
  double check_size = 50;           ///< mm
  double allowance = 6;
  double worst_mismatch = 0;        ///< max over seams of |L₁ − L₂| / mean, in the plane
};

/// The point at arc length `s` along the polyline `line` (clamped to its ends), with the unit
/// direction of the line there.
std::pair<Point_2, Vector_2> point_along_line(const std::vector<Point_2>& line, double s);

/// Builds the sheet from the final pieces (their flattenings in working units) and the seams
/// that cut them ("e:seam", "v:seam" on the prepared mesh).
/// \throw Invalid_argument if the mesh lacks those maps.
Pattern_sheet make_pattern_sheet(const Prepared_mesh& prepared,
                                 const std::vector<Flattened_patch>& pieces,
                                 const Sheet_options& options);

/// True when no two pieces' cutting outlines overlap (checked with Clipper).
bool pieces_are_disjoint(const Pattern_sheet& sheet);

}  // namespace plushseg::io
