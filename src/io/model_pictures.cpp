// SPDX-License-Identifier: GPL-3.0-or-later
#include <plushseg_io/model_pictures.h>
#include <plushseg_io/sheet_drawing.h>

#include <plushseg/errors.h>

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

namespace plushseg::io {

namespace {

using Colour = std::array<double, 3>;
const Colour grey = {0.82, 0.82, 0.82};

cairo_status_t write_to_stream(void* closure, const unsigned char* data, unsigned int length) {
  auto& out = *static_cast<std::ostream*>(closure);
  out.write(reinterpret_cast<const char*>(data), length);
  return out ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

Vector_3 unit(const Vector_3& v) {
  const double l = std::sqrt(v.squared_length());
  return l > 0 ? v / l : v;
}

// What a panel shows: face colours, dark edges, dots.
struct Scene {
  std::vector<Colour> face_colour;  // empty: grey
  std::vector<bool> dark_edge;      // per edge index; empty: none
  std::vector<std::pair<Vertex_index, Colour>> dots;
};

// Orthographic z-buffer rendering of the mesh (input coordinates) into a region of an image.
class Panel_renderer {
 public:
  Panel_renderer(const Prepared_mesh& prepared, double pixels_per_unit, const Point_3& centre)
      : mesh_(prepared.mesh), scale_(pixels_per_unit), centre_(centre) {
    points_ = mesh_.property_map<Vertex_index, Point_3>("v:input_point").first;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (Vertex_index v : mesh_.vertices())
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], points_[v][i]);
        hi[i] = std::max(hi[i], points_[v][i]);
      }
    size_ = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
  }

