// SPDX-License-Identifier: GPL-3.0-or-later
//
// Draws a Pattern_sheet with cairo: patterns.svg at true size (the document in millimetres)
// and patterns.pdf tiled onto printer pages with margins, page numbers, a page map and
// alignment marks, so that the pages can be taped together.
#pragma once

#include <plushseg_io/pattern_sheet.h>

#include <ostream>
#include <string>
#include <vector>

namespace plushseg::io {

struct Page_format {
  std::string name = "a4";
  double width = 210, height = 297;  ///< mm
  double margin = 10;                ///< mm, on every side
  double printable_width() const { return width - 2 * margin; }
  double printable_height() const { return height - 2 * margin; }
};

/// "a4" or "letter". \throw Invalid_argument otherwise.
Page_format page_format(const std::string& name);

/// Which printable tiles of the sheet carry something (pieces or the check square); the
/// others are not printed. Row 0 is the top of the sheet.
struct Sheet_tiling {
  int columns = 0, rows = 0;
  std::vector<std::vector<bool>> used;  ///< [row][column]
  std::size_t printed_tiles() const;
};
Sheet_tiling tile_sheet(const Pattern_sheet& sheet, const Page_format& page);

/// patterns.svg: the sheet at true size, width and height in mm.
void write_sheet_svg(std::ostream& out, const Pattern_sheet& sheet, const std::string& title);

/// patterns.pdf: page 1 is the page map and cutting list, then one page per printed tile.
/// Returns the number of pages written.
std::size_t write_sheet_pdf(std::ostream& out, const Pattern_sheet& sheet, const Page_format& page,
                            const std::string& title);

/// The colour of drawn piece k, shared by the sheet and the pictures (RGB in [0, 1]).
std::array<double, 3> piece_colour(std::size_t k);

}  // namespace plushseg::io
