#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
#
# On a fresh Debian 12 machine: installs what is missing, builds everything (Release) and runs
# the whole test suite with CTest; then builds it again with Clang, AddressSanitizer and
# UndefinedBehaviorSanitizer (the `debug` preset), runs the whole suite there, and fuzzes each
# reader and the pipeline for PLUSHSEG_FUZZ_SECONDS (default 20) from the seed corpus.
# PLUSHSEG_SKIP_SANITIZERS=1 stops after the Release suite.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install_dependencies.sh
# The sanitizer build below runs the fuzz corpus and regressions through the fuzzers
# themselves; the release build leaves out its replay programs of them then.
replays=OFF
if [[ "${PLUSHSEG_SKIP_SANITIZERS:-0}" == "1" ]]; then replays=ON; fi
cmake --preset release -DPLUSHSEG_BUILD_FUZZ_REPLAYS="$replays" > /dev/null
cmake --build --preset release
ctest --preset release

if [[ "${PLUSHSEG_SKIP_SANITIZERS:-0}" == "1" ]]; then exit 0; fi
cmake --preset debug -DPLUSHSEG_FUZZ_SECONDS="${PLUSHSEG_FUZZ_SECONDS:-20}" > /dev/null
cmake --build --preset debug
ctest --preset debug
