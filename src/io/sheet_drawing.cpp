// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/sheet_drawing.h>
#include <plushseg_io/sheet_labels.h>

#include <plushseg/errors.h>

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace plushseg::io {

namespace {

constexpr double points_per_mm = 72.0 / 25.4;

cairo_status_t write_to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto& out = *static_cast<std::ostream*>(closure);
  out.write(reinterpret_cast<const char*>(data), length);
  return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

void check(cairo_surface_t* surface, const char* what) {
  cairo_surface_flush(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(status));
}

// Text centred at (x, y) in the current user space (mm), turned by `angle`.
void centred_text(cairo_t* cr, const std::string& text, double x, double y, double size, double angle = 0,
                  bool bold = false) {
  cairo_save(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -(e.width / 2 + e.x_bearing), -(e.height / 2 + e.y_bearing));
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

void left_text(cairo_t* cr, const std::string& text, double x, double y, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

std::string join(const std::vector<std::string>& parts, const std::string& with) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : with) + p;
  return out;
}

// Draws the sheet in millimetres, the sheet's y axis pointing up the page.
class Sheet_painter {
 public:
  Sheet_painter(cairo_t* cr, const Pattern_sheet& sheet) : cr_(cr), sheet_(sheet), measure_(sheet_text_measure()) {}

  void draw() {
    for (std::size_t k = 0; k < sheet_.pieces.size(); ++k) draw_piece(sheet_.pieces[k], piece_colour(k));
    draw_check_square();
  }

 private:
  double x(const Point_2& p) const { return p.x(); }
  double y(const Point_2& p) const { return sheet_.height - p.y(); }
  void path(const std::vector<Point_2>& polygon, bool closed) {
    cairo_new_path(cr_);
    for (const Point_2& p : polygon) cairo_line_to(cr_, x(p), y(p));
    if (closed) cairo_close_path(cr_);
  }
  // Angle of a sheet direction on the page, turned to read upright.
  double upright(const Vector_2& d) const {
    double a = std::atan2(-d.y(), d.x());
    if (a > M_PI / 2) a -= M_PI;
    if (a < -M_PI / 2) a += M_PI;
    return a;
  }

  // A closed outline without its edges along the fold (none is cut there).
  void open_outline(const std::vector<Point_2>& polygon, const Sheet_piece& piece) {
    const Vector_2 along = piece.fold_to - piece.fold_from;
    const double l = std::sqrt(along.squared_length());
    const auto on_fold = [&](const Point_2& p) {
      const Vector_2 v = p - piece.fold_from;
      return l > 0 && std::abs(along.x() * v.y() - along.y() * v.x()) / l < 0.01;  // mm
    };
    cairo_new_path(cr_);
    const std::size_t n = polygon.size();
    std::size_t start = 0;  // a point off the fold, where the line can begin
    while (start < n && on_fold(polygon[start])) ++start;
    if (start == n) return;
    cairo_move_to(cr_, x(polygon[start]), y(polygon[start]));
    for (std::size_t i = 1; i <= n; ++i) {
      const Point_2 &p = polygon[(start + i - 1) % n], &q = polygon[(start + i) % n];
      if (on_fold(p) && on_fold(q)) {
        cairo_move_to(cr_, x(q), y(q));
      } else {
        cairo_line_to(cr_, x(q), y(q));
      }
    }
  }
  // The fold: a dash-dot line with arrows from inside the piece pointing onto it.
  void draw_fold(const Sheet_piece& piece) {
    const Point_2 &from = piece.fold_from, &to = piece.fold_to;
    const double l = std::sqrt(CGAL::squared_distance(from, to));
    if (!(l > 0)) return;
    const Vector_2 d = (to - from) / l, inward(-d.y(), d.x());
    const double dash[] = {4.0, 1.0, 0.8, 1.0};
    cairo_set_dash(cr_, dash, 4, 0);
    cairo_set_line_width(cr_, 0.5);
    cairo_move_to(cr_, x(from), y(from));
    cairo_line_to(cr_, x(to), y(to));
    cairo_stroke(cr_);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_set_line_width(cr_, 0.3);
    const double reach = std::min(6.0, l / 3), head = std::min(1.5, reach / 3);
    for (double t : {0.15, 0.85}) {
      const Point_2 tip = from + t * l * d, tail = tip + reach * inward;
      cairo_move_to(cr_, x(tail), y(tail));
      cairo_line_to(cr_, x(tip), y(tip));
      for (double s : {-1.0, 1.0}) {
        const Point_2 barb = tip + head * inward + s * 0.6 * head * d;
        cairo_move_to(cr_, x(tip), y(tip));
        cairo_line_to(cr_, x(barb), y(barb));
      }
    }
    cairo_stroke(cr_);
  }

  void draw_piece(const Sheet_piece& piece, const std::array<double, 3>& colour) {
    // A light tint inside the sewing line, then the lines.
    path(piece.sewing, true);
    cairo_set_source_rgba(cr_, colour[0], colour[1], colour[2], 0.18);
    cairo_fill(cr_);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 0.35);
    for (const auto& cut : piece.cutting) {
      if (piece.on_fold) {
        open_outline(cut, piece);
      } else {
        path(cut, true);
      }
      cairo_stroke(cr_);
    }
    if (piece.on_fold) draw_fold(piece);
    const double dash[] = {2.0, 1.2};
    cairo_set_dash(cr_, dash, 2, 0);
    cairo_set_line_width(cr_, 0.25);
    path(piece.sewing, !piece.on_fold);  // on the fold, its closing edge is the fold
    cairo_stroke(cr_);
    cairo_set_dash(cr_, nullptr, 0, 0);
    // Notches: a slit from the sewing line through the allowance.
    cairo_set_line_width(cr_, 0.35);
    for (const Sheet_notch& n : piece.notches) {
      const Point_2 to = n.at + (sheet_.allowance + 0.5) * n.outward;
      cairo_move_to(cr_, x(n.at), y(n.at));
      cairo_line_to(cr_, x(to), y(to));
      cairo_stroke(cr_);
    }
    // Darts: fold line and tip.
    for (const Sheet_dart& dart : piece_darts(piece)) {
      const double dots[] = {0.6, 0.9};
      cairo_set_source_rgb(cr_, 0, 0, 0);
      cairo_set_dash(cr_, dots, 2, 0);
      cairo_set_line_width(cr_, 0.25);
      cairo_move_to(cr_, x(dart.mouth), y(dart.mouth));
      cairo_line_to(cr_, x(dart.tip), y(dart.tip));
      cairo_stroke(cr_);
      cairo_set_dash(cr_, nullptr, 0, 0);
      cairo_arc(cr_, x(dart.tip), y(dart.tip), 0.8, 0, 2 * M_PI);
      cairo_fill(cr_);
    }
    // Grain line: an arrow pointing down the toy (the way the pile strokes).
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 0.3);
    const Point_2 &from = piece.grain_from, &to = piece.grain_to;
    cairo_move_to(cr_, x(from), y(from));
    cairo_line_to(cr_, x(to), y(to));
    cairo_stroke(cr_);
    const double length = std::sqrt(CGAL::squared_distance(from, to));
    if (length > 0) {
      const Vector_2 d = (to - from) / length, n(-d.y(), d.x());
      const double head = std::min(4.0, length / 4);
      for (const Point_2& q : {to - head * d + 0.5 * head * n, to - head * d - 0.5 * head * n}) {
        cairo_move_to(cr_, x(to), y(to));
        cairo_line_to(cr_, x(q), y(q));
      }
      cairo_stroke(cr_);
    }
    // The texts, placed so that none covers another (sheet_labels.h).
    for (const Sheet_label& label : place_piece_labels(piece, measure_)) {
      const double grey = label.side >= 0 ? 0.1 : 0.0;  // seam labels a shade lighter
      cairo_set_source_rgb(cr_, grey, grey, grey);
      centred_text(cr_, label.text, x(label.at), y(label.at), label.size, upright(label.direction), label.bold);
    }
  }

  void draw_check_square() {
    const Point_2& c = sheet_.check_square;
    const double s = sheet_.check_size;
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 0.3);
    cairo_rectangle(cr_, x(c), y(c) - s, s, s);
    cairo_stroke(cr_);
    centred_text(cr_, "5 cm check square", x(c) + s / 2, y(c) - s / 2 - 3, 3.2);
    centred_text(cr_, "measure: 50 mm", x(c) + s / 2, y(c) - s / 2 + 2, 2.6);
    std::ostringstream units;
    units << "all sizes in mm; cutting line = sewing line + " << sheet_.allowance << " mm";
    centred_text(cr_, units.str(), x(c) + s / 2, y(c) + 5, 2.2);
    centred_text(cr_, "sew along the dashed line, match notches", x(c) + s / 2, y(c) + 8.5, 2.2);
  }

  cairo_t* cr_;
  const Pattern_sheet& sheet_;
  Text_measure measure_;
};

}  // namespace

