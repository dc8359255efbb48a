#!/usr/bin/env bash
# Checks that every tracked *.cpp and *.hpp is formatted as the top-level
# .clang-format says. Prints each file clang-format would change and exits 1
# when there is any; changes nothing. To see what it would change in a file:
#   clang-format --dry-run FILE        (or -i FILE to apply it)
#
#   CLANG_FORMAT  the clang-format to run (default: clang-format; Debian 12 has 14)
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format="${CLANG_FORMAT:-clang-format}"

if ! command -v "$clang_format" >/dev/null; then
  echo "check-format: $clang_format not found (scripts/install-deps.sh installs it)" >&2
  exit 2
fi

if ! "$clang_format" --style=file --dump-config >/dev/null; then
  echo "check-format: .clang-format cannot be read by $clang_format" >&2
  exit 2
fi

mapfile -d '' files < <(git ls-files -z -- '*.cpp' '*.hpp')
bad=()
for f in "${files[@]}"; do
  "$clang_format" --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done

if ((${#bad[@]})); then
  printf '%s\n' "${bad[@]}"
  echo "check-format: ${#bad[@]} of ${#files[@]} files are not formatted as .clang-format says" >&2
  exit 1
fi
echo "check-format: all ${#files[@]} files formatted"
