#!/usr/bin/env bash
# Configures and builds ecgtwin (Release) into build/, with tests and benchmarks (the
# developer build; a plain `cmake` leaves the benchmarks out). Extra arguments go to CMake.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${ECGTWIN_JOBS:-$(nproc)}
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DECGTWIN_BUILD_BENCHMARKS=ON "$@" >/dev/null
cmake --build "$root/build" -j "$jobs"
