// SPDX-License-Identifier: GPL-3.0-or-later
// Edge-collapse simplification and nearest-face queries, compiled once
// (PLUSHSEG_SEPARATE_COMPILATION).
#include <plushseg/internal/simplification_impl.h>
