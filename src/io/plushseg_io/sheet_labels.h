// SPDX-License-Identifier: GPL-3.0-or-later
//
// Where the texts of a sheet piece go: its name and cut count, the grain line's label, and a
// label per seam side ("A1 ↔ C3") inside the sewing line at the side's middle. A piece of a
// curved part has many short sides and darts (triceratops at 30 cm: darts of 3.6 mm median
// length, up to 26 on one piece), and a label drawn at every side's middle lands on its
// neighbours' until none can be read. So the labels are placed one by one, the name first and
// then the longest sides: a label that would touch one already placed moves along its side, is
// set smaller, goes into the seam allowance, or is left out. A dart gets one label ("dart")
// for its two sides; its fold line and tip, drawn anyway, show which sides close it.
#pragma once

#include <plushseg_io/pattern_sheet.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace plushseg::io {

/// A text box on the sheet (millimetres, the sheet's y axis up): centred at `at`, its baseline
/// along `direction` (unit), `width` × `height` at font size `size`.
struct Sheet_label {
  std::string text;
  Point_2 at;
  Vector_2 direction = Vector_2(1, 0);
  double size = 0;
  double width = 0, height = 0;
  bool bold = false;
  /// The seam side it names (index in Sheet_piece::seams), or −1 for the name, the cut count
  /// and the grain label.
  int side = -1;
};

/// A dart of a sheet piece: its two sides (indices in Sheet_piece::seams), the middle of its
/// mouth on the sewing line, and its tip.
struct Sheet_dart {
  std::size_t side_a = 0, side_b = 0;
  Point_2 mouth, tip;
};

/// The piece's darts, each once, in the order of their first side (a centre dart on the fold:
/// its one drawn side twice, mouth at its tip).
std::vector<Sheet_dart> piece_darts(const Sheet_piece& piece);

/// Width and height (mm) of `text` at font size `size` (mm).
using Text_measure = std::function<std::pair<double, double>(const std::string& text, double size, bool bold)>;

/// The font the sheet is drawn in (DejaVu Sans), measured with cairo.
Text_measure sheet_text_measure();

struct Sheet_label_options {
  double seam_size = 2.6;       ///< font size of the seam labels, mm
  double min_seam_size = 1.8;   ///< a label that does not fit may be set down to this size
  double inset = 3.2;           ///< mm from the sewing line to a seam label's centre
  double clearance = 0.4;       ///< mm kept between two labels
};

/// The piece's labels, none touching another (within `clearance`): the name, the cut count and
/// "(also …)", the grain label, then the seam sides' labels, longest side first, each at its
/// side's middle, else a third of the way from either end, at the full size and then at
/// `min_seam_size`, clear of the darts' fold lines and tips too; then the same outside the
/// sewing line, in the seam allowance (not for darts); the sides for which none of those fits
/// go without.
std::vector<Sheet_label> place_piece_labels(const Sheet_piece& piece, const Text_measure& measure,
                                            const Sheet_label_options& options = {});

/// The cut count as the sheet prints it: "cut 1", "cut 2, one reversed".
std::string cut_text(const Sheet_piece& piece);

/// Whether two labels' boxes, each grown by `clearance` / 2, overlap.
bool labels_overlap(const Sheet_label& a, const Sheet_label& b, double clearance = 0);

}  // namespace plushseg::io