  void draw(cairo_surface_t* image, int x0, int y0, int w, int h, const Model_view& view, const Scene& scene) {
    const Vector_3 c = unit(view.towards_camera), up = unit(view.up);
    const Vector_3 right = CGAL::cross_product(up, c);
    const Vector_3 light = unit(c + 0.6 * up + 0.3 * right);
    auto project = [&](const Point_3& p, double& sx, double& sy, double& depth) {
      const Vector_3 d = p - centre_;
      sx = x0 + w / 2.0 + scale_ * (d * right);
      sy = y0 + h / 2.0 - scale_ * (d * up);
      depth = d * c;
    };
    std::vector<float> z(static_cast<std::size_t>(w) * h, -std::numeric_limits<float>::infinity());
    cairo_surface_flush(image);
    unsigned char* data = cairo_image_surface_get_data(image);
    const int stride = cairo_image_surface_get_stride(image);
    for (Face_index f : mesh_.faces()) {
      const Halfedge_index hf = mesh_.halfedge(f);
      const Point_3 &p0 = points_[mesh_.source(hf)], &p1 = points_[mesh_.target(hf)],
                    &p2 = points_[mesh_.target(mesh_.next(hf))];
      const Vector_3 n = unit(CGAL::cross_product(p1 - p0, p2 - p0));
      if (n * c <= 0) continue;  // closed surfaces: back faces are hidden anyway
      double sx[3], sy[3], d[3];
      project(p0, sx[0], sy[0], d[0]);
      project(p1, sx[1], sy[1], d[1]);
      project(p2, sx[2], sy[2], d[2]);
      const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
      if (std::abs(area) < 1e-12) continue;
      const Colour& base = scene.face_colour.empty() ? grey : scene.face_colour[f];
      const double shade = 0.35 + 0.65 * std::max(0.0, n * light);
      const auto channel = [&](int i) { return static_cast<std::uint32_t>(std::lround(255 * std::min(1.0, base[i] * shade))); };
      const std::uint32_t pixel = 0xff000000u | channel(0) << 16 | channel(1) << 8 | channel(2);
      const int xa = std::max(x0, static_cast<int>(std::floor(std::min({sx[0], sx[1], sx[2]}))));
      const int xb = std::min(x0 + w - 1, static_cast<int>(std::ceil(std::max({sx[0], sx[1], sx[2]}))));
      const int ya = std::max(y0, static_cast<int>(std::floor(std::min({sy[0], sy[1], sy[2]}))));
      const int yb = std::min(y0 + h - 1, static_cast<int>(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
      for (int py = ya; py <= yb; ++py)
        for (int px = xa; px <= xb; ++px) {
          const double qx = px + 0.5, qy = py + 0.5;
          const double b0 = ((sx[1] - qx) * (sy[2] - qy) - (sx[2] - qx) * (sy[1] - qy)) / area;
          const double b1 = ((sx[2] - qx) * (sy[0] - qy) - (sx[0] - qx) * (sy[2] - qy)) / area;
          const double b2 = 1 - b0 - b1;
          if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
          const float depth = static_cast<float>(b0 * d[0] + b1 * d[1] + b2 * d[2]);
          float& zz = z[static_cast<std::size_t>(py - y0) * w + (px - x0)];
          if (depth <= zz) continue;
          zz = depth;
          *reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(py) * stride + px * 4) = pixel;
        }
    }
    cairo_surface_mark_dirty(image);
    // Lines and dots where the z-buffer sees them.
    const double tolerance = 0.004 * size_;
    auto visible = [&](const Point_3& p) {
      double sx, sy, depth;
      project(p, sx, sy, depth);
      const int px = static_cast<int>(sx), py = static_cast<int>(sy);
      if (px < x0 || py < y0 || px >= x0 + w || py >= y0 + h) return false;
      float best = -std::numeric_limits<float>::infinity();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = std::clamp(px + dx, x0, x0 + w - 1), qy = std::clamp(py + dy, y0, y0 + h - 1);
          best = std::max(best, z[static_cast<std::size_t>(qy - y0) * w + (qx - x0)]);
        }
      return depth >= best - tolerance;
    };
    cairo_t* cr = cairo_create(image);
    cairo_rectangle(cr, x0, y0, w, h);
    cairo_clip(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 1.6);
    cairo_set_source_rgb(cr, 0.12, 0.1, 0.1);
    if (!scene.dark_edge.empty())
      for (Edge_index e : mesh_.edges()) {
        if (!scene.dark_edge[e]) continue;
        const Point_3 &a = points_[mesh_.vertex(e, 0)], &b = points_[mesh_.vertex(e, 1)];
        if (!visible(CGAL::midpoint(a, b))) continue;
        double ax, ay, bx, by, depth;
        project(a, ax, ay, depth);
        project(b, bx, by, depth);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
      }
    cairo_stroke(cr);
    for (const auto& [v, colour] : scene.dots) {
      if (!visible(points_[v])) continue;
      double sx, sy, depth;
      project(points_[v], sx, sy, depth);
      cairo_arc(cr, sx, sy, 4.5, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, colour[0], colour[1], colour[2]);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
    }
    cairo_destroy(cr);
  }

  // Pixels per unit that fit the model into w × h in every one of the views.
  static double fitting_scale(const Prepared_mesh& prepared, const std::vector<Model_view>& views, int w, int h,
                              Point_3& centre) {
    const auto points = prepared.mesh.property_map<Vertex_index, Point_3>("v:input_point").first;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (Vertex_index v : prepared.mesh.vertices())
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], points[v][i]);
        hi[i] = std::max(hi[i], points[v][i]);
      }
    centre = Point_3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    double scale = std::numeric_limits<double>::infinity();
    for (const Model_view& view : views) {
      const Vector_3 c = unit(view.towards_camera), up = unit(view.up), right = CGAL::cross_product(up, c);
      double extent_x = 0, extent_y = 0;
      for (Vertex_index v : prepared.mesh.vertices()) {
        const Vector_3 d = points[v] - centre;
        extent_x = std::max(extent_x, std::abs(d * right));
        extent_y = std::max(extent_y, std::abs(d * up));
      }
      if (extent_x > 0) scale = std::min(scale, 0.45 * w / extent_x);
      if (extent_y > 0) scale = std::min(scale, 0.45 * h / extent_y);
    }
    return std::isfinite(scale) ? scale : 1.0;
  }

 private:
  const Surface_mesh& mesh_;
  Surface_mesh::Property_map<Vertex_index, Point_3> points_;
  double scale_;
  Point_3 centre_;
  double size_ = 1;
};

