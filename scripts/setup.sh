#!/usr/bin/env bash
# Sets up brickvox on Debian 12: installs the packages (scripts/install-deps.sh), configures and
# builds into ./build (incremental on a second run). Then run ./build/tools/brickvox or ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
cmake --build build -j"$(nproc)"
