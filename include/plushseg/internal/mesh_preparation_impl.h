// SPDX-License-Identifier: GPL-3.0-or-later
//
// Implementation of mesh_preparation.h. Included by that header in header-only mode, and
// compiled once by src/instances/ in separate-compilation mode.
#pragma once

#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>
#include <plushseg/internal/ply_reader.h>

#include <CGAL/IO/OBJ.h>
#include <CGAL/exceptions.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <unordered_map>

namespace plushseg {
namespace internal {

// Face labels from OBJ `usemtl` or `g` statements. CGAL's OBJ reader makes one polygon per `f`
// line in file order, so the n-th `f` line here is polygon n there.
inline void read_obj_face_labels(const std::string& path, Face_label_source source,
                                 Polygon_soup& soup) {
  std::ifstream in(path);
  const std::string keyword = source == Face_label_source::obj_group ? "g" : "usemtl";
  std::map<std::string, int> ids;
  int current = -1;
  std::string line;
  std::vector<int> labels;
  labels.reserve(soup.polygons.size());
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string tag;
    if (!(words >> tag)) continue;
    if (tag == "f") {
      labels.push_back(current);
    } else if (tag == keyword) {
      std::string name, word;
      while (words >> word) name += (name.empty() ? "" : " ") + word;
      auto [it, inserted] = ids.emplace(name, static_cast<int>(ids.size()));
      if (inserted) soup.label_names.push_back(name);
      current = it->second;
    }
  }
  // Only a file that names at least two labels has label boundaries.
  if (labels.size() == soup.polygons.size() && ids.size() >= 2) {
    soup.face_labels = std::move(labels);
  } else {
    soup.label_names.clear();
  }
}

// `text` with control characters shown as '?', for a one-line message.
inline std::string printable(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) == 127) c = '?';
  return text;
}

// ASCII OFF, read here rather than by CGAL 5.5's File_scanner_OFF, which on malformed input
// converts negative or huge numbers to std::size_t and reads past its buffers (found by
// fuzzing: undefined behaviour and heap overflows). Geomview's layout: a keyword
// ([ST][C][N][4]OFF), the counts (on the keyword's line or the next), one vertex per line
// (x y z, then normals, colours or texture coordinates, ignored), one face per line (n, n
// indices, then an optional colour, ignored); `#` starts a comment. Returns false with
// `problem` set when the file is not such a file; "" for BINARY files (CGAL reads those).
inline bool read_ascii_off(const std::string& path, Polygon_soup& soup, std::string& problem) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  auto next_line = [&](std::istringstream& words) {
    while (std::getline(in, line)) {
      if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r\f\v") == std::string::npos) continue;
      words.clear();
      words.str(line);
      return true;
    }
    return false;
  };
  std::istringstream words;
  if (!next_line(words)) return problem = "the file holds no OFF header", false;
  std::string keyword;
  words >> keyword;
  static const std::set<std::string> keywords = {"OFF",  "COFF",   "NOFF",   "CNOFF",   "STOFF",
                                                 "STCOFF", "STNOFF", "STCNOFF", "4OFF", "C4OFF"};
  if (!keywords.count(keyword)) return problem = "the header starts with '" + printable(keyword) + "', not an OFF keyword", false;
  long long vertices = -1, faces = -1;
  std::string rest;
  if (!(words >> vertices >> faces)) {
    words.clear();
    if (words >> rest && rest == "BINARY") return problem = "", false;
    if (!next_line(words) || !(words >> vertices >> faces))
      return problem = "the header has no vertex and face counts", false;
  }
  // Every vertex and face takes a few bytes: counts beyond the file's size are not believed.
  std::error_code ec;
  const auto bytes = static_cast<long long>(std::filesystem::file_size(path, ec));
  if (vertices < 0 || faces < 0 || vertices > bytes || faces > bytes)
    return problem = "the header's counts (" + std::to_string(vertices) + " vertices, " + std::to_string(faces) +
                     " faces) do not fit a file of " + std::to_string(bytes) + " bytes", false;
  soup.points.reserve(static_cast<std::size_t>(vertices));
  for (long long v = 0; v < vertices; ++v) {
    if (!next_line(words)) return problem = "truncated: the file ends at vertex " + std::to_string(v), false;
    std::string x, y, z;
    if (!(words >> x >> y >> z)) return problem = "vertex " + std::to_string(v) + " has fewer than three coordinates", false;
    double c[3];
    const std::string* text[3] = {&x, &y, &z};
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      c[k] = std::strtod(text[k]->c_str(), &end);
      if (end == text[k]->c_str() || *end != '\0')
        return problem = "vertex " + std::to_string(v) + " has a coordinate '" + printable(*text[k]) + "' that is not a number", false;
    }
    soup.points.emplace_back(c[0], c[1], c[2]);
  }
  soup.polygons.reserve(static_cast<std::size_t>(faces));
  for (long long f = 0; f < faces; ++f) {
    if (!next_line(words)) return problem = "truncated: the file ends at face " + std::to_string(f), false;
    long long n = -1;
    if (!(words >> n) || n < 0 || n > vertices)
      return problem = "face " + std::to_string(f) + " does not start with a vertex count from 0 to " + std::to_string(vertices), false;
    auto& polygon = soup.polygons.emplace_back();
    for (long long k = 0; k < n; ++k) {
      long long index = -1;
      if (!(words >> index) || index < 0)
        return problem = "face " + std::to_string(f) + " has a corner that is not a vertex index", false;
      polygon.push_back(static_cast<std::size_t>(index));
    }
  }
  return true;
}