void caption(cairo_t* cr, const std::string& text, double x, double y, double size, bool bold = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - e.width / 2 - e.x_bearing, y);
  cairo_show_text(cr, text.c_str());
}

// The drawn pieces' sewing outlines, as packed, scaled into a region.
void draw_outlines(cairo_t* cr, const Pattern_sheet& sheet, double x0, double y0, double w, double h) {
  if (!(sheet.width > 0 && sheet.height > 0)) return;
  const double s = std::min(w / sheet.width, h / sheet.height);
  const double ox = x0 + (w - s * sheet.width) / 2, oy = y0 + (h - s * sheet.height) / 2;
  for (std::size_t k = 0; k < sheet.pieces.size(); ++k) {
    const Sheet_piece& piece = sheet.pieces[k];
    cairo_new_path(cr);
    for (const Point_2& p : piece.sewing) cairo_line_to(cr, ox + s * p.x(), oy + s * (sheet.height - p.y()));
    cairo_close_path(cr);
    const Colour colour = piece_colour(k);
    cairo_set_source_rgb(cr, colour[0], colour[1], colour[2]);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.12, 0.1, 0.1);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    if (piece.on_fold && piece.sewing.size() >= 2) {  // the fold: dashed, as on the sheet
      const double dash[] = {4.0, 2.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_line_width(cr, 2.0);
      cairo_move_to(cr, ox + s * piece.sewing.back().x(), oy + s * (sheet.height - piece.sewing.back().y()));
      cairo_line_to(cr, ox + s * piece.sewing.front().x(), oy + s * (sheet.height - piece.sewing.front().y()));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    const double font = std::clamp(s * std::min(piece.max_x - piece.min_x, piece.max_y - piece.min_y) / 3, 7.0, 14.0);
    caption(cr, piece.name + (piece.copies > 1 ? " \u00d7" + std::to_string(piece.copies) : "") +
                    (piece.on_fold ? " (fold)" : ""),
            ox + s * piece.label_at.x(), oy + s * (sheet.height - piece.label_at.y()) + font / 3, font);
  }
}

std::vector<Colour> face_colours(const Prepared_mesh& prepared, const std::vector<std::size_t>& face_piece,
                                 const Pattern_sheet& sheet) {
  std::vector<Colour> colours(prepared.mesh.number_of_faces(), grey);
  for (Face_index f : prepared.mesh.faces()) {
    const std::size_t p = face_piece.at(f);
    if (p < sheet.drawn_as.size()) colours[f] = piece_colour(sheet.drawn_as[p]);
  }
  return colours;
}

std::vector<bool> final_seams(const Prepared_mesh& prepared) {
  const auto [seams, found] = prepared.mesh.property_map<Edge_index, bool>("e:seam");
  if (!found) throw Invalid_argument("pictures: the mesh has no seam map");
  std::vector<bool> dark(prepared.mesh.number_of_edges(), false);
  for (Edge_index e : prepared.mesh.edges()) dark[e] = seams[e];
  return dark;
}

void finish(cairo_surface_t* image, std::ostream& out, const char* what) {
  cairo_surface_flush(image);
  const cairo_status_t status = cairo_surface_write_to_png_stream(image, write_to_stream, &out);
  cairo_surface_destroy(image);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(status));
}

cairo_surface_t* white_image(int w, int h) {
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(image);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_destroy(cr);
  return image;
}

}  // namespace

std::vector<Model_view> front_side_back(const Vector_3& up) {
  const Vector_3 u = unit(up);
  const double ax = std::abs(u.x()), ay = std::abs(u.y()), az = std::abs(u.z());
  Vector_3 front = az > ax && az > ay ? Vector_3(0, -1, 0) : Vector_3(0, 0, 1);
  front = unit(front - (front * u) * u);  // perpendicular to up
  const Vector_3 side = CGAL::cross_product(u, front);
  return {{"front", front, u}, {"side", side, u}, {"back", -front, u}};
}

