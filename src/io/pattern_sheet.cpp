// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/pattern_sheet.h>

#include <plushseg/patch_view.h>

#include <CGAL/convex_hull_2.h>
#include <clipper.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>

namespace plushseg::io {

namespace {

constexpr double clipper_scale = 1000.0;  // Clipper works on integers: micrometres

std::string piece_name(std::size_t k) {
  std::string name;
  ++k;
  while (k > 0) {
    --k;
    name.insert(name.begin(), static_cast<char>('A' + k % 26));
    k /= 26;
  }
  return name;
}

ClipperLib::Path to_clipper(const std::vector<Point_2>& polygon) {
  ClipperLib::Path path;
  for (const Point_2& p : polygon)
    path.emplace_back(static_cast<ClipperLib::cInt>(std::llround(p.x() * clipper_scale)),
                      static_cast<ClipperLib::cInt>(std::llround(p.y() * clipper_scale)));
  return path;
}

std::vector<Point_2> from_clipper(const ClipperLib::Path& path) {
  std::vector<Point_2> out;
  for (const auto& q : path) out.emplace_back(q.X / clipper_scale, q.Y / clipper_scale);
  return out;
}

double polygon_area(const std::vector<Point_2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point_2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return a / 2;
}

double polyline_length(const std::vector<Point_2>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += std::sqrt(CGAL::squared_distance(p[i - 1], p[i]));
  return l;
}

double distance_to_outline(const Point_2& q, const std::vector<Point_2>& polygon) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Kernel::Segment_2 s(polygon[i], polygon[(i + 1) % polygon.size()]);
    best = std::min(best, s.is_degenerate() ? CGAL::squared_distance(q, s.source()) : CGAL::squared_distance(q, s));
  }
  return std::sqrt(best);
}

bool inside(const Point_2& q, const std::vector<Point_2>& polygon) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point_2 &a = polygon[i], &b = polygon[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// A point well inside the polygon: the grid point farthest from the outline.
Point_2 interior_point(const std::vector<Point_2>& polygon) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Point_2& p : polygon) {
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  Point_2 best = polygon.front();
  double depth = -1;
  constexpr int n = 24;
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const Point_2 q(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n);
      if (!inside(q, polygon)) continue;
      const double d = distance_to_outline(q, polygon);
      if (d > depth) {
        depth = d;
        best = q;
      }
    }
  return best;
}

// A rigid motion of the plane (with an optional reflection first).
struct Motion {
  double c = 1, s = 0;
  bool reflect = false;
  Vector_2 t = Vector_2(0, 0);
  Point_2 operator()(const Point_2& p) const {
    const double x = reflect ? -p.x() : p.x();
    return Point_2(c * x - s * p.y(), s * x + c * p.y()) + t;
  }
  Vector_2 operator()(const Vector_2& v) const {
    const double x = reflect ? -v.x() : v.x();
    return Vector_2(c * x - s * v.y(), s * x + c * v.y());
  }
};

void move_piece(Sheet_piece& piece, const Motion& m) {
  for (Point_2& p : piece.sewing) p = m(p);
  for (auto& side : piece.seams)
    for (Point_2& p : side.line) p = m(p);
  for (auto& n : piece.notches) {
    n.at = m(n.at);
    n.outward = m(n.outward);
  }
  piece.label_at = m(piece.label_at);
  piece.grain_from = m(piece.grain_from);
  piece.grain_to = m(piece.grain_to);
  piece.fold_from = m(piece.fold_from);
  piece.fold_to = m(piece.fold_to);
}

// Samples of a closed outline at equal arc length, centred on its centroid.
std::vector<Point_2> outline_samples(const std::vector<Point_2>& polygon, int n, Vector_2& centroid) {
  std::vector<Point_2> closed = polygon;
  closed.push_back(polygon.front());
  const double length = polyline_length(closed);
  double cx = 0, cy = 0, a = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point_2 &u = polygon[i], &v = polygon[(i + 1) % polygon.size()];
    const double w = u.x() * v.y() - v.x() * u.y();
    a += w;
    cx += (u.x() + v.x()) * w;
    cy += (u.y() + v.y()) * w;
  }
  centroid = a != 0 ? Vector_2(cx / (3 * a), cy / (3 * a)) : Vector_2(0, 0);
  std::vector<Point_2> out;
  for (int k = 0; k < n; ++k) out.push_back(point_along_line(closed, length * k / n).first - centroid);
  return out;
}

double principal_angle(const std::vector<Point_2>& centred) {
  double xx = 0, xy = 0, yy = 0;
  for (const Point_2& p : centred) {
    xx += p.x() * p.x();
    xy += p.x() * p.y();
    yy += p.y() * p.y();
  }
  return 0.5 * std::atan2(2 * xy, xx - yy);
}

// The directions of the outline points farthest from the centre (within 0.5 %), at most 16.
std::vector<double> farthest_directions(const std::vector<Point_2>& centred) {
  double far = 0;
  for (const Point_2& p : centred) far = std::max(far, p.x() * p.x() + p.y() * p.y());
  std::vector<double> out;
  for (const Point_2& p : centred)
    if (p.x() * p.x() + p.y() * p.y() >= 0.99 * far && out.size() < 16) out.push_back(std::atan2(p.y(), p.x()));
  return out;
}

