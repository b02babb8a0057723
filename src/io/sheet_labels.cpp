// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/sheet_labels.h>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>

namespace plushseg::io {

namespace {

std::string join(const std::vector<std::string>& parts, const std::string& with) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : with) + p;
  return out;
}

// The two sides of the dart that `side` (index r) is a side of: r and its partner on the piece.
int dart_partner(const Sheet_piece& piece, std::size_t r) {
  const Sheet_seam_side& side = piece.seams[r];
  for (std::size_t q = 0; q < piece.seams.size(); ++q) {
    const Sheet_seam_side& other = piece.seams[q];
    if (q != r && other.dart && std::find(side.partners.begin(), side.partners.end(), other.label) != side.partners.end())
      return static_cast<int>(q);
  }
  return -1;
}

}  // namespace

std::vector<Sheet_dart> piece_darts(const Sheet_piece& piece) {
  std::vector<Sheet_dart> darts;
  for (std::size_t r = 0; r < piece.seams.size(); ++r) {
    const Sheet_seam_side& side = piece.seams[r];
    if (piece.on_fold && side.dart && side.line.size() >= 2 &&
        std::find(side.partners.begin(), side.partners.end(), side.label) != side.partners.end()) {
      // A centre dart on the fold: its other side is this one's mirror image, its fold line
      // the fabric's fold; the tip is the end on the fold.
      const Vector_2 along = piece.fold_to - piece.fold_from;
      const auto off_fold = [&](const Point_2& p) {
        const Vector_2 v = p - piece.fold_from;
        return std::abs(along.x() * v.y() - along.y() * v.x());
      };
      Sheet_dart dart;
      dart.side_a = dart.side_b = r;
      dart.tip = off_fold(side.line.front()) < off_fold(side.line.back()) ? side.line.front() : side.line.back();
      dart.mouth = dart.tip;
      darts.push_back(dart);
      continue;
    }
    const int q = side.dart && side.line.size() >= 2 ? dart_partner(piece, r) : -1;
    if (q < static_cast<int>(r)) continue;  // each dart once
    const Sheet_seam_side& other = piece.seams[static_cast<std::size_t>(q)];
    if (other.line.size() < 2) continue;
    // The tip is where one side ends and the other starts.
    const bool tip_at_end = CGAL::squared_distance(side.line.back(), other.line.front()) <
                            CGAL::squared_distance(side.line.front(), other.line.back());
    Sheet_dart dart;
    dart.side_a = r;
    dart.side_b = static_cast<std::size_t>(q);
    dart.tip = tip_at_end ? side.line.back() : side.line.front();
    dart.mouth = CGAL::midpoint(tip_at_end ? side.line.front() : side.line.back(),
                                tip_at_end ? other.line.back() : other.line.front());
    darts.push_back(dart);
  }
  return darts;
}

std::string cut_text(const Sheet_piece& piece) {
  std::string text = "cut " + std::to_string(piece.copies);
  if (piece.on_fold) return text + " on fold";
  if (piece.mirrored_copy) text += piece.copies == 2 ? ", one reversed" : ", reversed as marked";
  return text;
}

Text_measure sheet_text_measure() {
  // One small surface for the font's metrics, kept for the measure's lifetime.
  std::shared_ptr<cairo_surface_t> surface(cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1), cairo_surface_destroy);
  std::shared_ptr<cairo_t> context(cairo_create(surface.get()), cairo_destroy);
  return [surface, context](const std::string& text, double size, bool bold) {
    cairo_t* cr = context.get();
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return std::pair<double, double>(e.width, e.height);
  };
}

bool labels_overlap(const Sheet_label& a, const Sheet_label& b, double clearance) {
  // Separating axes: the two boxes' own axes.
  const Vector_2 axes[4] = {a.direction, Vector_2(-a.direction.y(), a.direction.x()), b.direction,
                            Vector_2(-b.direction.y(), b.direction.x())};
  const Vector_2 between = b.at - a.at;
  auto radius = [&](const Sheet_label& l, const Vector_2& axis) {
    const Vector_2 normal(-l.direction.y(), l.direction.x());
    return (l.width + clearance) / 2 * std::abs(l.direction * axis) + (l.height + clearance) / 2 * std::abs(normal * axis);
  };
  for (const Vector_2& axis : axes)
    if (std::abs(between * axis) > radius(a, axis) + radius(b, axis)) return false;
  return true;
}

