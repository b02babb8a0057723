# SPDX-License-Identifier: GPL-3.0-or-later
#
# Fuzz targets. With PLUSHSEG_BUILD_FUZZERS (Clang, the `debug` preset) they are libFuzzer
# programs and CTest fuzzes each for PLUSHSEG_FUZZ_SECONDS from the seed corpus; with any
# compiler they are also built as replay programs, and CTest runs the seed corpus and every
# crash found so far (regressions/) through them.

set(PLUSHSEG_FUZZ_READERS off obj ply stl)
set(PLUSHSEG_FUZZ_TARGETS ${PLUSHSEG_FUZZ_READERS} pipeline)

function(plushseg_fuzz_executable name target kind)
  if(target STREQUAL "pipeline")
    add_executable(${name} pipeline_fuzzer.cpp ${ARGN})
    target_link_libraries(${name} PRIVATE plushseg_io)
  else()
    add_executable(${name} mesh_reader_fuzzer.cpp ${ARGN})
    target_link_libraries(${name} PRIVATE plushseg_instances)
    target_compile_definitions(${name} PRIVATE PLUSHSEG_FUZZ_EXTENSION="${target}")
  endif()
  if(kind STREQUAL "libfuzzer")
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

foreach(target IN LISTS PLUSHSEG_FUZZ_TARGETS)
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  if(PLUSHSEG_BUILD_FUZZERS)
    set(program ${target}_fuzzer)
    plushseg_fuzz_executable(${program} ${target} libfuzzer)
    # Every input once (the regressions first), then a bounded run from the seeds; what it
    # finds is written under the build tree, never into the sources.
    add_test(NAME fuzz.${target}.replay COMMAND ${program} -runs=0 ${regressions} ${seeds})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${target})
    file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    if(target STREQUAL "pipeline")
      set(max_len 512)
    else()
      set(max_len 4096)
    endif()
    # A bounded run from the seeds; it stops and fails at the first finding, which is written
    # (with its stack) under the build tree, never into the sources.
    add_test(NAME fuzz.${target}
             COMMAND ${program} -max_total_time=${PLUSHSEG_FUZZ_SECONDS} -max_len=${max_len}
                     -timeout=60 -rss_limit_mb=3072
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}-
                     ${work} ${regressions} ${seeds})
    set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 900)
  else()
    set(program ${target}_fuzz_replay)
    plushseg_fuzz_executable(${program} ${target} replay replay_main.cpp)
    add_test(NAME fuzz.${target}.replay COMMAND ${program} ${regressions} ${seeds})
  endif()
  set_tests_properties(fuzz.${target}.replay PROPERTIES TIMEOUT 600)
endforeach()