// A PLY file through plushseg's own reader (internal/ply_reader.h). The label property's
// distinct non-negative values become labels 0, 1, ... in increasing order; negative values
// mean "no label". Returns false with `problem` set when the file cannot be read.
inline bool read_ply_file(const std::string& path, const Read_options& options, Polygon_soup& soup,
                          std::string& problem) {
  Ply_contents contents;
  const std::string label_property = options.labels == Face_label_source::none ? "" : options.ply_label_property;
  if (!read_ply(path, label_property, contents, problem)) return false;
  soup.points = std::move(contents.points);
  soup.polygons = std::move(contents.polygons);
  std::set<long long> distinct;
  for (long long l : contents.labels)
    if (l >= 0) distinct.insert(l);
  if (distinct.size() < 2 || contents.labels.size() != soup.polygons.size()) return true;  // no boundaries
  std::map<long long, int> id;
  for (long long l : distinct) {
    id.emplace(l, static_cast<int>(id.size()));
    soup.label_names.push_back(options.ply_label_property + " " + std::to_string(l));
  }
  soup.face_labels.reserve(contents.labels.size());
  for (long long l : contents.labels) soup.face_labels.push_back(l < 0 ? -1 : id.at(l));
  return true;
}

// CGAL's readers say only that reading failed. For the common text-file faults, find the
// reason, so that the user reads "line 7: 'nan' is not a finite coordinate" instead.
inline bool is_non_finite_token(std::string word) {
  std::transform(word.begin(), word.end(), word.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!word.empty() && (word[0] == '-' || word[0] == '+')) word.erase(0, 1);
  return word == "nan" || word == "inf" || word == "infinity" || word.rfind("nan(", 0) == 0;
}

