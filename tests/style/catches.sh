#!/bin/sh
# catches.sh SOURCE_DIR WORK
# check-style.sh must fail, naming the file and the rule, on a file that
# clang-format would change, a file of 1001 lines and a function of 121
# lines; and pass on a clean file, a file of 1000 lines and a function of
# 120 lines.
set -u
src=$1 w=$2
chk="$src/tests/style/check-style.sh"
rm -rf "$w" && mkdir -p "$w/t/bench" || exit 1
cp "$src/.clang-format" "$w/t/.clang-format" || exit 1
st=0
fn() { # NAME BODY_LINES: a function of BODY_LINES + 2 lines, formatted
  printf 'int %s(int x) {\n' "$1"
  i=0
  while [ $i -lt "$2" ]; do printf '  x += %d;\n' $i; i=$((i + 1)); done
  printf '  return x;\n}\n'
}
# clean: a function of exactly 120 lines (name line to closing brace) in a
# file of exactly 1000 lines
{ fn ok 117; i=120; while [ $i -lt 999 ]; do printf '/* %d */\n' $i; i=$((i + 1)); done; printf 'int ok_end;\n'; } >"$w/t/bench/ok.c"
[ "$(wc -l <"$w/t/bench/ok.c")" -eq 1000 ] || { echo "catches: ok.c is not 1000 lines"; exit 1; }
sh "$chk" "$w/t" >"$w/ok.out" 2>&1 || { echo "catches: a clean tree failed:"; cat "$w/ok.out"; st=1; }

printf 'int  bad_fmt( int x ){return x;}\n' >"$w/t/bench/fmt.c"
{ cat "$w/t/bench/ok.c"; printf 'int one_more;\n'; } >"$w/t/bench/long.c"
sed -i 's/\bok\b/ok2/; s/\bok_end\b/ok2_end/' "$w/t/bench/long.c"
fn big 118 >"$w/t/bench/big.c"
sh "$chk" "$w/t" >"$w/bad.out" 2>&1 && { echo "catches: a bad tree passed"; st=1; }
for m in "fmt.c: not as clang-format leaves it" "long.c: 1001 lines, over the 1000-line limit" \
  "big.c:1: function big is 121 lines, over the 120-line limit"; do
  grep -qF "$m" "$w/bad.out" || { echo "catches: not named: $m"; cat "$w/bad.out"; st=1; }
done
for ok in "bench/ok.c:" "function ok "; do
  grep -qF "$ok" "$w/bad.out" && { echo "catches: the clean file was blamed ($ok):"; cat "$w/bad.out"; st=1; }
done
[ $st -eq 0 ] && echo "catches: check-style.sh fails on an unformatted file, a 1001-line file and a 121-line function, and passes 1000 lines and 120"
exit $st