std::array<double, 3> piece_colour(std::size_t k) {
  // Hues a golden angle apart, at two lightnesses: neighbours in numbering differ clearly.
  const double h = std::fmod(0.61803398875 * static_cast<double>(k) + 0.08, 1.0) * 6;
  const double s = k % 2 ? 0.45 : 0.6, v = k % 3 == 2 ? 0.78 : 0.92;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

Page_format page_format(const std::string& name) {
  Page_format page;
  page.name = name;
  if (name == "a4") return page;
  if (name == "letter") {
    page.width = 215.9;
    page.height = 279.4;
    return page;
  }
  throw Invalid_argument("unknown page format '" + name + "' (a4 or letter)");
}

std::size_t Sheet_tiling::printed_tiles() const {
  std::size_t n = 0;
  for (const auto& row : used) n += static_cast<std::size_t>(std::count(row.begin(), row.end(), true));
  return n;
}

Sheet_tiling tile_sheet(const Pattern_sheet& sheet, const Page_format& page) {
  const double pw = page.printable_width(), ph = page.printable_height();
  Sheet_tiling tiling;
  tiling.columns = std::max(1, static_cast<int>(std::ceil(sheet.width / pw - 1e-9)));
  tiling.rows = std::max(1, static_cast<int>(std::ceil(sheet.height / ph - 1e-9)));
  tiling.used.assign(tiling.rows, std::vector<bool>(tiling.columns, false));
  // Page rectangles, row 0 at the top (sheet y = height).
  auto mark = [&](double x0, double y0, double x1, double y1) {
    for (int r = 0; r < tiling.rows; ++r)
      for (int c = 0; c < tiling.columns; ++c) {
        const double px0 = c * pw, px1 = px0 + pw;
        const double py1 = sheet.height - r * ph, py0 = py1 - ph;
        if (x1 > px0 && x0 < px1 && y1 > py0 && y0 < py1) tiling.used[r][c] = true;
      }
  };
  for (const Sheet_piece& piece : sheet.pieces) mark(piece.min_x, piece.min_y, piece.max_x, piece.max_y);
  const Point_2& c = sheet.check_square;
  mark(c.x(), c.y() - 10, c.x() + sheet.check_size, c.y() + sheet.check_size);
  return tiling;
}

void write_sheet_svg(std::ostream& out, const Pattern_sheet& sheet, const std::string& title) {
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(write_to_stream, &out, sheet.width, sheet.height);
  cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_MM);  // user units are mm
  cairo_t* cr = cairo_create(surface);
  Sheet_painter(cr, sheet).draw();
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  left_text(cr, title + " \u2014 true size, millimetres", 4, 6, 3.5);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  check(surface, "patterns.svg");
  cairo_surface_destroy(surface);
}

