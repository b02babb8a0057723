# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.20)
project(plushseg VERSION 0.1.0
        DESCRIPTION "Seam-oriented segmentation of toy meshes into plush sewing patterns"
        LANGUAGES CXX)

include(GNUInstallDirs)
# Before CGAL's package, which would otherwise default BUILD_TESTING to OFF.
include(CTest)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# CGAL warns when the build type is not Release; we set it above, so keep its checks quiet.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

option(PLUSHSEG_BUILD_TOOL "Build the plushseg command-line tool" ON)
option(PLUSHSEG_BUILD_TESTS "Build the tests" ON)
option(PLUSHSEG_BUILD_EXAMPLES "Build the examples" ON)
option(PLUSHSEG_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The package test builds a consumer project of its own with the default compiler and flags:
# nothing a sanitizer build would check, so the debug preset leaves it out.
option(PLUSHSEG_TEST_PACKAGE "Test that the installed package works for a project of its own" ON)
option(PLUSHSEG_USE_TBB "Run independent work in parallel with TBB when it is found" ON)
option(PLUSHSEG_BUILD_FUZZERS "Build the libFuzzer targets (Clang only; the debug preset)" OFF)
set(PLUSHSEG_FUZZ_SECONDS 60 CACHE STRING "How long CTest runs each fuzz target")
option(PLUSHSEG_BUILD_FUZZ_REPLAYS "Without PLUSHSEG_BUILD_FUZZERS: the fuzz targets as replay programs that run the seed corpus and the regressions" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(CGAL_Eigen3_support)
find_package(Boost 1.74 REQUIRED)
set(PLUSHSEG_WITH_TBB OFF)
if(PLUSHSEG_USE_TBB)
  find_package(TBB QUIET)
  if(TBB_FOUND)
    include(CGAL_TBB_support)
    set(PLUSHSEG_WITH_TBB ON)
  endif()
endif()
message(STATUS "plushseg: TBB parallelism ${PLUSHSEG_WITH_TBB}")
# For the tool and the file writers (not needed by the header-only library).
find_package(nlohmann_json 3.10 REQUIRED)
# The sewing sheet and pictures: cairo draws them, Clipper offsets the seam allowance.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo>=1.16)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)  # Debian's .pc has no version
if(PLUSHSEG_BUILD_TOOL)
  find_package(CLI11 2.1 REQUIRED)
endif()

# The header-only library: what find_package(plushseg) gives.
add_library(plushseg INTERFACE)
add_library(plushseg::plushseg ALIAS plushseg)
target_include_directories(plushseg INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(plushseg INTERFACE cxx_std_17)
target_link_libraries(plushseg INTERFACE CGAL::CGAL CGAL::Eigen3_support Boost::headers)
if(PLUSHSEG_WITH_TBB)
  target_link_libraries(plushseg INTERFACE CGAL::TBB_support)
endif()

if(PLUSHSEG_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLUSHSEG_BUILD_FUZZERS needs Clang (libFuzzer); this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
endif()

# The costly CGAL instantiations, compiled once for the project's own targets.
add_subdirectory(src)

if(BUILD_TESTING AND PLUSHSEG_BUILD_TESTS)
  add_subdirectory(test)
  if(PLUSHSEG_BUILD_FUZZERS OR PLUSHSEG_BUILD_FUZZ_REPLAYS)
    add_subdirectory(fuzz)
  endif()
endif()
if(PLUSHSEG_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PLUSHSEG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(cmake/install.cmake)
