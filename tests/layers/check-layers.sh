#!/bin/sh
# check-layers.sh SOURCE_DIR CORE_ARCHIVE PLANT_ARCHIVE CANIO_ARCHIVE [RUN_ARCHIVE [ROOM=ARCHIVE ...]]
#
# The bench's rooms (bench/README.md) depend one way only:
#   cli -> campaign -> run -> {config, io} -> {core, refctl} -> {plant, can_io}
# with reports/ and dds/ beside.  This check fails when
#  1. a file of a room includes a bench header of a room it may not use
#     (its own, the rooms below it, and the project's other modules only);
#  2. bench/core's library needs a symbol that is neither its own, nor
#     plant's or can_io's, nor on the short list of C library functions the
#     real-time step may call: no allocation, no file or socket I/O, no
#     threads, no libyaml, libcyaml, DDS, Modbus or JSON;
#  3. bench/run's library (RUN_ARCHIVE, when given) is not a library: it
#     parses a command line (getopt), writes to the process's standard
#     streams (stdin, stdout, stderr, printf, puts, perror) or ends the
#     process (exit; _exit stays allowed, for a forked child that failed to
#     exec).  Its caller, bench/cli, does those;
#  4. a symbol defined in a room's library (each ROOM=ARCHIVE) does not
#     start with one of that room's header stems: bench/ROOM/include/hug/
#     STEM.h (or .def) gives STEM, and the symbol is STEM or STEM_*;
#  5. the fixtures' edges are crossed: a file of bench/ includes a header
#     that lives under fixtures/, a bench CMakeLists.txt names a target
#     that fixtures/ defines, or a file of fixtures/ includes a room's
#     private header (the fixtures' programs use public headers only).
# Each failure names the file (or the symbol) and the rule.
set -u
src=$1 core=$2 plant=$3 canio=$4 runlib=${5:-}
shift 4
[ $# -gt 0 ] && shift
# the rest: ROOM=ARCHIVE pairs, for rule 4
fail=0
say() { echo "check-layers: $*" >&2; fail=1; }

# ---- 1. includes -----------------------------------------------------------
# The bench headers each room owns (file names under its include/hug).
owned() { ls "$src/bench/$1/include/hug" 2>/dev/null; }
# Rooms a room may include, itself first.
allowed_rooms() {
  case $1 in
    core) echo core ;;
    refctl) echo refctl ;;
    config) echo config refctl core ;;
    io) echo io config core ;;
    run) echo run io config refctl core ;;
    campaign) echo campaign config core ;;
    cli) echo cli campaign run io config refctl core ;;
    perf) echo perf run io config refctl core ;;
  esac
}
# Headers that are not the bench's: the project's other modules and the
# reference controller; which rooms may use them.
other_ok() { # ROOM HEADER
  case $2 in
    hug/plant.h | hug/plant_sensors.h | hug/plant_water.h | hug/can_io.h | hug/canio_*) return 0 ;;
    hug/rpt_signals.def) return 0 ;; # the telemetry signals' table: header only
    hug/ddspub.h | hugbench.h | hug/rpt.h | hug/rpt_compare.h | hug/rpt_campaign.h | hug/rpt_files.h)
      case $1 in run | campaign | cli | perf) return 0 ;; esac ;;
  esac
  return 1
}
for room in core refctl config io run campaign cli perf; do
  [ -d "$src/bench/$room" ] || { say "bench/$room: missing"; continue; }
  ok=""
  for r in $(allowed_rooms "$room"); do ok="$ok $(owned "$r" | tr '\n' ' ')"; done
  # one grep for the room: "FILE:#include "H"" lines
  find "$src/bench/$room" \( -name '*.[ch]' -o -name '*.def' \) -exec grep -H '^#include "[^"]*"' {} + |
    sed 's/:#include "\([^"]*\)".*/ \1/' | while read -r f h; do
      base=${h#hug/}
      case " $ok " in *" $base "*) [ "hug/$base" = "$h" ] && continue ;; esac
      other_ok "$room" "$h" && continue
      # a room's private header, beside its sources
      case $h in */*) ;; *) [ -f "$src/bench/$room/src/$h" ] && continue ;; esac
      echo "check-layers: ${f#"$src"/}: includes \"$h\", which bench/$room may not use (it may use bench/{$(allowed_rooms "$room" | tr ' ' ',')})" >&2
      echo x
    done
done >"${TMPDIR:-/tmp}/check-layers.$$"
[ -s "${TMPDIR:-/tmp}/check-layers.$$" ] && fail=1
rm -f "${TMPDIR:-/tmp}/check-layers.$$"

# ---- 2. bench/core's symbols -----------------------------------------------
for a in "$core" "$plant" "$canio"; do
  [ -f "$a" ] || { say "$a: no such library"; exit 1; }
done
defined=$(nm -g --defined-only "$core" "$plant" "$canio" 2>/dev/null | awk 'NF == 3 {print $3}' | sort -u)
undef=$(nm -u "$core" | awk '{print $NF}' | grep -v ':$' | sort -u)
# The C library functions the step may call: strings, maths, formatting
# into caller-owned buffers, the monotonic clock.  Nothing that allocates,
# opens, reads or writes a file or socket, or starts or locks a thread.
libc_ok='^(mem(cpy|set|move|cmp)|str(cmp|ncmp|len|chr|rchr|tok|tod|tol|toul|spn|cspn|ncpy|str)|v?snprintf|__(v|)snprintf_chk|__memcpy_chk|__memset_chk|__stack_chk_fail|clock_gettime|(f|)(abs|min|max|mod|floor|ceil|round|trunc)f?|l?lround|sqrt|hypot|exp|expm1|log|log1p|log10|pow|sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|copysign|nan|isnan|isinf|__isnan|__isinf|__errno_location|_GLOBAL_OFFSET_TABLE_|__asan_.*|__ubsan_.*|__tsan_.*|__sanitizer_.*|__sancov_.*|__start___sancov.*|__stop___sancov.*|__odr_asan.*)$'
tmpd="${TMPDIR:-/tmp}/check-layers-def.$$"
echo "$defined" >"$tmpd"
for s in $(echo "$undef" | grep -vxF -f "$tmpd" | grep -Ev "$libc_ok"); do
  say "bench/core needs '$s', which is not plant's, can_io's or a C library function the real-time step may call (no allocation, files, threads, YAML, DDS or Modbus in core)"
done
rm -f "$tmpd"
# whatever the list above says, these never belong in the core
for s in $undef; do
  case $s in
    malloc | calloc | realloc | free | fopen | fclose | fread | fwrite | open | read | write | \
      pthread_* | yaml_* | cyaml_* | dds_* | modbus_* | json_*)
      say "bench/core calls $s" ;;
  esac
done

# ---- 3. bench/run is a library ---------------------------------------------
if [ -n "$runlib" ]; then
  [ -f "$runlib" ] || { say "$runlib: no such library"; exit 1; }
  for s in $(nm -u "$runlib" | awk '{print $NF}' | grep -v ':$' | sort -u); do
    case $s in
      getopt | getopt_long | getopt_long_only | optarg | optind | opterr | optopt | \
        stdin | stdout | stderr | printf | vprintf | puts | putchar | perror | __printf_chk | \
        __vprintf_chk | exit | quick_exit | abort)
        say "bench/run uses '$s': a command line, the process's standard streams or its exit are bench/cli's (bench/run takes options, streams and a stop token from its caller)" ;;
    esac
  done
fi

# ---- 4. prefixes: each room's symbols start with its header stems ----------
nprefix=0
for pair in "$@"; do
  room=${pair%%=*} lib=${pair#*=}
  [ -f "$lib" ] || { say "$lib: no such library (for bench/$room)"; continue; }
  stems=$(ls "$src/bench/$room/include/hug" 2>/dev/null | sed -n 's/\.\(h\|def\)$//p' | sort -u)
  [ -n "$stems" ] || { say "bench/$room: no headers under include/hug, so no prefix for its symbols"; continue; }
  for s in $(nm -g --defined-only "$lib" 2>/dev/null | awk 'NF == 3 {print $3}' | grep -v '^__' | sort -u); do
    ok=0
    for st in $stems; do
      case $s in "$st" | "$st"_*) ok=1 && break ;; esac
    done
    [ $ok -eq 1 ] || say "bench/$room defines '$s', which starts with none of its header stems ($(echo $stems | sed 's/ /_, /g')_): name it after the header that declares it"
  done
  nprefix=$((nprefix + 1))
done

# ---- 5. the fixtures' edges ------------------------------------------------
if [ -d "$src/fixtures" ]; then
  # a header found nowhere in bench/ but under fixtures/ crosses the edge
  # (a bench header of the same name takes precedence)
  onlyfix=$(find "$src/fixtures" -name '*.h' | sed 's#.*/##' | sort -u >"${TMPDIR:-/tmp}/cl-fix.$$"
    find "$src/bench" -name '*.h' -o -name '*.def' | sed 's#.*/##' | sort -u | comm -23 "${TMPDIR:-/tmp}/cl-fix.$$" -
    rm -f "${TMPDIR:-/tmp}/cl-fix.$$")
  if [ -n "$onlyfix" ]; then
    onlyfix=" $(echo $onlyfix) "
    find "$src/bench" \( -name '*.[ch]' -o -name '*.def' \) -exec grep -H '^#include "[^"]*"' {} + |
      sed 's/:#include "\(.*\)".*/ \1/' | while read -r f h; do
        case $onlyfix in *" ${h##*/} "*) ;; *) continue ;; esac
        echo "check-layers: ${f#"$src"/}: includes \"$h\", a header of fixtures/ (the bench uses no fixture's code)" >&2
        echo x
      done >"${TMPDIR:-/tmp}/cl-inc.$$"
    [ -s "${TMPDIR:-/tmp}/cl-inc.$$" ] && fail=1
    rm -f "${TMPDIR:-/tmp}/cl-inc.$$"
  fi
  fixtgt=$(find "$src/fixtures" -name CMakeLists.txt -exec sed -n 's/^ *add_\(library\|executable\)( *\([A-Za-z0-9_]*\).*/\2/p' {} + | sort -u)
  # what the bench's target_link_libraries() calls name (a fixture's program
  # may still be run, by its path: bench/run starts hugctl)
  for c in $(find "$src/bench" -name CMakeLists.txt); do
    linked=$(sed 's/#.*//' "$c" | awk '/target_link_libraries *\(/ {on = 1} on {print} on && /\)/ {on = 0}' | tr -s ' ()\t' '\n\n\n\n')
    for t in $fixtgt; do
      echo "$linked" | grep -qxF -- "$t" && say "${c#"$src"/}: links $t, a target of fixtures/ (the bench links no fixture)"
    done
  done
  for f in $(find "$src/fixtures" -name '*.[ch]'); do
    for h in $(grep -o '^#include "[^"]*"' "$f" | sed 's/^#include "//; s/"$//'); do
      case $h in */*) continue ;; esac
      [ -f "$(dirname "$f")/$h" ] && continue
      for r in "$src"/bench/*/src; do
        [ -f "$r/$h" ] && say "${f#"$src"/}: includes \"$h\", a private header of ${r#"$src"/} (fixtures use public headers only)"
      done
    done
  done
fi

[ "$fail" -eq 0 ] && echo "check-layers: bench/ rooms include only downwards; bench/core needs only plant, can_io and $(echo "$undef" | grep -Ec "$libc_ok") C library functions${runlib:+; bench/run parses no command line and writes no standard stream}; $nprefix rooms' symbols start with their header stems; the fixtures' edges hold"
exit "$fail"
