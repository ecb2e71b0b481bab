#!/usr/bin/env bash
# Installs the dependencies (if missing) and builds GrainFrac in build/
# (Release, with ccache). Extra arguments go to cmake, e.g.
#   contrib/build.sh -DGRAINFRAC_CPU_TARGET=native -DGRAINFRAC_SIMD_WIDTH=8
set -euo pipefail
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${GRAINFRAC_BUILD_DIR:-$source_dir/build}"

bash "$source_dir/contrib/install_dependencies.sh"
# Paths below the source folder are hashed relative to it, so that ccache
# reuses objects between clones of the repository (CI builds a fresh one).
export CCACHE_BASEDIR="$source_dir"
mkdir -p "$build_dir"
cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "$@" >"$build_dir/cmake.log" 2>&1 ||
  { cat "$build_dir/cmake.log" >&2; echo "build: error: cmake failed (log above)." >&2; exit 1; }
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build_dir" -j "$jobs"
