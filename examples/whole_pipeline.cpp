// SPDX-License-Identifier: GPL-3.0-or-later
//
// The whole pipeline in a dozen lines: from a mesh file to pieces that can be cut from fabric.
// Usage: whole_pipeline MESH
#include <plushseg/pipeline.h>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  plushseg::Prepared_mesh mesh = plushseg::load_mesh(argv[1]);
  plushseg::Structural_seams seams = plushseg::generate_structural_seams(mesh);
  const plushseg::Developable_patch_options test;  // ARAP, h = 0.05, absolute area change
  plushseg::Local_seam_result local = plushseg::generate_developable_patches(mesh, seams, test);
  std::vector<plushseg::Flattened_patch> pieces =
      plushseg::remove_unneeded_seams(mesh, seams, std::move(local), test).pieces;
  plushseg::straighten_piece_seams(mesh, seams, pieces, test);
  plushseg::split_branching_pieces(mesh, seams, pieces, test);  // cut at their necks
  plushseg::absorb_scraps(mesh, seams, pieces, test);           // no scrap left for the curves
  plushseg::smooth_piece_seams(mesh, seams, pieces, test);      // seams as smooth curves
  const plushseg::Final_flattening_result sewn = plushseg::finalize_flattening(mesh, seams, pieces, test);
  double worst = 0;
  for (const auto& piece : pieces) worst = std::max(worst, piece.delta);
  std::cout << pieces.size() << " pieces, worst area change " << worst << ", seam sides differ by at most "
            << 100 * sewn.worst_mismatch_after << " %\n";
}
