// plushseg — seam-oriented segmentation of toy meshes into plush sewing patterns.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The default geometric types. Every stage is a template over the mesh type; these are the
// types the command-line tool, the examples and the precompiled instances use.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace plushseg {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Vector_3 = Kernel::Vector_3;
using Point_2 = Kernel::Point_2;
using Vector_2 = Kernel::Vector_2;
using Surface_mesh = CGAL::Surface_mesh<Point_3>;

using Vertex_index = Surface_mesh::Vertex_index;
using Halfedge_index = Surface_mesh::Halfedge_index;
using Edge_index = Surface_mesh::Edge_index;
using Face_index = Surface_mesh::Face_index;

}  // namespace plushseg