// Whether outline b is congruent to outline a (up to `tolerance` of √area): the motion taking
// b onto a. The turns tried align the principal axes (both ways) and, for shapes whose axes
// are not defined (a square), b's farthest point with each of a's farthest points.
bool congruent(const std::vector<Point_2>& a, const std::vector<Point_2>& b, double tolerance,
               bool allow_reflection, Motion& motion) {
  Vector_2 ca, cb;
  const std::vector<Point_2> sa = outline_samples(a, 64, ca), sb = outline_samples(b, 64, cb);
  std::vector<Point_2> centred_a, centred_b;
  for (const Point_2& p : a) centred_a.push_back(p - ca);
  for (const Point_2& p : b) centred_b.push_back(p - cb);
  const double scale = std::sqrt(std::abs(polygon_area(a)));
  const double angle_a = principal_angle(sa);
  const std::vector<double> far_a = farthest_directions(centred_a);
  for (int reflect = 0; reflect < (allow_reflection ? 2 : 1); ++reflect) {
    std::vector<Point_2> rb, rb_vertices;
    for (const Point_2& p : sb) rb.emplace_back(reflect ? -p.x() : p.x(), p.y());
    for (const Point_2& p : centred_b) rb_vertices.emplace_back(reflect ? -p.x() : p.x(), p.y());
    const double angle_b = principal_angle(rb);
    std::vector<double> turns = {angle_a - angle_b, angle_a - angle_b + M_PI};
    const std::vector<double> far_b = farthest_directions(rb_vertices);
    if (!far_b.empty())
      for (double direction : far_a) turns.push_back(direction - far_b.front());
    for (const double turn : turns) {
      Motion m;
      m.c = std::cos(turn);
      m.s = std::sin(turn);
      m.reflect = reflect != 0;
      double total = 0;
      for (const Point_2& p : sb) total += distance_to_outline(m(p), centred_a);
      if (total / static_cast<double>(sb.size()) <= tolerance * scale) {
        // Full motion: b − cb, reflect and turn, then + ca.
        Motion full = m;
        full.t = Vector_2(0, 0);
        const Vector_2 moved = full(Vector_2(-cb.x(), -cb.y()));
        full.t = moved + ca;
        motion = full;
        return true;
      }
    }
  }
  return false;
}

// Skyline bottom-left packing of rectangles into a strip of width `width`; positions out.
std::vector<std::pair<double, double>> pack(const std::vector<std::pair<double, double>>& sizes,
                                            double width) {
  struct Span {
    double x, w, y;
  };
  std::vector<Span> sky{{0, width, 0}};
  std::vector<std::size_t> order(sizes.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return sizes[a].second > sizes[b].second; });
  std::vector<std::pair<double, double>> at(sizes.size());
  for (std::size_t i : order) {
    const double w = sizes[i].first, h = sizes[i].second;
    double best_y = std::numeric_limits<double>::infinity(), best_x = 0;
    for (std::size_t s = 0; s < sky.size(); ++s) {
      const double x = sky[s].x;
      if (x + w > width + 1e-9) break;
      double y = 0;
      for (std::size_t t = s; t < sky.size() && sky[t].x < x + w - 1e-9; ++t) y = std::max(y, sky[t].y);
      if (y < best_y - 1e-9) {
        best_y = y;
        best_x = x;
      }
    }
    if (!std::isfinite(best_y)) {  // wider than the strip: on top of everything
      best_x = 0;
      best_y = 0;
      for (const Span& s : sky) best_y = std::max(best_y, s.y);
    }
    at[i] = {best_x, best_y};
    // Raise the skyline over [best_x, best_x + w).
    std::vector<Span> next;
    for (const Span& s : sky) {
      const double a = s.x, b = s.x + s.w;
      if (b <= best_x || a >= best_x + w) {
        next.push_back(s);
        continue;
      }
      if (a < best_x) next.push_back({a, best_x - a, s.y});
      if (b > best_x + w) next.push_back({best_x + w, b - (best_x + w), s.y});
    }
    next.push_back({best_x, std::min(w, width - best_x), best_y + h});
    std::sort(next.begin(), next.end(), [](const Span& p, const Span& q) { return p.x < q.x; });
    sky = std::move(next);
  }
  return at;
}

// Puts the grain line through the piece's label point, along `down`, short enough to stay
// inside the sewing line (a branchy piece's interior point is near some outline): a grain
// line is only a direction.
void place_grain_line(Sheet_piece& piece, const Vector_2& down) {
  double size = 0;
  for (const Point_2& q : piece.sewing) size = std::max(size, std::sqrt(CGAL::squared_distance(q, piece.label_at)));
  double half = std::min(0.3 * size, 40.0);
  for (int k = 0; k < 6; ++k) {
    const Point_2 a = piece.label_at - half * down, b = piece.label_at + half * down;
    if (inside(a, piece.sewing) && inside(b, piece.sewing)) break;
    half *= 0.6;
  }
  piece.grain_from = piece.label_at - half * down;
  piece.grain_to = piece.label_at + half * down;
}

