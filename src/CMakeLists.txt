# SPDX-License-Identifier: GPL-3.0-or-later

# CGAL-heavy stages compiled once; every project target links this instead of instantiating
# them again (see include/plushseg/config.h).
add_library(plushseg_instances STATIC
  instances/mesh_preparation.cpp
  instances/skeleton.cpp
  instances/sdf_seams.cpp
  instances/simplification.cpp
  instances/mirror_symmetry.cpp
  instances/pipeline.cpp)
target_link_libraries(plushseg_instances PUBLIC plushseg::plushseg)
target_compile_definitions(plushseg_instances PUBLIC PLUSHSEG_SEPARATE_COMPILATION)
if(PLUSHSEG_BUILD_FUZZERS)
  # Coverage feedback for the fuzzers from the stages compiled here (the readers and the
  # repair); the header-only stages are instrumented in the fuzz targets themselves. Not
  # everywhere: the instrumentation would slow every test of the sanitizer build.
  target_compile_options(plushseg_instances PRIVATE -fsanitize=fuzzer-no-link)
endif()

# File writers shared by the tool, the examples and the tests.
add_library(plushseg_io STATIC
  io/output_directory.cpp
  io/seam_polylines.cpp
  io/segmentation_ply.cpp
  io/input_order.cpp
  io/patterns_obj.cpp
  io/pattern_sheet.cpp
  io/sheet_drawing.cpp
  io/sheet_labels.cpp
  io/model_pictures.cpp)
target_include_directories(plushseg_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(plushseg_io PUBLIC plushseg_instances nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::CAIRO PkgConfig::POLYCLIPPING)
# Seven of the eight writers parse these headers (CGAL's mesh and Eigen); parse them once.
target_precompile_headers(plushseg_io PRIVATE <plushseg/mesh_preparation.h> <plushseg/local_seams.h>)
if(PLUSHSEG_BUILD_FUZZERS)
  target_compile_options(plushseg_io PRIVATE -fsanitize=fuzzer-no-link)  # the sheet, for pipeline_fuzzer
endif()

if(PLUSHSEG_BUILD_TOOL)
  add_executable(plushseg_tool tool/main.cpp tool/report.cpp tool/progress_bar.cpp
               tool/length_option.cpp)
  set_target_properties(plushseg_tool PROPERTIES OUTPUT_NAME plushseg)
  target_link_libraries(plushseg_tool PRIVATE plushseg_io CLI11::CLI11)
  install(TARGETS plushseg_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