std::vector<Sheet_label> place_piece_labels(const Sheet_piece& piece, const Text_measure& measure,
                                            const Sheet_label_options& options) {
  std::vector<Sheet_label> placed;
  auto make = [&](std::string text, Point_2 at, Vector_2 direction, double size, bool bold, int side) {
    Sheet_label l;
    const auto [w, h] = measure(text, size, bold);
    l.text = std::move(text);
    l.at = at;
    l.direction = direction;
    l.size = size;
    l.width = w;
    l.height = h;
    l.bold = bold;
    l.side = side;
    return l;
  };
  auto fits = [&](const Sheet_label& l) {
    return std::none_of(placed.begin(), placed.end(),
                        [&](const Sheet_label& other) { return labels_overlap(l, other, options.clearance); });
  };
  // Name, cut count and the identical pieces, beside the grain line; the grain label on it.
  const Point_2 &from = piece.grain_from, &to = piece.grain_to;
  const double grain = std::sqrt(CGAL::squared_distance(from, to));
  Vector_2 across(1, 0);
  if (grain > 0) across = Vector_2(-(to - from).y(), (to - from).x()) / grain;
  const Point_2 name_at = piece.label_at - 7.0 * across;
  const Vector_2 horizontal(1, 0), up(0, 1);
  placed.push_back(make(piece.name, name_at + 2.5 * up, horizontal, 6.0, true, -1));
  placed.push_back(make(cut_text(piece), name_at - 2.8 * up, horizontal, 2.8, false, -1));
  if (!piece.also.empty())
    placed.push_back(make("(also " + join(piece.also, ", ") + ")", name_at - 6.2 * up, horizontal, 2.4, false, -1));
  if (grain > 0) {
    const Vector_2 d = (to - from) / grain;
    placed.push_back(make("grain", CGAL::midpoint(from, to) + 2.2 * Vector_2(-d.y(), d.x()), d, 2.2, false, -1));
  }
  // A piece on the fold says so along it, inside, where the name leaves room (on a narrow
  // piece the name sits near the fold).
  if (piece.on_fold) {
    const double fold = std::sqrt(CGAL::squared_distance(piece.fold_from, piece.fold_to));
    if (fold > 0) {
      const Vector_2 d = (piece.fold_to - piece.fold_from) / fold, inward(-d.y(), d.x());
      std::optional<Sheet_label> best;
      for (double size : {2.8, 2.2})
        for (double fraction : {0.5, 0.3, 0.7, 0.15, 0.85}) {
          if (best) break;
          Sheet_label l = make("place on fold", piece.fold_from + fraction * fold * d + (1.0 + size) * inward, d, size,
                               true, -1);
          if (fits(l)) best = std::move(l);
        }
      placed.push_back(best ? *best : make("place on fold", CGAL::midpoint(piece.fold_from, piece.fold_to) + 3.0 * inward,
                                           d, 2.2, true, -1));
    }
  }
  // The darts' fold lines and tips are drawn over the piece: no label may cover them either.
  std::vector<Sheet_label> obstacles;
  for (const Sheet_dart& dart : piece_darts(piece)) {
    const double fold = std::sqrt(CGAL::squared_distance(dart.mouth, dart.tip));
    Sheet_label box;
    box.at = CGAL::midpoint(dart.mouth, dart.tip);
    box.direction = fold > 0 ? (dart.tip - dart.mouth) / fold : Vector_2(1, 0);
    box.width = fold + 1.6;  // with the tip's dot
    box.height = 1.6;
    obstacles.push_back(box);
  }
  auto clear = [&](const Sheet_label& l) {
    return std::none_of(obstacles.begin(), obstacles.end(),
                        [&](const Sheet_label& o) { return labels_overlap(l, o, options.clearance); });
  };
  // Seam sides, the longest first; a dart once, on the longer of its two sides.
  std::vector<std::size_t> order(piece.seams.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return piece.seams[a].length > piece.seams[b].length; });
  std::vector<char> done(piece.seams.size(), 0);
  for (std::size_t r : order) {
    const Sheet_seam_side& side = piece.seams[r];
    if (done[r] || side.line.size() < 2 || !(side.length > 0)) continue;
    done[r] = 1;
    std::string text;
    if (side.dart) {
      const int partner = dart_partner(piece, r);
      if (partner >= 0) done[static_cast<std::size_t>(partner)] = 1;
      text = "dart";
    } else {
      text = side.label + (side.partners.empty() ? " hem" : " \u2194 " + join(side.partners, "/"));
    }
    // Inside the sewing line first, then (not for darts, whose outside is the wedge) in the
    // seam allowance, which is fabric too.
    bool put = false;
    for (double towards : {1.0, -1.0}) {
      if (towards < 0 && side.dart) break;
      for (double size : {options.seam_size, options.min_seam_size}) {
        for (double fraction : {0.5, 1.0 / 3, 2.0 / 3}) {
          const auto [point, direction] = point_along_line(side.line, fraction * side.length);
          const Vector_2 inward(-direction.y(), direction.x());
          Sheet_label l = make(text, point + towards * options.inset * size / options.seam_size * inward, direction,
                               size, false, static_cast<int>(r));
          if (!fits(l) || !clear(l)) continue;
          placed.push_back(std::move(l));
          put = true;
          break;
        }
        if (put) break;
      }
      if (put) break;
    }
  }
  return placed;
}

}  // namespace plushseg::io
