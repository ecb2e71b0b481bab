#!/usr/bin/env bash
# Quick start 2: install, build, and run the test suite (ctest).
set -euo pipefail
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$source_dir/contrib/build.sh"
build_dir="${GRAINFRAC_BUILD_DIR:-$source_dir/build}"
cd "$build_dir"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
