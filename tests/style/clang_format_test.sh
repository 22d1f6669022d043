#!/usr/bin/env bash
# The C++ sources are laid out as .clang-format says (docs/style.md practice 16): clang-format 14
# (Debian 12's clang-format-14, installed by scripts/setup.sh) would change nothing. Formatting
# differs between clang-format versions, so the test asks for that one.
set -euo pipefail
source "$(dirname "$0")/../pipelines/lib.sh" "$@"
cf=$(command -v clang-format-14 || true)
[[ -n $cf ]] || fail "clang-format-14 not found: run scripts/setup.sh (Debian package clang-format-14)"
cd "$SRC"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h')
else
  mapfile -t files < <(find average bench common compare mrsim simulate tests -name '*.cpp' -o -name '*.h' | sort)
fi
((${#files[@]} > 100)) || fail "found only ${#files[@]} C++ files under $SRC"
if ! "$cf" --dry-run --Werror "${files[@]}" 2>"$WORK/format.log"; then
  head -40 "$WORK/format.log" >&2
  fail "$(grep -o '^[^:]*' "$WORK/format.log" | sort -u | wc -l) file(s) not laid out by .clang-format (above); fix with: clang-format-14 -i FILE"
fi
echo "PASS style_clang_format (${#files[@]} files)"
