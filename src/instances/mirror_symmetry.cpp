// SPDX-License-Identifier: GPL-3.0-or-later
// The mirror plane and the layout's symmetry (mirror_symmetry.h), compiled once
// (PLUSHSEG_SEPARATE_COMPILATION): the AABB tree is costly to parse.
#include <plushseg/internal/mirror_symmetry_impl.h>
