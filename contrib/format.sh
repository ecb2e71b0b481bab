#!/usr/bin/env bash
# Formats GrainFrac's C++ sources with the project's .clang-format, or with
# --check reports the files that are not formatted (and fails).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
clang_format="${CLANG_FORMAT:-clang-format}"
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.h' '*.cc' 2>/dev/null || find include source applications benchmarks tests contrib \( -name '*.h' -o -name '*.cc' \))
if [ "${1:-}" = "--check" ]; then
  unformatted=()
  for file in "${files[@]}"; do
    "$clang_format" --dry-run -Werror "$file" >/dev/null 2>&1 || unformatted+=("$file")
  done
  if [ ${#unformatted[@]} -gt 0 ]; then
    echo "Not formatted (run contrib/format.sh): ${unformatted[*]}"
    exit 1
  fi
  echo "All ${#files[@]} C++ files are formatted."
else
  "$clang_format" -i "${files[@]}"
fi