inline std::string diagnose_unreadable_file(const std::string& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t line_number = 0;
  // OFF: header, counts, vertex lines, face lines.
  std::size_t vertices = 0, faces = 0, seen_vertices = 0, seen_faces = 0;
  int off_state = 0;  // 0 header, 1 counts, 2 vertices, 3 faces
  bool binary_ply = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (ext == "ply" && line.rfind("format binary", 0) == 0) binary_ply = true;
    if (binary_ply) return "";
    std::istringstream words(line);
    std::vector<std::string> tokens;
    for (std::string w; words >> w;) {
      if (w[0] == '#') break;
      tokens.push_back(w);
    }
    for (const std::string& w : tokens)
      if (is_non_finite_token(w))
        return "line " + std::to_string(line_number) + ": '" + w +
               "' is not a finite coordinate (vertices need finite x, y, z)";
    if (ext != "off" || tokens.empty()) continue;
    if (off_state == 0) {
      if (tokens[0].find("OFF") == std::string::npos) return "";
      off_state = 1;
      tokens.erase(tokens.begin());
      if (tokens.empty()) continue;
    }
    if (off_state == 1) {
      try {
        vertices = std::stoull(tokens.at(0));
        faces = std::stoull(tokens.at(1));
      } catch (const std::exception&) {
        return "line " + std::to_string(line_number) + ": expected the vertex and face counts";
      }
      off_state = vertices > 0 ? 2 : 3;
    } else if (off_state == 2) {
      if (++seen_vertices == vertices) off_state = 3;
    } else if (off_state == 3) {
      ++seen_faces;
      std::size_t corners = 0;
      try {
        corners = std::stoull(tokens[0]);
        for (std::size_t k = 1; k <= corners && k < tokens.size(); ++k) {
          const long long v = std::stoll(tokens[k]);
          if (v < 0 || static_cast<std::size_t>(v) >= vertices)
            return "face " + std::to_string(seen_faces - 1) + " refers to vertex " + tokens[k] +
                   ", but there are only " + std::to_string(vertices) + " vertices";
        }
      } catch (const std::exception&) {
        return "line " + std::to_string(line_number) + ": malformed face";
      }
      if (tokens.size() < corners + 1)
        return "line " + std::to_string(line_number) + ": the face lists fewer corners than it says";
    }
  }
  if (ext == "off" && off_state >= 1 && (seen_vertices < vertices || seen_faces < faces))
    return "truncated: the header announces " + std::to_string(vertices) + " vertices and " +
           std::to_string(faces) + " faces, the file has " + std::to_string(seen_vertices) +
           " and " + std::to_string(seen_faces);
  return "";
}

}  // namespace internal

PLUSHSEG_DECL Polygon_soup read_polygon_soup_file(const std::string& path,
                                                 const Read_options& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Input_error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Input_error(path + ": is a directory, not a mesh file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw Input_error(path + ": cannot read the file (" + ec.message() + ")");
  if (size == 0) throw Input_error(path + ": the file is empty");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Input_error(path + ": cannot open the file for reading");
  }

  const std::string ext = file_extension(path);
  Polygon_soup soup;
  bool ok = false;
  try {
    if (ext == "off") {
      std::string problem;
      ok = internal::read_ascii_off(path, soup, problem);
      if (!ok && !problem.empty()) throw Input_error(path + ": " + problem);
      if (!ok) {  // BINARY
        soup = Polygon_soup();
        std::ifstream in(path, std::ios::binary);
        ok = CGAL::IO::read_OFF(in, soup.points, soup.polygons);
      }
    } else if (ext == "obj") {
      std::ifstream in(path);
      ok = CGAL::IO::read_OBJ(in, soup.points, soup.polygons);
    } else if (ext == "ply") {
      std::string problem;
      if (!internal::read_ply_file(path, options, soup, problem)) throw Input_error(path + ": " + internal::printable(problem));
      ok = true;
    } else if (ext == "stl") {
      std::ifstream in(path, std::ios::binary);
      ok = CGAL::IO::read_STL(in, soup.points, soup.polygons);
    } else {
      throw Input_error(path + ": unsupported file type '" + (ext.empty() ? "" : "." + ext) +
                        "' (plushseg reads .off, .obj, .ply and .stl)");
    }
  } catch (const Input_error&) {
    throw;
  } catch (const std::exception& e) {
    throw Input_error(path + ": not a readable " + ext + " file (" + internal::printable(e.what()) + ")");
  }
  if (!ok || (soup.points.empty() && soup.polygons.empty())) {
    const std::string reason = internal::diagnose_unreadable_file(path, ext);
    if (!reason.empty()) throw Input_error(path + ": " + reason);
    if (soup.points.empty() && soup.polygons.empty())
      throw Input_error(path + ": not a readable " + ext + " file, or it holds no mesh");
    throw Input_error(path + ": not a valid " + ext + " file (malformed or truncated)");
  }
  if (soup.points.empty()) throw Input_error(path + ": the mesh has no vertices");
  if (soup.polygons.empty()) throw Input_error(path + ": the mesh has no faces");

  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Point_3& p = soup.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Input_error(path + ": vertex " + std::to_string(i) +
                        " has a coordinate that is not a finite number");
  }
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    for (std::size_t v : soup.polygons[f]) {
      if (v >= soup.points.size())
        throw Input_error(path + ": face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(static_cast<long long>(v)) + ", but there are only " +
                          std::to_string(soup.points.size()) + " vertices");
    }
  }

  if (ext == "obj" && (options.labels == Face_label_source::obj_material ||
                       options.labels == Face_label_source::obj_group))
    internal::read_obj_face_labels(path, options.labels, soup);
  return soup;
}

