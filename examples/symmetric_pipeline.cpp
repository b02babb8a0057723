// SPDX-License-Identifier: GPL-3.0-or-later
//
// A mirror-symmetric toy cut the way the tool cuts it by default and a pattern maker draws it:
// the mirror plane found, the method run with the plane as the centre seam, one half's pieces
// kept and mirrored onto the other, and each piece joined to its image across the plane where
// the union passes the test (one piece cut on the fold instead of two).
// Usage: symmetric_pipeline MESH
#include <plushseg/pipeline.h>

#include <algorithm>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  using namespace plushseg;
  Prepared_mesh mesh = load_mesh(argv[1]);
  const Mirror_symmetry symmetry = find_mirror_symmetry(mesh.mesh);
  if (!symmetry.symmetric) {  // the tool then runs the method on the toy as it is
    std::cout << "not mirror-symmetric: residual " << symmetry.residual << "\n";
    return 0;
  }
  // One half and its mirror image, glued along the plane; the halves carry different face
  // labels, so the structural seams make the plane a hard seam (Structural_seam_options::
  // label_seams) and no piece crosses it.
  mesh = make_mirror_symmetric(mesh, symmetry.plane);
  Structural_seams seams = generate_structural_seams(mesh);
  const Developable_patch_options test;
  std::vector<Flattened_patch> pieces =
      remove_unneeded_seams(mesh, seams, generate_developable_patches(mesh, seams, test), test).pieces;
  straighten_piece_seams(mesh, seams, pieces, test);
  split_branching_pieces(mesh, seams, pieces, test);
  absorb_scraps(mesh, seams, pieces, test);
  smooth_piece_seams(mesh, seams, pieces, test);
  finalize_flattening(mesh, seams, pieces, test);
  // The half cut into fewer pieces becomes the layout of both; then the pairs that meet on the
  // plane are joined where their union passes.
  mirror_kept_half(mesh, symmetry.plane, pieces);
  const Mirror_pair_merge_result joined = merge_mirror_pairs(mesh, pieces, test);

  std::vector<std::size_t> face_piece(mesh.mesh.number_of_faces(), 0);
  for (std::size_t k = 0; k < pieces.size(); ++k)
    for (Face_index f : pieces[k].faces) face_piece[f] = k;
  const Layout_symmetry layout =
      measure_layout_symmetry(mesh.mesh, mirror_faces(mesh.mesh, symmetry.plane), face_piece, pieces.size());
  double worst = 0;
  for (const Flattened_patch& piece : pieces) worst = std::max(worst, piece.delta);
  std::cout << pieces.size() << " pieces, " << layout.pieces_to_draw << " to draw (" << layout.mirror_pairs
            << " mirror pairs, " << joined.merged << " joined across the plane), mirrored area "
            << layout.mirrored_area_fraction << ", worst area change " << worst << "\n";
}
