#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
#
# Installs the Debian packages plushseg needs that are missing. Sourced or run by demo.sh and
# test.sh. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libeigen3-dev libboost-dev libboost-graph-dev libgmp-dev libmpfr-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev libcairo2-dev libpolyclipping-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev libxml2-dev
  clang libclang-rt-14-dev
)
if [[ "${PLUSHSEG_EXTRA_PACKAGES:-}" != "" ]]; then
  read -r -a extra <<< "$PLUSHSEG_EXTRA_PACKAGES"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "Installing: ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