namespace internal {

struct Lexicographic_less {
  bool operator()(const Point_3& a, const Point_3& b) const {
    if (a.x() != b.x()) return a.x() < b.x();
    if (a.y() != b.y()) return a.y() < b.y();
    return a.z() < b.z();
  }
};

struct Soup_orientation_visitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<std::pair<std::size_t, std::size_t>>* duplicates = nullptr;
  std::size_t* reversed = nullptr;
  void duplicated_vertex(std::size_t original, std::size_t copy) {
    duplicates->emplace_back(original, copy);
  }
  void polygon_orientation_reversed(std::size_t) { ++*reversed; }
};

// Triangulates one polygon (corners as indices into `points`) into `out`, oriented as the
// polygon is.
inline void triangulate_polygon(const std::vector<Point_3>& points,
                                const std::vector<std::size_t>& polygon,
                                std::vector<std::array<std::size_t, 3>>& out) {
  const std::size_t n = polygon.size();
  std::vector<Point_3> ring;
  for (std::size_t i : polygon) ring.push_back(points[i]);
  std::vector<CGAL::Triple<int, int, int>> triangles;
  CGAL::Polygon_mesh_processing::triangulate_hole_polyline(ring, std::back_inserter(triangles));
  if (triangles.size() != n - 2) {
    // The minimal-area search found no valid triangulation (a degenerate polygon): a fan.
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
    return;
  }
  // The triangles of a triangulation share one orientation; compare it with the polygon's on
  // one boundary edge.
  bool reverse = false;
  for (const auto& t : triangles) {
    const std::array<int, 3> c{t.first, t.second, t.third};
    bool decided = false;
    for (int k = 0; k < 3; ++k) {
      const int a = c[k], b = c[(k + 1) % 3];
      if ((a + 1) % static_cast<int>(n) == b) { decided = true; break; }
      if ((b + 1) % static_cast<int>(n) == a) { decided = true; reverse = true; break; }
    }
    if (decided) break;
  }
  for (const auto& t : triangles) {
    if (reverse)
      out.push_back({polygon[t.first], polygon[t.third], polygon[t.second]});
    else
      out.push_back({polygon[t.first], polygon[t.second], polygon[t.third]});
  }
}

// The similarity that puts a point set in its canonical pose: principal axes, bounding-box
// centre at the origin, diagonal 1. Why: every later result is then independent of the
// input's rotation, placement and scale, and, with the canonical vertex order below, of its
// numbering.
inline Normalization canonical_frame(const std::vector<Point_3>& points) {
  const std::size_t n = points.size();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Point_3& p : points) mean += Eigen::Vector3d(p.x(), p.y(), p.z());
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Point_3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x(), p.y(), p.z()) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  Eigen::Matrix3d axes;  // columns: principal axes, largest variance first
  for (int k = 0; k < 3; ++k) axes.col(k) = eigen.eigenvectors().col(2 - k);
  for (int k = 0; k < 2; ++k) {  // fix two axes' signs by the third moment...
    double skew = 0;
    for (const Point_3& p : points) {
      const double t = (Eigen::Vector3d(p.x(), p.y(), p.z()) - mean).dot(axes.col(k));
      skew += t * t * t;
    }
    if (skew < 0) axes.col(k) = -axes.col(k);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));  // ...and keep the frame right-handed
  Normalization frame;
  for (int k = 0; k < 3; ++k) frame.axes[k] = Vector_3(axes(0, k), axes(1, k), axes(2, k));
  frame.center = Point_3(mean.x(), mean.y(), mean.z());
  // Re-centre on the bounding box in that frame and scale its diagonal to 1.
  CGAL::Bbox_3 box;
  for (const Point_3& p : points) box += frame.to_working(p).bbox();
  const double diagonal =
      std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                CGAL::square(box.zmax() - box.zmin()));
  if (!(diagonal > 0) || !std::isfinite(diagonal))
    throw Input_error("the mesh has no extent (all vertices at one point) or is too large to "
                      "represent");
  frame.center = frame.to_input(Point_3((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2,
                                        (box.zmin() + box.zmax()) / 2));
  frame.scale = 1.0 / diagonal;
  return frame;
}

