#!/usr/bin/env bash
# Quick start 1: install, build, and run the default case (an elastic wave in a
# bar of bonded grains). ParaView output lands in output/solution.pvd.
set -euo pipefail
source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$source_dir/contrib/build.sh"
build_dir="${GRAINFRAC_BUILD_DIR:-$source_dir/build}"
"$build_dir/grainfrac" "$@"
