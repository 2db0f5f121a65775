#!/bin/sh
# check-style.sh SOURCE_DIR [FILE ...]
#
# The project's C style, enforced (README, "Style"):
#  1. every C source and header is as clang-format leaves it (.clang-format
#     at the top of SOURCE_DIR; Debian's clang-format), checked with
#     `clang-format --dry-run -Werror`;
#  2. no C source or header is over 1000 lines;
#  3. no function is over 120 lines, from the line of its name to its closing
#     brace (universal-ctags gives both).
# Without FILE arguments it checks every *.c and *.h under the project's
# source folders (bench plant can_io dds fixtures tests reports).  Each
# failure names the file (and line, or function) and the rule; the exit
# status is 1 when any rule is broken, 2 when a tool is missing.
set -u
src=$1
shift
max_lines=1000
max_fn=120
for tool in clang-format ctags; do
  command -v "$tool" >/dev/null 2>&1 || {
    echo "check-style: $tool not found (Debian packages clang-format and universal-ctags; .ci/setup installs them)" >&2
    exit 2
  }
done
ctags --version 2>/dev/null | grep -q 'Universal Ctags' || {
  echo "check-style: ctags is not Universal Ctags (Debian package universal-ctags)" >&2
  exit 2
}
[ -f "$src/.clang-format" ] || { echo "check-style: $src/.clang-format: missing" >&2; exit 2; }

list=$(mktemp) || exit 2
trap 'rm -f "$list"' EXIT INT TERM
if [ $# -gt 0 ]; then
  for f in "$@"; do printf '%s\n' "$f"; done >"$list"
else
  for d in bench plant can_io dds fixtures tests reports; do
    [ -d "$src/$d" ] && find "$src/$d" -type f \( -name '*.c' -o -name '*.h' \)
  done | LC_ALL=C sort >"$list"
fi
[ -s "$list" ] || { echo "check-style: no C files under $src" >&2; exit 2; }

fail=0
# 1. format: clang-format finds .clang-format from each file's folder upward;
# one run over every file, then each file it complains of, by name.
fmt=$(tr '\n' '\0' <"$list" | xargs -0 clang-format --dry-run -Werror --style=file 2>&1)
if [ -n "$fmt" ]; then
  printf '%s\n' "$fmt" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u | while IFS= read -r f; do
    printf '%s\n' "$fmt" | grep -F "$f:" | grep -m 3 'error:' | sed 's/^/check-style: format: /' >&2
    echo "check-style: $f: not as clang-format leaves it (run: clang-format -i $f)" >&2
  done
  printf '%s\n' "$fmt" | grep -q 'error: code should be clang-formatted' ||
    printf '%s\n' "$fmt" | head -3 | sed 's/^/check-style: clang-format: /' >&2
  fail=1
fi
# 2. file length
while IFS= read -r f; do
  n=$(wc -l <"$f")
  [ "$n" -le $max_lines ] || {
    echo "check-style: $f: $n lines, over the $max_lines-line limit" >&2
    fail=1
  }
done <"$list"
# 3. function length
long=$(tr '\n' '\0' <"$list" | xargs -0 ctags --languages=C --kinds-C=f --fields=+ne -o - 2>/dev/null |
  awk -F '\t' -v max=$max_fn '
    { ln = ""; en = ""
      for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) ln = substr($i, 6); if ($i ~ /^end:/) en = substr($i, 5) }
      if (ln != "" && en != "" && en - ln + 1 > max)
        printf "check-style: %s:%s: function %s is %d lines, over the %d-line limit\n", $2, ln, $1, en - ln + 1, max }')
if [ -n "$long" ]; then
  printf '%s\n' "$long" >&2
  fail=1
fi
[ $fail -eq 0 ] && echo "check-style: $(wc -l <"$list") files: formatted, none over $max_lines lines, no function over $max_fn"
exit $fail
