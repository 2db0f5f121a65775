#!/bin/sh
# catches.sh SOURCE_DIR PLANT_ARCHIVE CANIO_ARCHIVE CC WORK
# check-layers.sh must fail, naming the culprit, on (1) a core that
# allocates and opens a file, (2) a core source that includes a header
# of bench/run, (3) a bench/run with a command line, (4) a room symbol
# named after no header of its room, (5) the fixtures' edges crossed
# (a bench link to a fixture's target, a bench include of a fixture's
# header, a fixture including a room's private header).  It must pass on a
# clean copy.
set -u
src=$1 plant=$2 canio=$3 cc=$4 w=$5
chk="$src/tests/layers/check-layers.sh"
rm -rf "$w" && mkdir -p "$w" || exit 1
st=0
# a tree with every room, each with one header
for r in core refctl config io run campaign cli perf; do mkdir -p "$w/tree/bench/$r/include/hug" "$w/tree/bench/$r/src"; done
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

# 4. prefixes: a config room whose library defines bench_scenario_load
# (its header is bench_scenario.h) passes; one defining scn_load fails
: >"$w/tree/bench/config/include/hug/bench_scenario.h"
printf 'int bench_scenario_load(void) { return 1; }\nint bench_scenario(void) { return 2; }\n' >"$w/pgood.c"
printf 'int bench_scenario_load(void) { return 1; }\nint scn_load(void) { return 0; }\n' >"$w/pbad.c"
for k in pgood pbad; do
  "$cc" -c -o "$w/$k.o" "$w/$k.c" && ar rcs "$w/lib$k.a" "$w/$k.o" || exit 1
done
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" "$w/libclean.a" config="$w/libpgood.a" >"$w/pok.out" 2>&1 ||
  { echo "catches: a rightly prefixed room failed:"; cat "$w/pok.out"; st=1; }
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" "$w/libclean.a" config="$w/libpbad.a" >"$w/pbad.out" 2>&1 &&
  { echo "catches: a config room defining scn_load passed"; st=1; }
grep -q "bench/config defines 'scn_load', which starts with none of its header stems" "$w/pbad.out" ||
  { echo "catches: the wrongly prefixed symbol was not named:"; cat "$w/pbad.out"; st=1; }
grep -q "bench_scenario_load" "$w/pbad.out" && { echo "catches: a rightly prefixed symbol was blamed:"; cat "$w/pbad.out"; st=1; }

# 5. the fixtures' edges
mkdir -p "$w/tree/fixtures/controller"
printf 'add_executable(hugctl main.c)\nadd_library(hug_fixlib STATIC lib.c)\n' >"$w/tree/fixtures/controller/CMakeLists.txt"
: >"$w/tree/fixtures/controller/fixonly.h"
printf '#include "fixonly.h"\nint main(void) { return 0; }\n' >"$w/tree/fixtures/controller/main.c"
# running a fixture's program by its path is not linking it
printf 'add_library(hug_bench_run STATIC a.c)\n# hug_fixlib in a comment\ntarget_compile_definitions(hug_bench_run PRIVATE P="$<TARGET_FILE:hugctl>")\n' >"$w/tree/bench/run/CMakeLists.txt"
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" >"$w/fok.out" 2>&1 ||
  { echo "catches: clean fixtures' edges failed:"; cat "$w/fok.out"; st=1; }
printf 'target_link_libraries(hug_bench_run PUBLIC hug_bench_core\n  hug_fixlib m)\n' >>"$w/tree/bench/run/CMakeLists.txt"
printf '#include "fixonly.h"\n' >"$w/tree/bench/run/src/usefix.c"
: >"$w/tree/bench/run/src/run_priv.h"
printf '#include "run_priv.h"\n' >"$w/tree/fixtures/controller/peek.c"
sh "$chk" "$w/tree" "$w/libclean.a" "$plant" "$canio" >"$w/fbad.out" 2>&1 &&
  { echo "catches: crossed fixtures' edges passed"; st=1; }
for m in 'bench/run/CMakeLists.txt: links hug_fixlib, a target of fixtures/' \
  'bench/run/src/usefix.c: includes "fixonly.h", a header of fixtures/' \
  'fixtures/controller/peek.c: includes "run_priv.h", a private header of bench/run/src'; do
  grep -qF "$m" "$w/fbad.out" || { echo "catches: not named: $m"; cat "$w/fbad.out"; st=1; }
done
grep -q 'hugctl' "$w/fbad.out" && { echo "catches: running hugctl by its path was blamed:"; cat "$w/fbad.out"; st=1; }

[ "$st" -eq 0 ] && echo "catches: check-layers.sh fails on an allocating core, a file-opening core, an upward include (public or private), a bench/run with a command line or stderr, a wrongly prefixed room symbol and each crossing of the fixtures' edges, and passes a clean tree"
exit "$st"
