// SPDX-License-Identifier: GPL-3.0-or-later
//
// Stage 0: load and prepare. Reads a mesh file into a polygon soup, repairs what can be
// repaired (polygons, duplicate vertices, degenerate faces, non-manifold vertices, inconsistent
// orientation) and builds the working triangle mesh: normalised in position and scale, with its
// vertices and faces in a canonical order, and with maps back to the input.
//
// Why a canonical order: some later steps (CGAL's skeletonisation, edge-collapse
// simplification) depend on the order in which they visit the mesh. Sorting the vertices by
// their position in the mesh's principal frame makes every result independent of the input's
// vertex and face numbering, and of its rotation, translation and scale.
#pragma once

#include <plushseg/config.h>
#include <plushseg/internal/property_maps.h>
#include <plushseg/types.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstddef>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace plushseg {

/// Which face labels of the file become hard seams (their boundaries are sewn between
/// different materials).
enum class Face_label_source {
  none,          ///< ignore labels
  obj_material,  ///< OBJ `usemtl` names
  obj_group,     ///< OBJ `g` names
  ply_property   ///< an integer per-face PLY property (name in Read_options::ply_label_property)
};

struct Read_options {
  Face_label_source labels = Face_label_source::obj_material;
  /// Name of the per-face integer property read from PLY files when `labels` is
  /// `ply_property` (or `obj_material`, the default, which reads this property for PLY input).
  std::string ply_label_property = "label";
};

/// The extension of `path`, lower case, without the dot ("off" for "Bear.OFF").
inline std::string file_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// A mesh as read from a file, before any repair. Indices are the file's own (0-based).
struct Polygon_soup {
  std::vector<Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  /// One label per polygon, or empty when the file has none. -1 means "no label".
  std::vector<int> face_labels;
  /// The name of each label value (label i is label_names[i]).
  std::vector<std::string> label_names;
};

/// Reads OFF (also COFF, NOFF), OBJ, PLY (ASCII or binary) or STL (ASCII or binary), chosen by
/// the extension (case-insensitive): ASCII OFF and PLY by plushseg's own readers (CGAL 5.5's
/// misbehave on malformed files), binary OFF, OBJ and STL by CGAL's.
/// \throw Input_error with a one-line message "PATH: problem" when the file cannot be opened,
///        is empty, has an unknown extension, cannot be parsed, has no vertices or no faces,
///        has a non-finite coordinate, or has a face index out of range.
PLUSHSEG_DECL Polygon_soup read_polygon_soup_file(const std::string& path,
                                                 const Read_options& options = {});

/// What the preparation did to the input.
struct Preparation_report {
  std::size_t input_vertices = 0;
  std::size_t input_faces = 0;
  std::size_t polygons_triangulated = 0;      ///< input faces with more than three corners
  std::size_t triangles_from_polygons = 0;    ///< triangles they became
  std::size_t duplicate_vertices_merged = 0;  ///< vertices at exactly the same position
  std::size_t degenerate_faces_removed = 0;   ///< repeated corners, or zero area
  std::size_t duplicate_faces_removed = 0;    ///< faces with the same corners as an earlier one
  std::size_t isolated_vertices_removed = 0;  ///< vertices used by no face
  std::size_t non_manifold_vertices_split = 0;  ///< vertex copies made to split non-manifold vertices and edges
  std::size_t faces_reoriented = 0;           ///< faces reversed to make orientation consistent
  // The working mesh:
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t edges = 0;
  std::size_t border_edges = 0;
  std::size_t components = 0;
  long euler_characteristic = 0;
  bool closed = false;
};

/// The working copy's placement, a similarity: working = scale · R (input − center), with R's
/// rows the mesh's principal axes (largest spread first, signs fixed by the third moment).
/// The working mesh's bounding-box centre is the origin and its diagonal is 1; its
/// coordinates are rounded to multiples of 2^-32, so that an input that was only rotated,
/// moved or scaled gives a bit-identical working mesh (to the odd rounding tie).
struct Normalization {
  Point_3 center = CGAL::ORIGIN;
  std::array<Vector_3, 3> axes = {Vector_3(1, 0, 0), Vector_3(0, 1, 0), Vector_3(0, 0, 1)};
  double scale = 1.0;

  Point_3 to_working(const Point_3& p) const {
    const Vector_3 d = p - center;
    return Point_3(scale * (d * axes[0]), scale * (d * axes[1]), scale * (d * axes[2]));
  }
  Point_3 to_input(const Point_3& q) const {
    return center + (q.x() * axes[0] + q.y() * axes[1] + q.z() * axes[2]) / scale;
  }
};

/// The working mesh and its maps back to the input. The mesh carries these property maps:
///   "v:input_index" (std::size_t)  the input vertex a vertex came from (a split non-manifold
///                                  vertex gives several vertices with the same index);
///   "v:input_point" (Point_3)      its input position, bit for bit;
///   "f:input_index" (std::size_t)  the input face (polygon) a triangle came from;
///   "f:input_label" (int)          the face's label (-1: none); only when the input had labels.
struct Prepared_mesh {
  Surface_mesh mesh;
  Normalization normalization;
  Preparation_report report;
  std::vector<std::string> label_names;  ///< empty when the input has no labels
  std::vector<Point_3> input_points;     ///< every input vertex, as read
};

struct Preparation_options {
  /// Normalise the working copy (Normalization). Turn off only when the caller's mesh is
  /// already at a known scale and pose and the signals should use it as it is.
  bool normalize = true;
};

/// Repairs a polygon soup into a closed or open, oriented, manifold triangle mesh.
/// \throw Input_error when nothing usable is left (no faces after removing degenerate ones) or
///        the soup cannot be turned into a manifold mesh.
PLUSHSEG_DECL Prepared_mesh prepare_mesh(const Polygon_soup& soup,
                                         const Preparation_options& options = {});

/// read_polygon_soup_file followed by prepare_mesh; errors name the file.
/// \throw Input_error
PLUSHSEG_DECL Prepared_mesh load_mesh(const std::string& path, const Read_options& read = {},
                                      const Preparation_options& prepare = {});

/// The maps documented on Prepared_mesh. \throw Invalid_argument when the mesh lacks them.
inline Surface_mesh::Property_map<Vertex_index, std::size_t> input_vertex_index_map(
    const Surface_mesh& mesh) {
  return internal::required_property_map<Vertex_index, std::size_t>(mesh, "v:input_index");
}
inline Surface_mesh::Property_map<Vertex_index, Point_3> input_point_map(const Surface_mesh& mesh) {
  return internal::required_property_map<Vertex_index, Point_3>(mesh, "v:input_point");
}
inline Surface_mesh::Property_map<Face_index, std::size_t> input_face_index_map(
    const Surface_mesh& mesh) {
  return internal::required_property_map<Face_index, std::size_t>(mesh, "f:input_index");
}

}  // namespace plushseg

#ifndef PLUSHSEG_SEPARATE_COMPILATION
#include <plushseg/internal/mesh_preparation_impl.h>
#endif
