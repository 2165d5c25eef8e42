#!/usr/bin/env bash
# Installs the Debian packages emdem needs to build, test and plot, when they are missing.
# Usage: scripts/bootstrap.sh [extra-package ...]
set -euo pipefail
pkgs=(g++ cmake make pkg-config libgtest-dev libfmt-dev libcli11-dev libtomlplusplus-dev
      libeigen3-dev voro++-dev zlib1g-dev python3-matplotlib python3-numpy python3-pytest
      pybind11-dev python3-dev liblammps-dev lammps libhypre-dev python3-scipy "$@")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
