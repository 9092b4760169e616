#!/usr/bin/env bash
# Installs what rotorftc needs from Debian's packages, skipping what is already there.
set -euo pipefail
packages=(cmake ninja-build g++ clang libclang-rt-dev fonts-dejavu-core libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
          libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox ghostscript cmark slurm-wlm munge iproute2 chromium
          python3 python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest)
# Node.js and npm build the viewer page (web/); a machine may already have a newer Node.js with its own npm.
{ command -v node && command -v npm; } >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "setup: all packages present"
fi
# The viewer's npm packages, from web/package-lock.json, when missing or older than the lockfile.
web="$(dirname "$0")/../web"
[ "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ] || (cd "$web" && npm ci --no-audit --no-fund)
