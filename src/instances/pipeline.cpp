// SPDX-License-Identifier: GPL-3.0-or-later
// The stages composed with the default policies (pipeline.h), compiled once
// (PLUSHSEG_SEPARATE_COMPILATION): every tester and removal strategy the options can name is
// instantiated here rather than in each program that runs the pipeline.
#include <plushseg/internal/pipeline_impl.h>