// Working coordinates on a grid of 2^-32: rotation and scaling noise (1e-16) vanishes.
inline Point_3 quantized(const Point_3& p) {
  auto q = [](double x) { return std::ldexp(std::nearbyint(std::ldexp(x, 32)), -32); };
  return Point_3(q(p.x()), q(p.y()), q(p.z()));
}

}  // namespace internal

PLUSHSEG_DECL Prepared_mesh prepare_mesh(const Polygon_soup& soup,
                                         const Preparation_options& options) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  Prepared_mesh result;
  result.input_points = soup.points;
  Preparation_report& report = result.report;
  report.input_vertices = soup.points.size();
  report.input_faces = soup.polygons.size();
  if (soup.points.empty()) throw Input_error("the mesh has no vertices");
  if (soup.polygons.empty()) throw Input_error("the mesh has no faces");
  const bool has_labels = !soup.face_labels.empty();
  if (has_labels && soup.face_labels.size() != soup.polygons.size())
    throw Invalid_argument("prepare_mesh: face_labels must have one entry per polygon");

  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    const Point_3& p = soup.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Input_error("vertex " + std::to_string(i) + " has a non-finite coordinate");
  }

  // 1. Merge vertices at exactly the same position; the lowest input index represents them.
  std::vector<std::size_t> sorted(soup.points.size());
  std::iota(sorted.begin(), sorted.end(), std::size_t(0));
  internal::Lexicographic_less less;
  std::stable_sort(sorted.begin(), sorted.end(), [&](std::size_t a, std::size_t b) {
    return less(soup.points[a], soup.points[b]);
  });
  std::vector<std::size_t> merged(soup.points.size());  // input index -> unique point
  std::vector<Point_3> points;                            // unique points
  std::vector<std::size_t> point_input_index;             // unique point -> input index
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    const std::size_t i = sorted[k];
    if (k == 0 || soup.points[i] != soup.points[sorted[k - 1]]) {
      points.push_back(soup.points[i]);
      point_input_index.push_back(i);
    } else {
      ++report.duplicate_vertices_merged;
    }
    merged[i] = points.size() - 1;
  }

  // 2. Clean polygons and triangulate them.
  std::vector<std::array<std::size_t, 3>> triangles;
  std::vector<std::size_t> triangle_face;  // input polygon of each triangle
  std::set<std::array<std::size_t, 3>> seen;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    std::vector<std::size_t> polygon;
    for (std::size_t v : soup.polygons[f]) {
      if (v >= soup.points.size())
        throw Input_error("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                          ", but there are only " + std::to_string(soup.points.size()) +
                          " vertices");
      const std::size_t m = merged[v];
      if (polygon.empty() || polygon.back() != m) polygon.push_back(m);
    }
    while (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
    std::vector<std::size_t> distinct = polygon;
    std::sort(distinct.begin(), distinct.end());
    if (polygon.size() < 3 || std::adjacent_find(distinct.begin(), distinct.end()) != distinct.end()) {
      ++report.degenerate_faces_removed;
      continue;
    }
    std::vector<std::array<std::size_t, 3>> pieces;
    if (polygon.size() == 3) {
      pieces.push_back({polygon[0], polygon[1], polygon[2]});
    } else {
      internal::triangulate_polygon(points, polygon, pieces);
      ++report.polygons_triangulated;
      report.triangles_from_polygons += pieces.size();
    }
    for (const auto& t : pieces) {
      std::array<std::size_t, 3> key = t;
      std::sort(key.begin(), key.end());
      if (!seen.insert(key).second) {
        ++report.duplicate_faces_removed;
        continue;
      }
      triangles.push_back(t);
      triangle_face.push_back(f);
    }
  }
  if (triangles.empty())
    throw Input_error("nothing is left of the mesh after removing degenerate faces");

  // 3. Consistent orientation; CGAL duplicates the points where the soup is not manifold.
  std::vector<std::pair<std::size_t, std::size_t>> duplicated;
  internal::Soup_orientation_visitor visitor;
  visitor.duplicates = &duplicated;
  visitor.reversed = &report.faces_reoriented;
  PMP::orient_polygon_soup(points, triangles, CGAL::parameters::visitor(visitor));
  point_input_index.resize(points.size());
  for (const auto& [original, copy] : duplicated)
    point_input_index[copy] = point_input_index[original];
  report.non_manifold_vertices_split += duplicated.size();
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles))
    throw Input_error("the faces cannot be joined into a manifold surface");

  // 4. An intermediate mesh for the repairs that need connectivity.
  Surface_mesh mesh;
  auto v_input = mesh.add_property_map<Vertex_index, std::size_t>("v:input_index").first;
  auto v_point = mesh.add_property_map<Vertex_index, Point_3>("v:input_point").first;
  auto f_input = mesh.add_property_map<Face_index, std::size_t>("f:input_index").first;
  std::vector<Vertex_index> vertex_of(points.size());
  std::vector<char> used(points.size(), 0);
  for (const auto& t : triangles)
    for (std::size_t v : t) used[v] = 1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!used[i]) continue;
    vertex_of[i] = mesh.add_vertex(points[i]);
    v_input[vertex_of[i]] = point_input_index[i];
    v_point[vertex_of[i]] = points[i];
  }
  std::size_t used_unique = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (used[i] && i < points.size() - duplicated.size()) ++used_unique;
  report.isolated_vertices_removed =
      soup.points.size() - report.duplicate_vertices_merged - used_unique;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Face_index f = mesh.add_face(vertex_of[triangles[t][0]], vertex_of[triangles[t][1]],
                                       vertex_of[triangles[t][2]]);
    if (f == Surface_mesh::null_face())
      throw Input_error("the faces cannot be joined into a manifold surface");
    f_input[f] = triangle_face[t];
  }

  // 5. Zero-area faces: CGAL collapses or flips them away, keeping the surface closed (a flip
  //    keeps the face count, so count the degenerate faces found, not the faces lost).
  std::size_t degenerate = 0;
  for (Face_index f : mesh.faces())
    if (PMP::is_degenerate_triangle_face(f, mesh)) ++degenerate;
  if (degenerate > 0) {
    PMP::remove_degenerate_faces(mesh);
    PMP::remove_isolated_vertices(mesh);
    report.degenerate_faces_removed += degenerate;
    for (Face_index f : mesh.faces())
      if (PMP::is_degenerate_triangle_face(f, mesh))
        throw Input_error("degenerate faces remain that cannot be removed");
    std::vector<std::vector<Vertex_index>> copies;
    report.non_manifold_vertices_split += PMP::duplicate_non_manifold_vertices(
        mesh, CGAL::parameters::output_iterator(std::back_inserter(copies)));
    for (const auto& group : copies)
      for (std::size_t k = 1; k < group.size(); ++k) {
        v_input[group[k]] = v_input[group[0]];
        v_point[group[k]] = v_point[group[0]];
      }
  }
  if (mesh.number_of_faces() == 0)
    throw Input_error("nothing is left of the mesh after removing degenerate faces");

  // 6. A closed surface bounds a volume: orient it outward.
  if (CGAL::is_closed(mesh)) {
    auto cycle = [&mesh](Face_index f) {
      std::array<Vertex_index, 3> c;
      int k = 0;
      for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) c[k++] = v;
      std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
      return c;
    };
    std::vector<std::array<Vertex_index, 3>> before;
    for (Face_index f : mesh.faces()) before.push_back(cycle(f));
    try {
      PMP::orient_to_bound_a_volume(mesh);
    } catch (const CGAL::Failure_exception&) {
      // CGAL's checks (debug builds) refuse a component that bounds no volume (all its
      // extreme faces in a plane, found by fuzzing); such a component keeps its orientation.
    }
    std::size_t k = 0;
    for (Face_index f : mesh.faces())
      if (cycle(f) != before[k++]) ++report.faces_reoriented;
  }

  // 7. The working mesh, rebuilt in the canonical pose and in canonical order: vertices
  //    sorted by working position, faces by their sorted corners.
  std::vector<Vertex_index> old_vertices(mesh.vertices().begin(), mesh.vertices().end());
  std::vector<Point_3> old_points;
  std::vector<std::size_t> old_input;
  for (Vertex_index v : old_vertices) {
    old_points.push_back(v_point[v]);
    old_input.push_back(v_input[v]);
  }
  if (options.normalize) result.normalization = internal::canonical_frame(old_points);
  std::vector<Point_3> working(old_points.size());
  for (std::size_t i = 0; i < old_points.size(); ++i)
    working[i] = options.normalize ? internal::quantized(result.normalization.to_working(old_points[i]))
                                   : old_points[i];
  std::vector<std::size_t> order(old_points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  internal::Lexicographic_less by_position;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (working[a] != working[b]) return by_position(working[a], working[b]);
    return old_input[a] < old_input[b];
  });
  std::vector<std::size_t> rank(mesh.number_of_vertices() + mesh.number_of_removed_vertices());
  for (std::size_t r = 0; r < order.size(); ++r) rank[old_vertices[order[r]]] = r;
  struct Canonical_face {
    std::array<std::size_t, 3> corners;
    std::size_t input_face;
  };
  std::vector<Canonical_face> faces;
  for (Face_index f : mesh.faces()) {
    std::array<std::size_t, 3> c;
    int k = 0;
    for (Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) c[k++] = rank[v];
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    faces.push_back({c, f_input[f]});
  }
  std::sort(faces.begin(), faces.end(), [](const Canonical_face& a, const Canonical_face& b) {
    return a.corners < b.corners;
  });

  Surface_mesh& out = result.mesh;
  out.reserve(order.size(), 3 * faces.size() / 2, faces.size());
  auto out_v_input = out.add_property_map<Vertex_index, std::size_t>("v:input_index").first;
  auto out_v_point = out.add_property_map<Vertex_index, Point_3>("v:input_point").first;
  auto out_f_input = out.add_property_map<Face_index, std::size_t>("f:input_index").first;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const Vertex_index v = out.add_vertex(working[order[r]]);
    out_v_input[v] = old_input[order[r]];
    out_v_point[v] = old_points[order[r]];
  }
  for (const Canonical_face& cf : faces) {
    const Face_index f = out.add_face(Vertex_index(cf.corners[0]), Vertex_index(cf.corners[1]),
                                      Vertex_index(cf.corners[2]));
    if (f == Surface_mesh::null_face())
      throw Input_error("the faces cannot be joined into a manifold surface");
    out_f_input[f] = cf.input_face;
  }
  if (has_labels) {
    auto labels = out.add_property_map<Face_index, int>("f:input_label", -1).first;
    for (Face_index f : out.faces()) labels[f] = soup.face_labels[out_f_input[f]];
    result.label_names = soup.label_names;
  }
  for (Face_index f : out.faces())
    if (PMP::is_degenerate_triangle_face(f, out))
      throw Input_error("a face is too thin to survive normalisation (its height is below 1e-10 "
                        "of the model's size)");

  // 9. What we have.
  report.vertices = out.number_of_vertices();
  report.faces = out.number_of_faces();
  report.edges = out.number_of_edges();
  for (Edge_index e : out.edges())
    if (out.is_border(e)) ++report.border_edges;
  report.closed = report.border_edges == 0;
  auto component = out.add_property_map<Face_index, std::size_t>("f:plushseg_tmp_component").first;
  report.components = PMP::connected_components(out, component);
  out.remove_property_map(component);
  report.euler_characteristic = static_cast<long>(report.vertices) -
                                static_cast<long>(report.edges) +
                                static_cast<long>(report.faces);
  return result;
}

PLUSHSEG_DECL Prepared_mesh load_mesh(const std::string& path, const Read_options& read,
                                      const Preparation_options& prepare) {
  Polygon_soup soup = read_polygon_soup_file(path, read);
  try {
    return prepare_mesh(soup, prepare);
  } catch (const Input_error& e) {
    throw Input_error(path + ": " + e.what());
  }
}

}  // namespace plushseg
