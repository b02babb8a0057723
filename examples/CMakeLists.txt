# SPDX-License-Identifier: GPL-3.0-or-later
# Small programs a C++ user copies from; CTest builds and runs each on a bundled mesh.
function(plushseg_example name pattern)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE plushseg_instances)
  # The examples parse the same library headers with the same flags: parse them once.
  if(NOT name STREQUAL "structural_seams")
    target_precompile_headers(example_${name} REUSE_FROM example_structural_seams)
  else()
    target_precompile_headers(example_${name} PRIVATE <plushseg/pipeline.h>)
  endif()
  if(BUILD_TESTING)
    set(arguments ${ARGN})
    list(TRANSFORM arguments PREPEND ${PROJECT_SOURCE_DIR}/data/)
    add_test(NAME example.${name} COMMAND example_${name} ${arguments})
    set_tests_properties(example.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${pattern}")
  endif()
endfunction()

plushseg_example(structural_seams "[1-9][0-9]* extrema, [0-9]+ bones, [1-9][0-9]* seam edges, [1-9][0-9]* patches"
                 triceratops.off)
plushseg_example(whole_pipeline "[1-9][0-9]* pieces, worst area change 0\\.0[0-4]" fish_low_resolution.obj)
plushseg_example(custom_weight_term "with the underside term" triceratops.off)
plushseg_example(custom_tester "[1-9][0-9]* pieces \\(from [1-9][0-9]*\\)" fish_low_resolution.obj)
plushseg_example(user_seams "pieces; ([1-9][0-9]*) of \\1 user seam edges kept" triceratops.off
                 triceratops_seams.txt)
plushseg_example(symmetric_pipeline
                 "[1-9][0-9]* pieces, [1-9][0-9]* to draw \\([1-9][0-9]* mirror pairs, [0-9]+ joined across the plane\\), mirrored area (1|0\\.9[0-9]*), worst area change 0\\.0[0-4]"
                 fish_low_resolution.obj)
plushseg_example(stage_by_stage "after removal: [1-9][0-9]* pieces" fish_low_resolution.obj)
