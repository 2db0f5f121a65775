#!/bin/sh
# escape.sh HUGBENCH SRC OUT: a scenario title with terminal control
# sequences and a line break reaches the summary (summary.txt, which `run`
# also prints on the console) escaped: no ESC, CR, C1 control or forged line.
hb=$1 src=$2 out=$3
fail() { echo "escape: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out" || exit 1
# no ESC (0x1b), CR (0x0d) or CSI (U+009B, C2 9B in UTF-8) in a file
clean() {
  if LC_ALL=C grep -q "$(printf '\033')\|$(printf '\r')\|$(printf '\302\233')" "$1"; then
    echo "escape: control characters in $1:" >&2
    LC_ALL=C cat -A "$1" | grep -a 'forged\|\^\[' >&2
    exit 1
  fi
  ! grep -aq '^OK *forged' "$1" || fail "a forged line in $1"
}
"$hb" test --out "$out/t" "$src/tests/data/scenarios/hostile-title.yaml" >"$out/test.txt" 2>&1 ||
  fail "test: exit $?: $(cat "$out/test.txt")"
s=$out/t/hostile-title/summary.txt
clean "$s"
clean "$out/test.txt"
grep -qF 'Hostile\x1b[2J\x1b[H title\x0d\x0aOK       forged-line\u009b31m end' "$s" ||
  fail "the title is not in the summary, escaped: $(grep scenario "$s")"
echo "escape: the title escaped in summary.txt; nothing raw on the console"
