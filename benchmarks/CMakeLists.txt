# SPDX-License-Identifier: GPL-3.0-or-later
find_package(benchmark REQUIRED)

add_executable(structural_seams_benchmark structural_seams_benchmark.cpp)
target_link_libraries(structural_seams_benchmark PRIVATE plushseg_instances benchmark::benchmark)
target_compile_definitions(structural_seams_benchmark PRIVATE
  PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(developability_benchmark developability_benchmark.cpp)
target_link_libraries(developability_benchmark PRIVATE plushseg_instances benchmark::benchmark)
target_compile_definitions(developability_benchmark PRIVATE
  PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(stages_benchmark stages_benchmark.cpp)
target_link_libraries(stages_benchmark PRIVATE plushseg_io benchmark::benchmark)
target_compile_definitions(stages_benchmark PRIVATE
  PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(pipeline_benchmark pipeline_benchmark.cpp)
target_link_libraries(pipeline_benchmark PRIVATE plushseg_instances benchmark::benchmark)
target_compile_definitions(pipeline_benchmark PRIVATE
  PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# These three parse the same library headers with the same flags: parse them once.
target_precompile_headers(structural_seams_benchmark PRIVATE <plushseg/pipeline.h> <benchmark/benchmark.h>)
target_precompile_headers(developability_benchmark REUSE_FROM structural_seams_benchmark)
target_precompile_headers(pipeline_benchmark REUSE_FROM structural_seams_benchmark)

if(BUILD_TESTING)
  # A smoke run on the smallest mesh, so that the benchmarks keep working; the figures
  # themselves come from a full run (README, "Benchmarks").
  add_test(NAME benchmark.smoke
           COMMAND structural_seams_benchmark --benchmark_filter=/triceratops
                   --benchmark_min_time=0.01)
  add_test(NAME benchmark.stages_smoke
           COMMAND stages_benchmark --benchmark_filter=/triceratops --benchmark_min_time=0.01)
  add_test(NAME benchmark.developability_smoke
           COMMAND developability_benchmark --benchmark_filter=one_test.*/1000
                   --benchmark_min_time=0.01)
endif()

# The paper's Table 1, rerun (README, "Benchmarks"): median of five runs per bundled model.
# It and the scaling series have no tests and take a few CPU minutes to compile, so they are
# built on request (`cmake --build --preset release --target paper_table scaling_series`),
# which keeps CI's clean build shorter.
find_package(CLI11 2.1 REQUIRED)
add_executable(paper_table EXCLUDE_FROM_ALL paper_table.cpp)
target_link_libraries(paper_table PRIVATE plushseg_instances CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(paper_table PRIVATE PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# The scaling series (README, "Benchmarks"): one model remeshed from 2k to 200k vertices.
add_executable(scaling_series EXCLUDE_FROM_ALL scaling_series.cpp)
target_link_libraries(scaling_series PRIVATE plushseg_instances CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(scaling_series PRIVATE PLUSHSEG_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