// What the layout says of a piece across the mirror plane: the points of its edges on the
// plane (between faces of both sides, not seams), and the centre of its kept side's faces.
struct Fold_candidate {
  std::vector<Point_2> on_plane;
  Point_2 kept_centre = Point_2(0, 0);
};

// A line of the sheet, and which side of it a point lies on (snapped to 0 within `eps`).
struct Fold_line {
  Point_2 at;
  Vector_2 normal;  ///< unit, towards the half that is drawn
  double eps = 1e-6;
  double side(const Point_2& q) const {
    const double s = (q - at) * normal;
    return std::abs(s) <= eps ? 0.0 : s;
  }
  Point_2 onto(const Point_2& q) const { return q - ((q - at) * normal) * normal; }
  Point_2 reflect(const Point_2& q) const { return q - 2 * ((q - at) * normal) * normal; }
  Point_2 crossing(const Point_2& p, const Point_2& q) const {
    const double a = (p - at) * normal, b = (q - at) * normal;
    return p + (a / (a - b)) * (q - p);
  }
};

// The parts of a polyline on the drawn side of the line (points on it included), cut where it
// crosses; with the arc length along `line` where each part starts. A part that only runs
// along the line, of a polyline that goes on across it (a side leaving the fold at a shallow
// angle for the other half), is no part: it lies on the fold.
std::vector<std::pair<std::vector<Point_2>, double>> drawn_parts(const std::vector<Point_2>& line, const Fold_line& fold) {
  const bool crosses = std::any_of(line.begin(), line.end(), [&](const Point_2& q) { return fold.side(q) < 0; });
  std::vector<std::pair<std::vector<Point_2>, double>> parts;
  std::vector<Point_2> part;
  bool beyond = false;  // a point of the part strictly on the drawn side
  double arc = 0, start = 0;
  const auto close = [&] {
    if (part.size() >= 2 && polyline_length(part) > 1e-9 && (beyond || !crosses)) parts.emplace_back(part, start);
    part.clear();
    beyond = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const double s = fold.side(line[i]);
    if (s >= 0) {
      if (part.empty()) start = arc;
      part.push_back(s == 0 ? fold.onto(line[i]) : line[i]);
      beyond = beyond || s > 0;
    }
    if (i + 1 == line.size()) break;
    const double t = fold.side(line[i + 1]);
    const double length = std::sqrt(CGAL::squared_distance(line[i], line[i + 1]));
    if ((s > 0 && t < 0) || (s < 0 && t > 0)) {
      const Point_2 x = fold.crossing(line[i], line[i + 1]);
      if (s < 0) start = arc + std::sqrt(CGAL::squared_distance(line[i], x));
      part.push_back(x);
      if (s > 0) close();
    } else if (s == 0 && t < 0) {
      close();
    }
    arc += length;
  }
  close();
  return parts;
}

