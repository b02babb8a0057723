#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
#
# On a fresh Debian 12 machine: installs what is missing, builds the tool (Release) and runs
# it on the bundled stuffed toy, 30 cm tall, into out/stuffedtoy/ (patterns.pdf is the sheet to
# print; preview.png shows the result at a glance).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install_dependencies.sh
cmake --preset release > /dev/null
cmake --build --preset release --target plushseg_tool
mkdir -p out
build/release/src/plushseg data/stuffedtoy.obj -o out/stuffedtoy --size 30cm "$@"
echo "Wrote:"
ls -l out/stuffedtoy
