// SPDX-License-Identifier: GPL-3.0-or-later
//
// Fuzz target for one mesh reader (the extension is PLUSHSEG_FUZZ_EXTENSION: off, obj, ply or
// stl) followed by the repair that makes a working mesh of what it read. The contract under
// test: any byte string either gives a valid working mesh or a plushseg::Input_error whose
// message is one line naming the file. Anything else (a crash, a sanitizer report, another
// exception, a hang) is a bug.
#include <plushseg/errors.h>
#include <plushseg/mesh_preparation.h>

#include <CGAL/boost/graph/helpers.h>

#include "fuzz_support.h"

#include <cstddef>
#include <cstdint>
#include <string>

#ifndef PLUSHSEG_FUZZ_EXTENSION
#error "PLUSHSEG_FUZZ_EXTENSION must name the reader (off, obj, ply, stl)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = plushseg::fuzz::scratch_file("input." PLUSHSEG_FUZZ_EXTENSION);
  plushseg::fuzz::write_file(path, data, size);
  plushseg::Read_options read;
  // Exercise the label readers too: OBJ materials by default, PLY's "label" property.
  if (size > 0 && data[0] % 2 == 1) read.labels = plushseg::Face_label_source::obj_group;
  try {
    const plushseg::Prepared_mesh prepared = plushseg::load_mesh(path, read);
    const plushseg::Surface_mesh& mesh = prepared.mesh;
    PLUSHSEG_FUZZ_CHECK(mesh.number_of_faces() > 0);
    PLUSHSEG_FUZZ_CHECK(CGAL::is_valid_polygon_mesh(mesh));
    PLUSHSEG_FUZZ_CHECK(CGAL::is_triangle_mesh(mesh));
    PLUSHSEG_FUZZ_CHECK(prepared.report.faces == mesh.number_of_faces());
    for (plushseg::Vertex_index v : mesh.vertices()) {
      PLUSHSEG_FUZZ_CHECK(!mesh.is_removed(v));
      PLUSHSEG_FUZZ_CHECK(plushseg::fuzz::is_finite(mesh.point(v)));
    }
  } catch (const plushseg::Input_error& e) {
    plushseg::fuzz::check_one_line_naming(e.what(), path);
  }
  return 0;
}