// Draws `piece` as its half on the drawn side of its plane points' line, to be placed on the
// fold, where its outline mirrors onto itself across that line (within `tolerance` mm) and
// crosses it twice. The sides on the other half go, their labels aliased to their mirror
// images' (with their partners); sides across the fold keep their half. False, and the piece
// unchanged, where it cannot be folded.
bool fold_piece(Sheet_piece& piece, const Fold_candidate& candidate, double tolerance, double min_fold_share,
                std::map<std::string, std::string>& alias) {
  if (candidate.on_plane.size() < 2) return false;
  // The line: the principal axis of the plane points.
  double cx = 0, cy = 0;
  for (const Point_2& q : candidate.on_plane) cx += q.x(), cy += q.y();
  const double n = static_cast<double>(candidate.on_plane.size());
  Fold_line fold;
  fold.at = Point_2(cx / n, cy / n);
  std::vector<Point_2> centred;
  for (const Point_2& q : candidate.on_plane) centred.push_back(Point_2(q.x() - fold.at.x(), q.y() - fold.at.y()));
  const double angle = principal_angle(centred);
  fold.normal = Vector_2(-std::sin(angle), std::cos(angle));
  if ((candidate.kept_centre - fold.at) * fold.normal < 0) fold.normal = -fold.normal;
  // The plane's points lie on the line to within the layout's asymmetry: so close, a point is on it.
  fold.eps = tolerance / 4;
  for (const Point_2& q : candidate.on_plane)
    if (std::abs((q - fold.at) * fold.normal) > tolerance) return false;  // no straight centre line
  // The outline and its mirror image.
  std::vector<Point_2> closed = piece.sewing;
  closed.push_back(piece.sewing.front());
  const double outline = polyline_length(closed);
  for (int k = 0; k < 256; ++k)
    if (distance_to_outline(fold.reflect(point_along_line(closed, outline * k / 256).first), piece.sewing) > tolerance)
      return false;
  // The half: the outline clipped to the drawn side; it must cross the line twice.
  std::vector<int> signs;  // of the points off the line, in order around
  for (const Point_2& q : piece.sewing)
    if (const double s = fold.side(q); s != 0) signs.push_back(s > 0 ? 1 : -1);
  int changes = 0;
  for (std::size_t i = 0; i < signs.size(); ++i) changes += signs[i] != signs[(i + 1) % signs.size()];
  if (changes != 2) return false;
  std::vector<Point_2> half;
  for (std::size_t i = 0; i < piece.sewing.size(); ++i) {
    const Point_2 &p = piece.sewing[i], &q = piece.sewing[(i + 1) % piece.sewing.size()];
    const double s = fold.side(p), t = fold.side(q);
    if (s >= 0) half.push_back(s == 0 ? fold.onto(p) : p);
    if ((s > 0 && t < 0) || (s < 0 && t > 0)) half.push_back(fold.crossing(p, q));
  }
  // The fold: the longest edge of the half along the line, made its closing edge.
  std::size_t fold_edge = half.size();
  double longest = 0;
  for (std::size_t i = 0; i < half.size(); ++i) {
    const Point_2 &p = half[i], &q = half[(i + 1) % half.size()];
    const double l = std::sqrt(CGAL::squared_distance(p, q));
    if (fold.side(p) == 0 && fold.side(q) == 0 && l > longest) {
      longest = l;
      fold_edge = i;
    }
  }
  if (fold_edge == half.size() || half.size() < 3) return false;
  std::rotate(half.begin(), half.begin() + static_cast<std::ptrdiff_t>((fold_edge + 1) % half.size()), half.end());
  // A fold much shorter than the piece along it (the outline crossing close to a notch) is no
  // edge to lay on the fabric's fold.
  const Vector_2 along(fold.normal.y(), -fold.normal.x());
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Point_2& q : half) {
    low = std::min(low, (q - fold.at) * along);
    high = std::max(high, (q - fold.at) * along);
  }
  if (longest < min_fold_share * (high - low)) return false;
  const double whole_area = polygon_area(piece.sewing), half_area = polygon_area(half);
  if (!(std::abs(2 * half_area - whole_area) <= 0.05 * whole_area)) return false;
  // The sides: kept, halved at the fold, or gone to their mirror images.
  std::vector<Sheet_seam_side> kept, gone;
  for (const Sheet_seam_side& side : piece.seams) {
    const auto parts = drawn_parts(side.line, fold);
    if (parts.size() > 1) return false;
    if (parts.empty()) {
      gone.push_back(side);
      continue;
    }
    Sheet_seam_side drawn = side;
    drawn.line = parts.front().first;
    drawn.length = polyline_length(drawn.line);
    drawn.to_fold = std::any_of(side.line.begin(), side.line.end(), [&](const Point_2& q) { return fold.side(q) < 0; });
    // Unfolded, the side is its drawn half twice: as long as it was, to the seams' tolerance.
    if (drawn.to_fold && std::abs(2 * drawn.length - side.length) > 0.001 * side.length) return false;
    drawn.notch_arc.clear();
    for (double a : side.notch_arc)
      if (a >= parts.front().second - 1e-9 && a - parts.front().second <= drawn.length + 1e-9)
        drawn.notch_arc.push_back(a - parts.front().second);
    kept.push_back(std::move(drawn));
  }
  for (const Sheet_seam_side& side : gone) {
    const Point_2 middle = fold.reflect(point_along_line(side.line, side.length / 2).first);
    Sheet_seam_side* image = nullptr;
    double nearest = std::numeric_limits<double>::infinity();
    for (Sheet_seam_side& other : kept) {
      if (other.to_fold) continue;
      const double d = CGAL::squared_distance(middle, point_along_line(other.line, other.length / 2).first);
      if (d < nearest) {
        nearest = d;
        image = &other;
      }
    }
    if (image == nullptr || std::sqrt(nearest) > 4 * tolerance + 0.01 * side.length) return false;
    if (std::abs(image->length - side.length) > 0.001 * side.length) return false;
    alias[side.label] = image->label;
    image->partners.insert(image->partners.end(), side.partners.begin(), side.partners.end());
  }
  const Vector_2 grain = piece.grain_to - piece.grain_from;
  piece.sewing = std::move(half);
  piece.seams = std::move(kept);
  std::vector<Sheet_notch> notches;
  for (const Sheet_notch& notch : piece.notches)
    if (fold.side(notch.at) >= 0) notches.push_back(notch);
  piece.notches = std::move(notches);
  piece.on_fold = true;
  piece.fold_from = piece.sewing.back();
  piece.fold_to = piece.sewing.front();
  piece.label_at = interior_point(piece.sewing);
  const double g = std::sqrt(grain.squared_length());
  place_grain_line(piece, g > 0 ? grain / g : Vector_2(0, -1));
  return true;
}

