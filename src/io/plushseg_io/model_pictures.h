// SPDX-License-Identifier: GPL-3.0-or-later
//
// Pictures of the result, drawn with a small z-buffer renderer into cairo images:
// preview.png (the model from front, side and back, each piece in its colour and the seams
// dark, beside the pieces' outlines) and stages.png (the paper's Figure 9 row: input,
// conformal-factor extrema, the initial seams S, after seam removal).
#pragma once

#include <plushseg_io/pattern_sheet.h>

#include <ostream>
#include <string>
#include <vector>

namespace plushseg::io {

/// Views of a model whose up is `up` (input coordinates). The front is +z for a y-up or x-up
/// model and −y for a z-up one (the conventions of most modelling tools).
struct Model_view {
  std::string name;
  Vector_3 towards_camera;
  Vector_3 up;
};
std::vector<Model_view> front_side_back(const Vector_3& up);

/// preview.png. `face_piece` gives each face's final piece (as pieces are numbered in
/// make_pattern_sheet()); seams are the mesh's "e:seam".
void write_preview_png(std::ostream& out, const Prepared_mesh& prepared,
                       const std::vector<std::size_t>& face_piece, const Pattern_sheet& sheet,
                       const Vector_3& up, const std::string& title);

/// stages.png. `initial_seams` is S per edge index; extrema are signed by "v:conformal_factor".
void write_stages_png(std::ostream& out, const Prepared_mesh& prepared,
                      const std::vector<Vertex_index>& extrema, const std::vector<bool>& initial_seams,
                      const std::vector<std::size_t>& face_piece, const Pattern_sheet& sheet,
                      const Vector_3& up, const std::string& title);

}  // namespace plushseg::io