std::size_t write_sheet_pdf(std::ostream& out, const Pattern_sheet& sheet, const Page_format& page,
                            const std::string& title) {
  const Sheet_tiling tiling = tile_sheet(sheet, page);
  const double pw = page.printable_width(), ph = page.printable_height(), m = page.margin;
  // Page numbers of the printed tiles, row by row.
  std::vector<std::vector<int>> number(tiling.rows, std::vector<int>(tiling.columns, 0));
  int pages = 1;
  for (int r = 0; r < tiling.rows; ++r)
    for (int c = 0; c < tiling.columns; ++c)
      if (tiling.used[r][c]) number[r][c] = ++pages;

  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(
      write_to_stream, &out, page.width * points_per_mm, page.height * points_per_mm);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, (title + " sewing pattern").c_str());
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "plushseg");
  // No creation date: the same input gives the same bytes.
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "");
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, points_per_mm, points_per_mm);

  // Page 1: what to print, how the pages go together, and what to cut.
  cairo_set_source_rgb(cr, 0, 0, 0);
  left_text(cr, title + " \u2014 plush sewing pattern", m, m + 6, 6, true);
  {
    std::ostringstream text;
    text << "Print pages 2\u2013" << pages << " at 100 % (actual size, no fit to page) on " << page.name
         << ". Check the 5 cm square. Sizes in mm.";
    left_text(cr, text.str(), m, m + 13, 3.2);
    std::ostringstream more;
    more << "Trim or overlap the margins and tape the pages edge to edge, matching the marks. Seam "
            "allowance "
         << sheet.allowance << " mm is included.";
    left_text(cr, more.str(), m, m + 18, 3.2);
  }
  // The page map: the sheet scaled into the upper part of the page with the tile grid.
  const double map_top = m + 24, map_height = ph * 0.55 - 24;
  const double scale = std::min(pw / (tiling.columns * pw), map_height / (tiling.rows * ph));
  cairo_save(cr);
  cairo_translate(cr, m, map_top);
  cairo_scale(cr, scale, scale);
  cairo_save(cr);  // the sheet's top at the grid's top
  cairo_rectangle(cr, 0, 0, sheet.width, sheet.height);
  cairo_clip(cr);
  for (std::size_t k = 0; k < sheet.pieces.size(); ++k) {
    const auto colour = piece_colour(k);
    cairo_new_path(cr);
    for (const Point_2& p : sheet.pieces[k].cutting.front()) cairo_line_to(cr, p.x(), sheet.height - p.y());
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, colour[0], colour[1], colour[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 0.3 / scale);
    cairo_stroke(cr);
    const Sheet_piece& piece = sheet.pieces[k];
    centred_text(cr, piece.name, (piece.min_x + piece.max_x) / 2, sheet.height - (piece.min_y + piece.max_y) / 2,
                 3.0 / scale);
  }
  cairo_restore(cr);
  for (int r = 0; r < tiling.rows; ++r)
    for (int c = 0; c < tiling.columns; ++c) {
      cairo_rectangle(cr, c * pw, r * ph, pw, ph);
      cairo_set_source_rgba(cr, 0.2, 0.2, 0.8, 1);
      cairo_set_line_width(cr, 0.4 / scale);
      cairo_stroke(cr);
      const std::string label = number[r][c] ? "page " + std::to_string(number[r][c]) : "(not printed)";
      cairo_set_source_rgb(cr, 0.2, 0.2, 0.8);
      centred_text(cr, label, c * pw + pw / 2, r * ph + 8 / scale, 3.2 / scale);
    }
  cairo_restore(cr);
  // The cutting list, in columns.
  {
    const double top = map_top + std::max(map_height, 0.0) + 12;
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::ostringstream heading;
    heading << "Cutting list: " << sheet.pieces.size() << " pattern pieces, " << sheet.pieces_to_cut
            << " fabric pieces";
    left_text(cr, heading.str(), m, top, 4, true);
    const double bottom = page.height - m - 8;
    const int columns = 3;
    const std::size_t per_column = std::max<std::size_t>(1, (sheet.pieces.size() + columns - 1) / columns);
    const double line = std::min(4.5, (bottom - top - 6) / static_cast<double>(per_column));
    for (std::size_t k = 0; k < sheet.pieces.size(); ++k) {
      const Sheet_piece& piece = sheet.pieces[k];
      std::string text = piece.name + ": " + cut_text(piece);
      if (!piece.also.empty()) text += " (= " + join(piece.also, ", ") + ")";
      const double xk = m + static_cast<double>(k / per_column) * (pw / columns);
      const double yk = top + 6 + static_cast<double>(k % per_column) * line;
      left_text(cr, text, xk, yk, std::min(3.2, line * 0.8));
    }
    left_text(cr, "page 1 of " + std::to_string(pages) + " \u2014 page map", m, page.height - m / 2, 3);
  }
  cairo_show_page(cr);

  // The tiles.
  for (int r = 0; r < tiling.rows; ++r)
    for (int c = 0; c < tiling.columns; ++c) {
      if (!number[r][c]) continue;
      cairo_save(cr);
      cairo_rectangle(cr, m, m, pw, ph);
      cairo_clip(cr);
      // The tile (sheet x, and y downwards from the sheet's top) onto the printable area.
      cairo_translate(cr, m - c * pw, m - r * ph);
      Sheet_painter(cr, sheet).draw();
      cairo_restore(cr);
      // The tile's edge and alignment marks: corner crosses and, on every edge that meets
      // another printed page, a triangle naming it.
      cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
      cairo_set_line_width(cr, 0.2);
      cairo_rectangle(cr, m, m, pw, ph);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 0.3);
      for (const double cx : {m, m + pw})
        for (const double cy : {m, m + ph}) {
          cairo_move_to(cr, cx - 5, cy);
          cairo_line_to(cr, cx + 5, cy);
          cairo_move_to(cr, cx, cy - 5);
          cairo_line_to(cr, cx, cy + 5);
        }
      cairo_stroke(cr);
      struct Neighbour {
        int dr, dc;
        double x, y;
      };
      const Neighbour neighbours[] = {{-1, 0, m + pw / 2 + 14, m - 2.5},
                                      {1, 0, m + pw / 2 + 14, m + ph + 2.5},
                                      {0, -1, m / 2, m + ph / 2},
                                      {0, 1, m + pw + m / 2, m + ph / 2}};
      for (const Neighbour& n : neighbours) {
        const int rr = r + n.dr, cc = c + n.dc;
        if (rr < 0 || cc < 0 || rr >= tiling.rows || cc >= tiling.columns || !number[rr][cc]) continue;
        const double ex = n.dc == 0 ? m + pw / 2 : (n.dc < 0 ? m : m + pw);
        const double ey = n.dr == 0 ? m + ph / 2 : (n.dr < 0 ? m : m + ph);
        cairo_move_to(cr, ex, ey);
        cairo_line_to(cr, ex - 3 * n.dc + (n.dc == 0 ? -3 : 0), ey - 3 * n.dr + (n.dr == 0 ? -3 : 0));
        cairo_line_to(cr, ex - 3 * n.dc + (n.dc == 0 ? 3 : 0), ey - 3 * n.dr + (n.dr == 0 ? 3 : 0));
        cairo_close_path(cr);
        cairo_fill(cr);
        centred_text(cr, "page " + std::to_string(number[rr][cc]), n.x, n.y, 2.6, n.dc == 0 ? 0 : -M_PI / 2);
      }
      std::ostringstream footer;
      footer << title << " \u2014 page " << number[r][c] << " of " << pages << " \u2014 row " << r + 1
             << ", column " << c + 1 << " \u2014 print at 100 %, mm";
      cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
      centred_text(cr, footer.str(), page.width / 2, page.height - 2.5, 2.6);
      cairo_show_page(cr);
    }
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  check(surface, "patterns.pdf");
  cairo_surface_destroy(surface);
  return static_cast<std::size_t>(pages);
}

}  // namespace plushseg::io