// The fold, from the sewing line's closing edge to all the cutting line lies along it (beyond
// a narrow centre dart or notch, whose allowance the fold clips, the fabric folds too).
void extend_fold_along_cut(Sheet_piece& piece, const ClipperLib::Paths& cut) {
  const Vector_2 along = piece.fold_to - piece.fold_from;
  const double l = std::sqrt(along.squared_length());
  if (!(l > 0)) return;
  const Vector_2 d = along / l;
  double low = 0, high = l;
  for (const auto& path : cut)
    for (const Point_2& q : from_clipper(path)) {
      const Vector_2 v = q - piece.fold_from;
      if (std::abs(d.x() * v.y() - d.y() * v.x()) > 0.01) continue;  // mm: off the fold
      low = std::min(low, v * d);
      high = std::max(high, v * d);
    }
  const Point_2 from = piece.fold_from;
  piece.fold_from = from + low * d;
  piece.fold_to = from + high * d;
}

// The cutting line of a piece on the fold ends at the fold: no allowance beyond it.
ClipperLib::Paths clip_at_fold(const ClipperLib::Paths& cut, const Sheet_piece& piece) {
  const Vector_2 along = piece.fold_to - piece.fold_from;
  const double l = std::sqrt(along.squared_length());
  if (!(l > 0)) return cut;
  const Vector_2 d = along / l, inward(-d.y(), d.x());
  constexpr double far = 1e5;  // mm
  const std::vector<Point_2> drawn_side{piece.fold_from - far * d, piece.fold_to + far * d,
                                        piece.fold_to + far * d + far * inward, piece.fold_from - far * d + far * inward};
  ClipperLib::Clipper clipper;
  clipper.AddPaths(cut, ClipperLib::ptSubject, true);
  clipper.AddPath(to_clipper(drawn_side), ClipperLib::ptClip, true);
  ClipperLib::Paths out;
  clipper.Execute(ClipperLib::ctIntersection, out, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return out;
}
}  // namespace

std::pair<Point_2, Vector_2> point_along_line(const std::vector<Point_2>& p, double s) {
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double l = std::sqrt(CGAL::squared_distance(p[i - 1], p[i]));
    if (s <= l || i + 1 == p.size()) {
      const double t = l > 0 ? std::clamp(s / l, 0.0, 1.0) : 0.0;
      const Vector_2 d = l > 0 ? (p[i] - p[i - 1]) / l : Vector_2(1, 0);
      return {p[i - 1] + t * (p[i] - p[i - 1]), d};
    }
    s -= l;
  }
  return {p.front(), Vector_2(1, 0)};
}

