#!/bin/sh
# --set values the bench must refuse before anything runs (exit 3), with
# nothing written: the same field given twice (two spellings), --seed with
# --set seed, text that is not UTF-8 (libyaml's emitter spun on it), an id
# that is a path ("..": the record went to OUT/..); the messages reach the
# terminal escaped.
set -eu
HB=$1 SRC=$2 W=$3
rm -rf "$W" && mkdir -p "$W/out"
S=$SRC/tests/set/short.yaml
refused() { # WHAT ARGS...: exit 3, "nothing was started", nothing in out/
  what=$1; shift
  rc=0
  "$HB" test --no-dds --quiet --out "$W/out/o" "$S" "$@" > "$W/log" 2>&1 || rc=$?
  if [ "$rc" != 3 ]; then echo "$what: exit $rc, want 3"; cat "$W/log"; exit 1; fi
  grep -q 'nothing was started' "$W/log" || { echo "$what: no 'nothing was started'"; cat "$W/log"; exit 1; }
  [ -z "$(ls -A "$W/out")" ] || { echo "$what: wrote $(ls -A "$W/out")"; exit 1; }
  if LC_ALL=C grep -q "$(printf '\033')" "$W/log"; then echo "$what: a raw ESC on the terminal"; exit 1; fi
}
refused "two spellings" --set 'checks[max-depth].band[1]=3' --set 'checks[0].band[1]=4'
grep -q "set the same field ('checks\[0\].band\[1\]')" "$W/log"
refused "a quantity and its value" --set environment.density=1000 --set environment.density.value=999
grep -q "environment.density.value=999 and --set environment.density=1000" "$W/log"
refused "a list and its entry" --set 'checks[0].band=[0, 3]' --set 'checks[0].band[1]=4'
refused "--seed and --set seed" --seed 3 --set seed=4
grep -q -- "--set seed=4 and --seed set the same field" "$W/log"
refused "Latin-1" --set "title=$(printf 'caf\351')"
grep -q 'not UTF-8 (byte 4, 0xe9)' "$W/log"
grep -q 'title=caf\\xe9' "$W/log"
refused "an escape in a bad value" --set "initial.depth=$(printf '\033]0;pwned\007')"
refused "id .." --set id=..
grep -q "'..' is not an identifier" "$W/log"
cd "$W/out" && refused "id . from the output's parent" --set id=.
# blanks around a number are not part of it
"$HB" test --no-dds --quiet --out "$W/ok" "$S" --set 'environment.density=  1000 ' > "$W/log" 2>&1
grep -q '"environment.density=  1000 "' "$W/ok/set-short/run.json"
echo "set_refused: ok"