void write_preview_png(std::ostream& out, const Prepared_mesh& prepared,
                       const std::vector<std::size_t>& face_piece, const Pattern_sheet& sheet,
                       const Vector_3& up, const std::string& title) {
  const int panel_w = 420, panel_h = 520, top = 44, bottom = 28, outlines_w = 560;
  const int width = 3 * panel_w + outlines_w, height = top + panel_h + bottom;
  const auto views = front_side_back(up);
  Point_3 centre;
  const double scale = Panel_renderer::fitting_scale(prepared, views, panel_w, panel_h, centre);
  Panel_renderer renderer(prepared, scale, centre);
  Scene scene;
  scene.face_colour = face_colours(prepared, face_piece, sheet);
  scene.dark_edge = final_seams(prepared);
  cairo_surface_t* image = white_image(width, height);
  for (int i = 0; i < 3; ++i) renderer.draw(image, i * panel_w, top, panel_w, panel_h, views[i], scene);
  cairo_t* cr = cairo_create(image);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  caption(cr, title, width / 2.0, 28, 20, true);
  for (int i = 0; i < 3; ++i) caption(cr, views[i].name, i * panel_w + panel_w / 2.0, top + panel_h + 18, 15);
  draw_outlines(cr, sheet, 3 * panel_w + 10, top + 10, outlines_w - 20, panel_h - 20);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  caption(cr, "pattern pieces (sewing lines)", 3 * panel_w + outlines_w / 2.0, top + panel_h + 18, 15);
  cairo_destroy(cr);
  finish(image, out, "preview.png");
}

void write_stages_png(std::ostream& out, const Prepared_mesh& prepared,
                      const std::vector<Vertex_index>& extrema, const std::vector<bool>& initial_seams,
                      const std::vector<std::size_t>& face_piece, const Pattern_sheet& sheet,
                      const Vector_3& up, const std::string& title) {
  const int panel_w = 400, panel_h = 480, top = 44, bottom = 30;
  const int width = 4 * panel_w, height = top + panel_h + bottom;
  const std::vector<Model_view> front = {front_side_back(up).front()};
  Point_3 centre;
  const double scale = Panel_renderer::fitting_scale(prepared, front, panel_w, panel_h, centre);
  Panel_renderer renderer(prepared, scale, centre);
  const auto phi = prepared.mesh.property_map<Vertex_index, double>("v:conformal_factor");
  Scene input, dots, candidate, pieces;
  for (Vertex_index v : extrema)
    dots.dots.push_back({v, phi.second && phi.first[v] < 0 ? Colour{0.2, 0.35, 0.95} : Colour{0.95, 0.2, 0.15}});
  candidate.dark_edge = initial_seams;
  pieces.face_colour = face_colours(prepared, face_piece, sheet);
  pieces.dark_edge = final_seams(prepared);
  cairo_surface_t* image = white_image(width, height);
  const Scene* scenes[] = {&input, &dots, &candidate, &pieces};
  for (int i = 0; i < 4; ++i) renderer.draw(image, i * panel_w, top, panel_w, panel_h, front.front(), *scenes[i]);
  std::size_t s_edges = std::count(initial_seams.begin(), initial_seams.end(), true);
  const std::string captions[] = {
      "input", std::to_string(extrema.size()) + " extrema of \u03c6 (red max, blue min)",
      "initial seams S (" + std::to_string(s_edges) + " edges)",
      "after seam removal (" + std::to_string(face_piece.empty() ? 0 : sheet.drawn_as.size()) + " pieces)"};
  cairo_t* cr = cairo_create(image);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  caption(cr, title, width / 2.0, 28, 20, true);
  for (int i = 0; i < 4; ++i) caption(cr, captions[i], i * panel_w + panel_w / 2.0, top + panel_h + 20, 15);
  cairo_destroy(cr);
  finish(image, out, "stages.png");
}

}  // namespace plushseg::io
