// SPDX-License-Identifier: GPL-3.0-or-later
//
// Mirror symmetry (DESIGN.md: on a symmetric toy, pieces that are mirror images of each
// other, drawn once and cut twice): the plane a toy's surface mirrors onto itself
// across, how well it does, and how far a segmentation of it mirrors onto itself.
//
// A toy's triangulation is never symmetric even where its shape is, so nothing here pairs
// vertices: a vertex's mirror image is matched with the nearest point of the surface (an AABB
// tree), and the plane is refined by reflective ICP from a few starting planes, each time the
// perpendicular bisector of the matched pairs.
#pragma once

#include <plushseg/config.h>
#include <plushseg/errors.h>
#include <plushseg/types.h>

#include <cstddef>
#include <limits>
#include <vector>

namespace plushseg {

/// The plane normal · p = offset, `normal` of unit length.
struct Mirror_plane {
  Vector_3 normal = Vector_3(1, 0, 0);
  double offset = 0;

  double signed_distance(const Point_3& p) const {
    return normal.x() * p.x() + normal.y() * p.y() + normal.z() * p.z() - offset;
  }
  Point_3 reflect(const Point_3& p) const { return p - 2 * signed_distance(p) * normal; }
};

struct Mirror_symmetry_options {
  /// The shape counts as mirror-symmetric when the residual (Mirror_symmetry::residual) is at
  /// most this share of its bounding-box diagonal. 0.02, the line `eval_symmetry.py` draws:
  /// the data meshes that are symmetric measure 0–0.014 there, elephant 0.040.
  double max_residual = 0.02;
  /// The normals of the planes ICP starts from, each through the area-weighted centroid.
  /// Empty: the surface's three principal axes and the coordinate axes (those more than 5°
  /// from every principal axis); a symmetric shape's mirror normal is always a principal axis,
  /// the coordinate axes help where two principal moments are equal.
  std::vector<Vector_3> start_normals;
  /// ICP rounds per start; each stops early once the plane moves less than `tolerance`
  /// (normal, and offset over the diagonal).
  std::size_t iterations = 30;
  double tolerance = 1e-6;
  /// Share of the matches, the closest ones, each round refits to: the parts of a nearly
  /// symmetric toy that are not (a raised paw, a turned head) should not tilt the plane.
  double trim_share = 0.9;
  /// Vertices (every k-th, so that the result depends on nothing else) that take part: at
  /// most `screen_samples` in ICP from every start, to tell the candidates apart, then
  /// `icp_samples` in refining the best, and `residual_samples` in its residual.
  std::size_t screen_samples = 400;
  std::size_t icp_samples = 2000;
  std::size_t residual_samples = 10000;
  /// Of the candidates within this share of max_residual of the best (all symmetric), the
  /// one whose plane cuts the surface along the shortest curve wins: its centre seam is the
  /// shortest. A shape with several planes of symmetry has one the toy is drawn about: a ring,
  /// about a plane through its axis (two small circles), not the ring's own plane (two large
  /// ones: torus 16 pieces instead of 10); a toy with one plane is unaffected. Negative: the
  /// smallest residual wins.
  double tie_residual_share = 0.25;
};

/// One start of find_mirror_symmetry() and where ICP took it (on the screening samples).
struct Mirror_candidate {
  Vector_3 start_normal;
  Mirror_plane plane;
  /// As Mirror_symmetry::residual, on the screening samples.
  double residual = std::numeric_limits<double>::infinity();
  std::size_t iterations = 0;
  /// Length of the curve where the plane cuts the surface, over the bounding-box diagonal.
  double cut_length = 0;
};

struct Mirror_symmetry {
  /// The candidate with the smallest residual, or of those as symmetric, the shortest cut
  /// (Mirror_symmetry_options::tie_residual_share).
  Mirror_plane plane;
  /// Area-weighted RMS distance from a vertex's mirror image to the surface, over the
  /// bounding-box diagonal: 0 for an exactly symmetric shape, whatever its triangulation.
  double residual = std::numeric_limits<double>::infinity();
  bool symmetric = false;  ///< residual ≤ Mirror_symmetry_options::max_residual
  std::vector<Mirror_candidate> candidates;  ///< in the order tried
};

/// The plane `mesh` mirrors onto itself across best (see the file comment).
/// \pre `mesh` is a triangle mesh with faces of positive total area.
/// \throw Invalid_argument when it has no faces or no area, or the options are out of range
///        (a zero start normal, trim_share outside (0, 1], no samples).
/// \throw Topology_error when it is not a triangle mesh.
PLUSHSEG_DECL Mirror_symmetry find_mirror_symmetry(const Surface_mesh& mesh,
                                                   const Mirror_symmetry_options& options = {});

/// For every face (by index), the face that holds the point of the surface nearest to the
/// mirror image of its centroid.
/// \throw Invalid_argument when the mesh has no faces. \throw Topology_error (not triangles).
PLUSHSEG_DECL std::vector<Face_index> mirror_faces(const Surface_mesh& mesh, const Mirror_plane& plane);

/// How far a segmentation mirrors onto itself. A piece's partner is the piece that receives
/// most of its mirrored area (ties: the lower index); a partnership counts when it is mutual.
struct Layout_symmetry {
  /// Share of the surface whose mirror image lies in the partner of its own piece: about 1
  /// for a layout made symmetric, less by the faces along the seams.
  double mirrored_area_fraction = 0;
  std::size_t mirror_pairs = 0;     ///< mutual partners p ≠ q: one piece drawn, cut twice
  std::size_t self_mirrored = 0;    ///< pieces that are their own partner (straddle the plane)
  std::size_t pieces_to_draw = 0;   ///< pieces − mirror_pairs
  std::vector<std::size_t> partner; ///< per piece
};

/// `face_piece`: the piece of every face (by face index), `mirror`: mirror_faces() of the
/// same mesh, `pieces`: how many pieces there are (every label below it).
/// \throw Invalid_argument when the sizes do not match the mesh or a label is ≥ `pieces`.
PLUSHSEG_DECL Layout_symmetry measure_layout_symmetry(const Surface_mesh& mesh,
                                                      const std::vector<Face_index>& mirror,
                                                      const std::vector<std::size_t>& face_piece,
                                                      std::size_t pieces);

}  // namespace plushseg

#ifndef PLUSHSEG_SEPARATE_COMPILATION
#include <plushseg/internal/mirror_symmetry_impl.h>
#endif
