#!/usr/bin/env bash
# Installs the system packages (if missing) and builds Prehensile into ./build (Release).
# Extra arguments go to the CMake configure step, e.g. -DPREHENSILE_SANITIZE=ON.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${PREHENSILE_BUILD_DIR:-$root/build}"
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j"$(nproc)"
