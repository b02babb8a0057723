// SPDX-License-Identifier: GPL-3.0-or-later
//
// Fuzz target for the whole pipeline on tiny meshes: repair, structural seams, local seams,
// seam removal, straightening, piece splitting, final flattening and the sewing sheet. The
// bytes are decoded into a triangle soup (decode_soup below) so that mutations stay meshes; the
// seed corpus holds closed solids, open sheets and non-manifold soups in that encoding
// (make_pipeline_seeds.py).
//
// The contract under test: a soup is either refused with a plushseg::Input_error, or every
// face ends up in exactly one piece, every piece is laid out without a flipped triangle, and
// the sheet's pieces do not overlap.
#include <plushseg/errors.h>
#include <plushseg/pipeline.h>

#include <plushseg_io/pattern_sheet.h>

#include "fuzz_support.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

// Byte 0: vertex count − 4 (mod 29, so 4 to 32 vertices). Then three bytes per vertex, each a
// coordinate (b − 128) / 16. Then three bytes per triangle, each a corner index (mod the vertex
// count), at most 96 triangles; trailing bytes are ignored.
plushseg::Polygon_soup decode_soup(const std::uint8_t* data, std::size_t size) {
  plushseg::Polygon_soup soup;
  if (size == 0) return soup;
  const std::size_t vertices = 4 + data[0] % 29;
  std::size_t at = 1;
  for (std::size_t v = 0; v < vertices && at + 3 <= size; ++v, at += 3)
    soup.points.emplace_back((data[at] - 128) / 16.0, (data[at + 1] - 128) / 16.0, (data[at + 2] - 128) / 16.0);
  if (soup.points.size() < vertices) return soup;
  for (; at + 3 <= size && soup.polygons.size() < 96; at += 3)
    soup.polygons.push_back({data[at] % vertices, data[at + 1] % vertices, data[at + 2] % vertices});
  return soup;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const plushseg::Polygon_soup soup = decode_soup(data, size);
  if (soup.polygons.empty()) return 0;  // the readers refuse these; nothing to learn here
  plushseg::Prepared_mesh prepared;
  try {
    prepared = plushseg::prepare_mesh(soup);
  } catch (const plushseg::Input_error& e) {
    if (std::getenv("PLUSHSEG_FUZZ_VERBOSE")) std::fprintf(stderr, "refused: %s\n", e.what());
    return 0;
  }
  plushseg::Structural_seam_options structural;
  structural.threads = 1;
  const plushseg::Developable_patch_options test;
  plushseg::Structural_seams seams = plushseg::generate_structural_seams(prepared, structural);
  plushseg::Local_seam_result local = plushseg::generate_developable_patches(prepared, seams, test);
  plushseg::Seam_removal_pipeline_options removal;
  removal.removal.threads = 1;
  std::vector<plushseg::Flattened_patch> pieces =
      plushseg::remove_unneeded_seams(prepared, seams, std::move(local), test, removal).pieces;
  plushseg::straighten_piece_seams(prepared, seams, pieces, test);
  plushseg::split_branching_pieces(prepared, seams, pieces, test);
  plushseg::smooth_piece_seams(prepared, seams, pieces, test, {}, 1);
  plushseg::finalize_flattening(prepared, seams, pieces, test);

  const plushseg::Surface_mesh& mesh = prepared.mesh;
  std::vector<int> owner(mesh.number_of_faces(), 0);
  for (const plushseg::Flattened_patch& piece : pieces)
    for (plushseg::Face_index f : piece.faces) ++owner[f];
  PLUSHSEG_FUZZ_CHECK(std::all_of(owner.begin(), owner.end(), [](int n) { return n == 1; }));
  const auto seam_edges = mesh.property_map<plushseg::Edge_index, bool>("e:seam").first;
  const auto seam_vertices = mesh.property_map<plushseg::Vertex_index, bool>("v:seam").first;
  const plushseg::Pattern_check check = plushseg::check_patterns(mesh, seam_edges, seam_vertices, pieces);
  PLUSHSEG_FUZZ_CHECK(check.flipped_faces == 0);
  PLUSHSEG_FUZZ_CHECK(check.self_overlapping_pieces == 0);

  plushseg::io::Sheet_options sheet_options;
  sheet_options.millimetres_per_input_unit = 300.0;  // coordinates span a few units
  const plushseg::io::Pattern_sheet sheet = plushseg::io::make_pattern_sheet(prepared, pieces, sheet_options);
  PLUSHSEG_FUZZ_CHECK(plushseg::io::pieces_are_disjoint(sheet));
  if (std::getenv("PLUSHSEG_FUZZ_VERBOSE"))
    std::fprintf(stderr, "%zu faces: %zu pieces, worst delta %.3f\n",
                 static_cast<std::size_t>(mesh.number_of_faces()), pieces.size(), check.worst_delta);
  return 0;
}
