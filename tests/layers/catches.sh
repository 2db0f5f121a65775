#!/bin/sh
# catches.sh SOURCE_DIR PLANT_ARCHIVE CANIO_ARCHIVE CC WORK
# check-layers.sh must fail, naming the culprit, on (1) a core that
# allocates and opens a file, and (2) a core source that includes a header
# of bench/run.  It must pass on a clean copy.
set -u
src=$1 plant=$2 canio=$3 cc=$4 w=$5
chk="$src/tests/layers/check-layers.sh"
rm -rf "$w" && mkdir -p "$w" || exit 1
st=0
# a tree with every room, each with one header
for r in core config io run campaign cli perf; do mkdir -p "$w/tree/bench/$r/include/hug" "$w/tree/bench/$r/src"; done
: >"$w/tree/bench/run/include/hug/bench_session.h"
: >"$w/tree/bench/core/include/hug/bench_rt.h"
printf '#include "hug/bench_rt.h"\nint core_ok(void) { return 1; }\n' >"$w/tree/bench/core/src/ok.c"
printf 'int core_step(double *x) { *x += 1.0; return 0; }\n' >"$w/clean.c"
printf '#include <stdio.h>\n#include <stdlib.h>\nint core_step(void) { void *p = malloc(8); FILE *f = fopen("x", "r"); free(p); return f != NULL; }\n' >"$w/bad.c"
for k in clean bad; do
  "$cc" -c -o "$w/$k.o" "$w/$k.c" && ar rcs "$w/lib$k.a" "$w/$k.o" || exit 1
done

sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" >"$w/clean.out" 2>&1 ||
  { echo "catches: a clean tree and core failed:"; cat "$w/clean.out"; st=1; }

sh "$chk" "$w/tree" "$w/libbad.a" "$plant" "$canio" >"$w/sym.out" 2>&1 &&
  { echo "catches: a core calling malloc and fopen passed"; st=1; }
for s in malloc fopen; do
  grep -q "'$s'" "$w/sym.out" || { echo "catches: $s not named:"; cat "$w/sym.out"; st=1; }
done

printf '#include "hug/bench_session.h"\n' >"$w/tree/bench/core/src/up.c"
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" >"$w/inc.out" 2>&1 &&
  { echo "catches: core including a bench/run header passed"; st=1; }
grep -q 'bench/core/src/up.c: includes "hug/bench_session.h"' "$w/inc.out" ||
  { echo "catches: the include was not named:"; cat "$w/inc.out"; st=1; }

# another room's private header is not a way round
rm -f "$w/tree/bench/core/src/up.c"
: >"$w/tree/bench/cli/src/cli.h"
printf '#include "cli.h"\n' >"$w/tree/bench/core/src/priv.c"
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" >"$w/priv.out" 2>&1 &&
  { echo "catches: core including bench/cli's private header passed"; st=1; }
grep -q 'bench/core/src/priv.c: includes "cli.h"' "$w/priv.out" ||
  { echo "catches: the private include was not named:"; cat "$w/priv.out"; st=1; }

# a bench/run that parses the command line and prints to stderr
rm -f "$w/tree/bench/core/src/priv.c"
printf '#include <getopt.h>\n#include <stdio.h>\nint run_opts(int c, char **v) { int k = getopt_long(c, v, "", NULL, NULL); fprintf(stderr, "x"); return k; }\n' >"$w/runbad.c"
"$cc" -c -o "$w/runbad.o" "$w/runbad.c" && ar rcs "$w/librunbad.a" "$w/runbad.o" || exit 1
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" "$w/libclean.a" >"$w/runok.out" 2>&1 ||
  { echo "catches: a clean bench/run failed:"; cat "$w/runok.out"; st=1; }
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" "$w/librunbad.a" >"$w/run.out" 2>&1 &&
  { echo "catches: a bench/run with getopt and stderr passed"; st=1; }
for s in getopt_long stderr; do
  grep -q "bench/run uses '$s'" "$w/run.out" || { echo "catches: $s in bench/run not named:"; cat "$w/run.out"; st=1; }
done

[ "$st" -eq 0 ] && echo "catches: check-layers.sh fails on an allocating core, a file-opening core, an upward include (public or private) and a bench/run with a command line or stderr, and passes a clean tree"
exit "$st"
