# SPDX-License-Identifier: GPL-3.0-or-later
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable, one translation unit per stage: CGAL headers are parsed once per file.
add_executable(plushseg_tests
  mesh_preparation_test.cpp
  curvature_test.cpp
  mirror_symmetry_test.cpp
  conformal_factor_test.cpp
  skeleton_test.cpp
  edge_weight_test.cpp
  candidate_seams_test.cpp
  constraint_seams_test.cpp
  patches_and_seam_graph_test.cpp
  developability_test.cpp
  piece_shape_test.cpp
  seam_removal_test.cpp
  simplification_test.cpp
  pattern_sheet_test.cpp
  speculation_test.cpp
  tool_test.cpp)
# libxml2 parses the SVG in the sheet tests.
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
target_link_libraries(plushseg_tests PRIVATE plushseg_io GTest::gtest_main nlohmann_json::nlohmann_json
                      PkgConfig::LIBXML2)
target_compile_definitions(plushseg_tests PRIVATE
  PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PLUSHSEG_TOOL_PATH="$<TARGET_FILE:plushseg_tool>")
add_dependencies(plushseg_tests plushseg_tool)
# Each test file spends about 40 s parsing the CGAL, Eigen and Boost headers before its own code;
# parse them once for all of them.
target_precompile_headers(plushseg_tests PRIVATE test_meshes.h <plushseg/pipeline.h> <gtest/gtest.h>)
gtest_discover_tests(plushseg_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

if(PLUSHSEG_TEST_PACKAGE)
  # The installed package works for a project of its own (header-only use).
  add_test(NAME package.consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                   -DMESH=${PROJECT_SOURCE_DIR}/data/triceratops.off
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(package.consumer PROPERTIES PASS_REGULAR_EXPRESSION "consumer: [1-9][0-9]* extrema"
                       TIMEOUT 900)
endif()
