#!/usr/bin/env bash
# Installs what rotorftc needs from Debian's packages, skipping what is already there:
#   scripts/setup.sh main   what the main job needs: build the `rotorftc` tool and run it
#                           (compiler, CMake, the libraries, gnuplot for figures, Node.js + npm
#                           for the viewer page compiled into the tool)
#   scripts/setup.sh all    (the default) everything: the above and what the tests, benchmarks,
#                           fuzzers, Python module, browser test and Slurm test need
# docs/dependencies.md says why each package is here.
set -euo pipefail
mode="${1:-all}"
main=(cmake ninja-build g++ fonts-dejavu-core libeigen3-dev libyaml-cpp-dev libcli11-dev
      nlohmann-json3-dev gnuplot-nox)
extra=(clang libclang-rt-dev libgtest-dev libgmock-dev libbenchmark-dev ghostscript cmark slurm-wlm
       munge iproute2 chromium strace python3 python3-dev python3-pybind11 pybind11-dev
       python3-numpy python3-pytest python3-torch)
case "$mode" in
  main) packages=("${main[@]}") ;;
  all)  packages=("${main[@]}" "${extra[@]}") ;;
  *) echo "usage: scripts/setup.sh [main|all]" >&2; exit 2 ;;
esac
# Node.js and npm build the viewer page (web/); a machine may already have a newer Node.js with its own npm.
{ command -v node && command -v npm; } >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup ($mode): installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "setup ($mode): all packages present"
fi
# The viewer's npm packages, from web/package-lock.json, when missing or older than the lockfile.
web="$(dirname "$0")/../web"
[ "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ] || (cd "$web" && npm ci --no-audit --no-fund)
