#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (PCL's style), as
# CI does; with --fix, formats them in place. Needs Debian's clang-format (scripts/install_dependencies.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.h' '*.hpp' '*.cpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
else
  clang-format --dry-run --Werror "${files[@]}"
  echo "format: ${#files[@]} files as .clang-format says"
fi