Pattern_sheet make_pattern_sheet(const Prepared_mesh& prepared,
                                 const std::vector<Flattened_patch>& pieces,
                                 const Sheet_options& options) {
  const Surface_mesh& mesh = prepared.mesh;
  const auto [seams, has_seams] = mesh.property_map<Edge_index, bool>("e:seam");
  const auto [seam_vertices, has_vertices] = mesh.property_map<Vertex_index, bool>("v:seam");
  if (!has_seams || !has_vertices) throw Invalid_argument("make_pattern_sheet: the mesh has no seam maps");
  const double to_mm = options.millimetres_per_input_unit / prepared.normalization.scale;
  const auto& axes = prepared.normalization.axes;
  const Vector_3 up_working(options.up * axes[0], options.up * axes[1], options.up * axes[2]);

  const auto [mirror_side, has_sides] = mesh.property_map<Face_index, int>("f:mirror_side");

  Pattern_sheet sheet;
  sheet.allowance = options.allowance;
  std::vector<Sheet_piece> all(pieces.size());
  std::vector<Fold_candidate> fold_candidates(pieces.size());
  // The two sides of every seam segment, keyed by the segment's lowest edge.
  std::map<std::size_t, std::vector<std::pair<std::size_t, std::size_t>>> sides;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const Flattened_patch& p = pieces[k];
    Sheet_piece& piece = all[k];
    piece.name = piece_name(k);
    piece.faces = p.faces.size();
    const Patch_view view(mesh, seams, seam_vertices, p.faces);
    bool mirror_x = false;
    auto at = [&](int wedge) {
      return Point_2((mirror_x ? -1 : 1) * p.uv[wedge].x() * to_mm, p.uv[wedge].y() * to_mm);
    };
    for (Halfedge_index h : view.boundary_loops().front()) piece.sewing.push_back(at(view.wedge_at_source(h)));
    if (polygon_area(piece.sewing) < 0) {
      // A mirrored layout (no tester makes one, but a user's may): reflect it to be cut right
      // side up, the outline counter-clockwise.
      for (Point_2& q : piece.sewing) q = Point_2(-q.x(), q.y());
      mirror_x = true;
    }
    auto runs = view.boundary_runs();
    // A seam loop without junctions: both sides start at its lowest vertex, so that their
    // notches agree.
    for (auto& run : runs) {
      if (mesh.source(run.front()) != mesh.target(run.back()) || view.starts_at_junction(run.front())) continue;
      const auto lowest = std::min_element(run.begin(), run.end(), [&](Halfedge_index a, Halfedge_index b) {
        return mesh.source(a) < mesh.source(b);
      });
      std::rotate(run.begin(), lowest, run.end());
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
      Sheet_seam_side side;
      side.label = piece.name + std::to_string(r + 1);
      std::size_t key = std::numeric_limits<std::size_t>::max();
      for (Halfedge_index h : runs[r]) {
        if (side.line.empty()) side.line.push_back(at(view.wedge_at_source(h)));
        side.line.push_back(at(view.wedge_at_target(h)));
        side.length_3d += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)))) * to_mm;
        key = std::min(key, static_cast<std::size_t>(mesh.edge(h)));
      }
      side.length = polyline_length(side.line);
      if (!mesh.is_border(mesh.opposite(runs[r].front()))) sides[key].emplace_back(k, r);
      piece.seams.push_back(std::move(side));
    }
    // Area and grain: the model's up carried into the plane through every face's map.
    Vector_2 grain(0, 0);
    for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
      const auto& w = view.wedges(f);
      const Vector_3 e1 = view.point(w[1]) - view.point(w[0]), e2 = view.point(w[2]) - view.point(w[0]);
      const Vector_3 n = CGAL::cross_product(e1, e2);
      const double n2 = n.squared_length();
      if (!(n2 > 0)) continue;
      piece.area += std::sqrt(n2) / 2 * to_mm * to_mm;
      const Vector_3 t = up_working - (up_working * n / n2) * n;  // in the face's plane
      // t = a e1 + b e2 (least squares), then the same combination of the 2D edges.
      const double g11 = e1 * e1, g12 = e1 * e2, g22 = e2 * e2, det = g11 * g22 - g12 * g12;
      if (!(std::abs(det) > 0)) continue;
      const double r1 = t * e1, r2 = t * e2;
      const double a = (g22 * r1 - g12 * r2) / det, b = (g11 * r2 - g12 * r1) / det;
      const Eigen::Vector2d d = a * (p.uv[w[1]] - p.uv[w[0]]) + b * (p.uv[w[2]] - p.uv[w[0]]);
      grain = grain + std::sqrt(n2) * Vector_2((mirror_x ? -1 : 1) * d.x(), d.y());
    }
    piece.label_at = interior_point(piece.sewing);
    const double g = std::sqrt(grain.squared_length());
    place_grain_line(piece, g > 0 ? -grain / g : Vector_2(0, -1));  // plush pile strokes down the toy
    // A piece across the mirror plane: its plane edges in the layout.
    if (has_sides && options.place_on_fold) {
      Fold_candidate& candidate = fold_candidates[k];
      double kept_area = 0, kx = 0, ky = 0;
      bool seen[2] = {false, false};
      for (std::size_t f = 0; f < view.number_of_faces(); ++f) {
        const int side = mirror_side[p.faces[f]];
        seen[side != 0] = true;
        const auto& w = view.wedges(f);
        if (side == 0) {
          const double a = std::abs(polygon_area({at(w[0]), at(w[1]), at(w[2])}));
          kept_area += a;
          kx += a * (at(w[0]).x() + at(w[1]).x() + at(w[2]).x()) / 3;
          ky += a * (at(w[0]).y() + at(w[1]).y() + at(w[2]).y()) / 3;
        }
        for (Halfedge_index h : view.halfedges(f)) {
          const Halfedge_index o = mesh.opposite(h);
          if (seams[mesh.edge(h)] || mesh.is_border(o) || view.local_face(mesh.face(o)) < 0 ||
              mirror_side[mesh.face(o)] == side)
            continue;
          candidate.on_plane.push_back(at(view.wedge_at_source(h)));
          candidate.on_plane.push_back(at(view.wedge_at_target(h)));
        }
      }
      if (!(seen[0] && seen[1]) || !(kept_area > 0)) candidate.on_plane.clear();
      else candidate.kept_centre = Point_2(kx / kept_area, ky / kept_area);
    }
  }
  // Partners.
  for (const auto& [key, list] : sides) {
    if (list.size() != 2) continue;
    auto& a = all[list[0].first].seams[list[0].second];
    auto& b = all[list[1].first].seams[list[1].second];
    a.partners = {b.label};
    b.partners = {a.label};
    a.dart = b.dart = list[0].first == list[1].first;
    const double mean = (a.length + b.length) / 2;
    if (mean > 0) sheet.worst_mismatch = std::max(sheet.worst_mismatch, std::abs(a.length - b.length) / mean);
  }
  // Notches: at each run's start (a junction) and at equal shares of its length, so that the
  // two sides of a seam, equally long, carry them at the same arc length. The share count
  // comes from the model length, which both sides have exactly. A dart's sides get none: a
  // slit across the allowance's width from a dart's side runs over the narrow wedge into the
  // piece (triceratops' darts are mostly under 5 mm), and its fold line and tip mark it.
  for (Sheet_piece& piece : all)
    for (Sheet_seam_side& side : piece.seams) {
      if (side.dart) continue;
      const int shares = std::max(1, static_cast<int>(std::lround(side.length_3d / options.notch_spacing)));
      for (int s = 0; s < shares; ++s) {
        side.notch_arc.push_back(side.length * s / shares);
        const auto [q, d] = point_along_line(side.line, side.notch_arc.back());
        piece.notches.push_back({q, Vector_2(d.y(), -d.x())});  // right of a ccw outline: out
      }
    }
  // Identical and mirror-identical pieces: drawn once, cut as often. Each side of a copy is
  // named by the drawn piece's side it lands on, so every label on the sheet is drawn.
  std::vector<int> same_as(all.size(), -1);
  std::map<std::string, std::string> alias;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (same_as[i] >= 0) continue;
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      if (same_as[j] >= 0 || all[i].seams.size() != all[j].seams.size()) continue;
      const double ai = std::abs(polygon_area(all[i].sewing)), aj = std::abs(polygon_area(all[j].sewing));
      if (std::abs(ai - aj) > 0.01 * ai) continue;
      Motion m;
      if (!congruent(all[i].sewing, all[j].sewing, 0.01, true, m)) continue;
      // Sides correspond by their middles and ends (a reflected copy runs the other way),
      // the closest pairs first: the two sides of a nearly closed dart lie on each other, and
      // either may take either.
      const std::size_t n_sides = all[j].seams.size();
      std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
      for (std::size_t r = 0; r < n_sides; ++r) {
        const auto& side = all[j].seams[r];
        const Point_2 middle = m(point_along_line(side.line, side.length / 2).first);
        const Point_2 first = m(side.line.front()), last = m(side.line.back());
        for (std::size_t q = 0; q < n_sides; ++q) {
          const auto& other = all[i].seams[q];
          const double d = CGAL::squared_distance(middle, point_along_line(other.line, other.length / 2).first) +
                           std::min(CGAL::squared_distance(first, other.line.front()) +
                                        CGAL::squared_distance(last, other.line.back()),
                                    CGAL::squared_distance(first, other.line.back()) +
                                        CGAL::squared_distance(last, other.line.front()));
          pairs.emplace_back(d, r, q);
        }
      }
      std::sort(pairs.begin(), pairs.end());
      std::vector<std::size_t> onto(n_sides, n_sides);
      std::vector<bool> taken(n_sides, false);
      for (const auto& [d, r, q] : pairs)
        if (onto[r] == n_sides && !taken[q]) {
          onto[r] = q;
          taken[q] = true;
        }
      same_as[j] = static_cast<int>(i);
      all[i].copies += 1;
      all[i].mirrored_copy = all[i].mirrored_copy || m.reflect;
      all[i].also.push_back(all[j].name);
      for (std::size_t r = 0; r < onto.size(); ++r) {
        alias[all[j].seams[r].label] = all[i].seams[onto[r]].label;
        for (const std::string& partner : all[j].seams[r].partners)
          all[i].seams[onto[r]].partners.push_back(partner);
      }
    }
  }
  // Symmetric pieces across the plane drawn as their halves, on the fold.
  for (std::size_t k = 0; k < all.size(); ++k)
    if (same_as[k] < 0) fold_piece(all[k], fold_candidates[k], options.fold_tolerance, options.min_fold_share, alias);
  for (Sheet_piece& piece : all)
    for (auto& side : piece.seams) {
      for (std::string& partner : side.partners)
        for (int hops = 0; hops < 4; ++hops) {  // a copy's side may alias a side folded away
          const auto it = alias.find(partner);
          if (it == alias.end()) break;
          partner = it->second;
        }
      std::sort(side.partners.begin(), side.partners.end());
      side.partners.erase(std::unique(side.partners.begin(), side.partners.end()), side.partners.end());
    }
  // Rotate each drawn piece to its smallest bounding box (long side along x), cut its
  // allowance, and pack.
  std::vector<std::size_t> drawn;
  for (std::size_t k = 0; k < all.size(); ++k) {
    sheet.pieces_to_cut += same_as[k] < 0 ? all[k].copies : 0;
    if (same_as[k] < 0) drawn.push_back(k);
  }
  std::vector<std::pair<double, double>> sizes;
  for (std::size_t k : drawn) {
    Sheet_piece& piece = all[k];
    std::vector<Point_2> hull;
    CGAL::convex_hull_2(piece.sewing.begin(), piece.sewing.end(), std::back_inserter(hull));
    double best_area = std::numeric_limits<double>::infinity(), best_angle = 0, best_w = 0, best_h = 0;
    for (std::size_t e = 0; e < hull.size(); ++e) {
      const Vector_2 d = hull[(e + 1) % hull.size()] - hull[e];
      const double angle = -std::atan2(d.y(), d.x());
      const double c = std::cos(angle), s = std::sin(angle);
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const Point_2& q : hull) {
        const double x = c * q.x() - s * q.y(), y = s * q.x() + c * q.y();
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
      if ((x1 - x0) * (y1 - y0) < best_area) {
        best_area = (x1 - x0) * (y1 - y0);
        best_angle = angle;
        best_w = x1 - x0;
        best_h = y1 - y0;
      }
    }
    if (best_h > best_w) best_angle += M_PI / 2;
    Motion turn;
    turn.c = std::cos(best_angle);
    turn.s = std::sin(best_angle);
    move_piece(piece, turn);
    ClipperLib::ClipperOffset offset;
    offset.ArcTolerance = 0.02 * clipper_scale;
    offset.AddPath(to_clipper(piece.sewing), ClipperLib::jtRound, ClipperLib::etClosedPolygon);
    ClipperLib::Paths cut;
    offset.Execute(cut, options.allowance * clipper_scale);
    if (piece.on_fold) {
      cut = clip_at_fold(cut, piece);
      extend_fold_along_cut(piece, cut);
    }
    piece.cutting.clear();
    piece.min_x = piece.min_y = 1e300;
    piece.max_x = piece.max_y = -1e300;
    // The outer outline only: where the sewing line has a narrow bay its offset closes on
    // itself, and the hole that leaves inside is no line to cut along.
    ClipperLib::Paths outer;
    for (const auto& path : cut)
      if (ClipperLib::Orientation(path)) outer.push_back(path);
    if (outer.empty()) {
      // A piece smaller than Clipper's micrometre grid: its allowance is a square around it.
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const Point_2& q : piece.sewing) {
        x0 = std::min(x0, q.x());
        y0 = std::min(y0, q.y());
        x1 = std::max(x1, q.x());
        y1 = std::max(y1, q.y());
      }
      const double a = options.allowance;
      outer.push_back(to_clipper({Point_2(x0 - a, y0 - a), Point_2(x1 + a, y0 - a), Point_2(x1 + a, y1 + a),
                                  Point_2(x0 - a, y1 + a)}));
    }
    for (const auto& path : outer) {
      piece.cutting.push_back(from_clipper(path));
      for (const Point_2& q : piece.cutting.back()) {
        piece.min_x = std::min(piece.min_x, q.x());
        piece.min_y = std::min(piece.min_y, q.y());
        piece.max_x = std::max(piece.max_x, q.x());
        piece.max_y = std::max(piece.max_y, q.y());
      }
    }
    sizes.emplace_back(piece.max_x - piece.min_x + options.gap, piece.max_y - piece.min_y + options.gap);
  }
  // The check square and its label take a slot too.
  const double check_slot = sheet.check_size + 20;
  sizes.emplace_back(check_slot + options.gap, check_slot + options.gap);
  double total = 0, widest = check_slot;
  for (const auto& [w, h] : sizes) {
    total += w * h;
    widest = std::max(widest, w);
  }
  double width = options.sheet_width;
  if (width <= 0) {
    width = std::max(widest, std::sqrt(total * 1.3));
    width = std::ceil(width / options.page_width) * options.page_width;
  }
  const auto positions = pack(sizes, width);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    Sheet_piece& piece = all[drawn[i]];
    Motion shift;
    shift.t = Vector_2(positions[i].first - piece.min_x + options.gap / 2,
                       positions[i].second - piece.min_y + options.gap / 2);
    move_piece(piece, shift);
    for (auto& path : piece.cutting)
      for (Point_2& q : path) q = shift(q);
    piece.min_x += shift.t.x();
    piece.max_x += shift.t.x();
    piece.min_y += shift.t.y();
    piece.max_y += shift.t.y();
    sheet.width = std::max(sheet.width, piece.max_x + options.gap / 2);
    sheet.height = std::max(sheet.height, piece.max_y + options.gap / 2);
    sheet.pieces.push_back(std::move(piece));
  }
  std::vector<std::size_t> drawn_index(all.size(), 0);
  for (std::size_t i = 0; i < drawn.size(); ++i) drawn_index[drawn[i]] = i;
  for (std::size_t k = 0; k < all.size(); ++k)
    sheet.drawn_as.push_back(drawn_index[same_as[k] < 0 ? k : static_cast<std::size_t>(same_as[k])]);
  sheet.check_square = Point_2(positions.back().first + options.gap / 2 + 10,
                               positions.back().second + options.gap / 2 + 15);
  sheet.width = std::max(sheet.width, positions.back().first + check_slot + options.gap);
  sheet.height = std::max(sheet.height, positions.back().second + check_slot + options.gap);
  return sheet;
}

bool pieces_are_disjoint(const Pattern_sheet& sheet) {
  for (std::size_t i = 0; i < sheet.pieces.size(); ++i)
    for (std::size_t j = i + 1; j < sheet.pieces.size(); ++j) {
      const Sheet_piece &a = sheet.pieces[i], &b = sheet.pieces[j];
      if (a.max_x < b.min_x || b.max_x < a.min_x || a.max_y < b.min_y || b.max_y < a.min_y) continue;
      ClipperLib::Clipper clipper;
      for (const auto& p : a.cutting) clipper.AddPath(to_clipper(p), ClipperLib::ptSubject, true);
      for (const auto& p : b.cutting) clipper.AddPath(to_clipper(p), ClipperLib::ptClip, true);
      ClipperLib::Paths common;
      clipper.Execute(ClipperLib::ctIntersection, common, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      for (const auto& path : common)
        if (std::abs(ClipperLib::Area(path)) > 0) return false;
    }
  return true;
}

}  // namespace plushseg::io
