#!/usr/bin/env bash
# run-vcan.sh BUILD_DIR [ctest args...]
#
# Runs the ctest tests labelled exactly "vcan" of BUILD_DIR on a virtual CAN
# interface, with HUG_VCAN_IF naming it:
#   - natively, when the running kernel has one (HUG_VCAN_IF names an existing
#     interface, vcan0 exists, or `ip link add dev vcan0 type vcan` works; an
#     interface this script created is removed afterwards);
#   - otherwise inside User-Mode Linux (Debian's user-mode-linux package), with
#     the host file system as its root, so the same build directory and the
#     same binaries run inside.  One boot for all the tests.
# Extra arguments go to ctest (e.g. -R NAME, -j2, -V).
#
# Exit status: ctest's (0 all passed or skipped, or no vcan tests); 2 when
# the vcan environment cannot be set up (no UML, not root, UML failed to
# boot); 124 when UML ran out of time (HUG_VCAN_TIMEOUT seconds, default 600);
# 77 (skipped) for an AddressSanitizer build that would need UML (ASan cannot
# run inside UML; HUG_VCAN_ASAN_IN_UML=1 tries anyway).
#
# Environment: HUG_CTEST (ctest program; the ctest test `vcan` sets it),
# HUG_VCAN_TIMEOUT (s), HUG_VCAN_UML (the UML kernel; default linux.uml),
# HUG_VCAN_UML_MEM (default 256M),
# HUG_VCAN_MODE=native|uml (only that way, else exit 77), HUG_VCAN_FORCE_UML=1
# (skip the native attempt), HUG_VCAN_KEEP=1 (keep the
# scratch directory and print its path), HUG_VCAN_VERBOSE=1 (print the UML
# console).  Tests may append one-line notes to the file $HUG_VCAN_NOTES;
# this script prints them after the run (ctest hides a passing test's output).
set -uo pipefail

me=run-vcan.sh
say() { printf 'vcan: %s\n' "$*"; }
die() { printf 'vcan: error: %s\n' "$*" >&2; exit 2; }

if [ $# -lt 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,/^set -uo/{/^set -uo/d;s/^# \{0,1\}//;p}' "$0"
  [ $# -lt 1 ] && exit 2 || exit 0
fi
build=$1; shift
ctest_args=("$@")

# The tests this script runs must never start it again (the runner test
# itself is labelled "vcan-runner", and -L takes a regular expression, hence
# the anchors; this guard catches any other way of nesting).
if [ -n "${HUG_VCAN_RUNNER:-}" ]; then
  die "$me started from inside a vcan run (HUG_VCAN_RUNNER=$HUG_VCAN_RUNNER); not nesting"
fi

[ -d "$build" ] || die "build directory '$build' does not exist"
build=$(cd "$build" && pwd -P)
[ -f "$build/CTestTestfile.cmake" ] || die "'$build' has no CTestTestfile.cmake (not a configured build directory)"

ctest_bin=${HUG_CTEST:-$(command -v ctest || true)}
if [ -z "$ctest_bin" ] || [ ! -x "$ctest_bin" ]; then die "ctest not found (set HUG_CTEST)"; fi
timeout_s=${HUG_VCAN_TIMEOUT:-600}
uml_mem=${HUG_VCAN_UML_MEM:-256M}
# HUG_VCAN_LABEL selects another label, e.g. '^vcan-bench$' for the
# benchmarks that need an interface (bench/README.md).
label=${HUG_VCAN_LABEL:-'^vcan$'}

# Scratch directory.  It is also the working directory of UML, which sees it
# through hostfs, so its path must be free of blanks (kernel command line).
tmp_base=${TMPDIR:-/tmp}
case $tmp_base in *[[:space:]]*) tmp_base=/tmp ;; esac
work=$(mktemp -d "$tmp_base/hug-vcan.XXXXXX") || die "cannot create a scratch directory in $tmp_base"
case $work in *[[:space:]]*) die "scratch directory '$work' contains blanks" ;; esac

created_if=""
raised_if=""
uml_pid=""
tail_pid=""
# shellcheck disable=SC2317  # run by the EXIT trap
cleanup() {
  if [ -n "$uml_pid" ] && kill -0 "$uml_pid" 2>/dev/null; then
    # timeout(1) leads its own process group: UML and its helpers are in it.
    kill -TERM -- "-$uml_pid" 2>/dev/null
    # until timeout(1) has ended (UML with it), polled, for at most 5 s;
    # then whatever is left of the group is killed
    for _ in $(seq 50); do
      jobs -rp | grep -qx "$uml_pid" || break
      sleep 0.1
    done
    kill -KILL -- "-$uml_pid" 2>/dev/null
  fi
  [ -n "$tail_pid" ] && kill "$tail_pid" 2>/dev/null
  [ -n "$created_if" ] && ip link del dev "$created_if" 2>/dev/null
  [ -n "$raised_if" ] && ip link set dev "$raised_if" down 2>/dev/null
  if [ "${HUG_VCAN_KEEP:-}" = 1 ]; then
    echo "vcan: scratch directory kept: $work" >&2
  else
    rm -rf "$work" 2>/dev/null
  fi
}
trap cleanup EXIT
trap 'echo "vcan: interrupted" >&2; exit 130' INT
trap 'echo "vcan: terminated" >&2; exit 143' TERM

# ctest runs from a wrapper test directory whose CTestTestfile.cmake includes
# the real build directory by absolute path: the tests run exactly as they
# would from the build directory (same commands, same working directories),
# but this ctest writes its Testing/ logs into the scratch directory, not
# over those of the ctest that may be running this script (the test `vcan`).
mkdir -p "$work/ctest"
printf 'subdirs("%s")\n' "$build" > "$work/ctest/CTestTestfile.cmake"
ctest_cmd=("$ctest_bin" --test-dir "$work/ctest" -L "$label" --output-on-failure
           --no-tests=ignore "${ctest_args[@]}")

ntests=$("$ctest_bin" --test-dir "$work/ctest" -N -L "$label" "${ctest_args[@]}" 2>/dev/null |
         sed -n 's/^Total Tests: *\([0-9][0-9]*\).*/\1/p')
ntests=${ntests:-0}
if [ "$ntests" -eq 0 ]; then
  say "no tests labelled vcan in $build (nothing to run; passes)"
else
  say "$ntests test(s) labelled vcan in $build"
fi

notes=$work/notes
: > "$notes"
print_notes() {
  if [ -s "$notes" ]; then
    sed 's/^/vcan: note: /' "$notes"
  fi
}

verdict() {  # $1: ctest's exit status
  local v="$ntests test(s) labelled vcan"
  if [ "$1" -eq 0 ]; then v="$v, passed (or skipped)"; else v="$v, FAILED (ctest exit status $1)"; fi
  [ "$ntests" -eq 0 ] && [ "$1" -eq 0 ] && v="0 tests labelled vcan: nothing to run, passed"
  echo "$v"
}

# ---------------------------------------------------------------- native
is_vcan() { ip -details link show dev "$1" 2>/dev/null | grep -qw vcan; }
is_up()   { ip link show dev "$1" 2>/dev/null | head -1 | grep -q '[<,]UP[,>]'; }

native_if=""
if [ "${HUG_VCAN_FORCE_UML:-}" != 1 ] && command -v ip >/dev/null 2>&1; then
  if [ -n "${HUG_VCAN_IF:-}" ]; then
    ip link show dev "$HUG_VCAN_IF" >/dev/null 2>&1 ||
      die "HUG_VCAN_IF=$HUG_VCAN_IF: no such interface"
    native_if=$HUG_VCAN_IF
  elif is_vcan vcan0; then
    native_if=vcan0
  elif ip link add dev vcan0 type vcan mtu 72 2>"$work/ip.err"; then
    created_if=vcan0  # CAN FD capable, as inside User-Mode Linux
    native_if=vcan0
  fi
fi

# HUG_VCAN_MODE=native|uml: run only that way, and skip (77) otherwise, so
# that the ctest tests (vcan_native; vcan_uml_a and vcan_uml_b, each a share
# of the tests) show in the test list which way the vcan tests ran.
case ${HUG_VCAN_MODE:-auto} in
  native)
    if [ -z "$native_if" ]; then
      say "no native vcan on this kernel ($(uname -r)); the tests vcan_uml_a and vcan_uml_b run them in User-Mode Linux"
      exit 77
    fi ;;
  uml)
    if [ -n "$native_if" ]; then
      say "native vcan available ($native_if); the test vcan_native runs them"
      exit 77
    fi ;;
  auto) ;;
  *) die "HUG_VCAN_MODE must be native, uml or auto" ;;
esac

if [ -n "$native_if" ]; then
  if ! is_up "$native_if"; then
    ip link set dev "$native_if" up 2>"$work/ip.err" ||
      die "cannot raise $native_if: $(cat "$work/ip.err") (uid $(id -u))"
    [ -z "$created_if" ] && raised_if=$native_if
  fi
  if [ -n "$created_if" ]; then how="created; removed afterwards"; else how="existing"; fi
  say "native ($native_if, $how; kernel $(uname -r))"
  start=$(date +%s.%N)
  HUG_VCAN_IF=$native_if HUG_VCAN_RUNNER=native HUG_VCAN_NOTES=$notes "${ctest_cmd[@]}"
  rc=$?
  end=$(date +%s.%N)
  print_notes
  say "native: $(verdict "$rc"), $(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b-a}') s"
  exit $rc
fi

# ------------------------------------------------------ User-Mode Linux
why="the running kernel ($(uname -r)) cannot create a vcan interface"
if [ "${HUG_VCAN_FORCE_UML:-}" = 1 ]; then
  why="HUG_VCAN_FORCE_UML=1"
elif grep -qi 'not permitted' "$work/ip.err" 2>/dev/null; then
  why="not allowed to create a vcan interface (uid $(id -u): $(head -1 "$work/ip.err"))"
elif [ -s "$work/ip.err" ]; then
  why="$why ($(head -1 "$work/ip.err"))"
fi
say "$why; using User-Mode Linux"

# AddressSanitizer maps its shadow memory at fixed addresses up to ~16 TiB; a
# UML process's address space ends at 512 GiB, so ASan binaries die at start
# inside UML.  Skip (77) rather than fail or pretend to pass.
if [ "${HUG_VCAN_ASAN_IN_UML:-}" != 1 ] &&
   grep -Eqs '^HUG_SANITIZE:BOOL=(ON|on|1|TRUE|true|YES|yes)$|^CMAKE_C(XX)?_FLAGS[A-Z_]*:[A-Z]+=.*-fsanitize=[^ ]*address' \
     "$build/CMakeCache.txt"; then
  say "skipped: $build is an AddressSanitizer build (HUG_SANITIZE); ASan binaries cannot run inside User-Mode Linux (its 512 GiB user address space has no room for ASan's shadow memory). Run the vcan tests from a build without HUG_SANITIZE, or natively on a kernel with vcan."
  exit 77
fi
# ThreadSanitizer's shadow is as high (it wants the top of the 47-bit space).
if [ "${HUG_VCAN_ASAN_IN_UML:-}" != 1 ] &&
   grep -Eqs '^HUG_TSAN:BOOL=(ON|on|1|TRUE|true|YES|yes)$' "$build/CMakeCache.txt"; then
  say "skipped: $build is a ThreadSanitizer build (HUG_TSAN); TSan binaries cannot run inside User-Mode Linux (no room for its shadow memory). Run the vcan tests from a build without it, or natively on a kernel with vcan."
  exit 77
fi

if [ "$(id -u)" -ne 0 ]; then
  die "User-Mode Linux with the host file system as root (and 'ip link add' natively) needs root; run as root, or create an up vcan interface beforehand and name it in HUG_VCAN_IF"
fi
uml=$(command -v "${HUG_VCAN_UML:-linux.uml}" || true)
[ -n "$uml" ] || die "${HUG_VCAN_UML:-linux.uml} not found: install Debian's user-mode-linux (and kmod), e.g. with .ci/setup"
command -v modprobe >/dev/null 2>&1 || die "modprobe not found: install kmod (.ci/setup does)"
command -v ip >/dev/null 2>&1 || die "ip not found: install iproute2 (.ci/setup does)"
command -v timeout >/dev/null 2>&1 || die "timeout (coreutils) not found"
[ -x /bin/bash ] || die "/bin/bash not found (UML's init script needs it)"

# The UML kernel's version names its module directory.
uml_ver=$("$uml" --version </dev/null 2>/dev/null | head -1 | tr -d '[:space:]')
moddir=/usr/lib/uml/modules/$uml_ver
if [ -z "$uml_ver" ] || [ ! -f "$moddir/modules.dep" ]; then
  # Fall back to what the package installed (one kernel per package).
  cand=$(dpkg-query -L user-mode-linux 2>/dev/null | grep -E '^/usr/lib/uml/modules/[^/]+$' | head -1)
  if [ -z "$cand" ] || [ ! -f "$cand/modules.dep" ]; then
    die "no UML module directory for kernel '$uml_ver' under /usr/lib/uml/modules (is user-mode-linux complete?)"
  fi
  moddir=$cand
  uml_ver=${uml_ver:-$(basename "$cand")}
fi

# Modules: modprobe inside loads them with their dependencies (modules.dep)
# from $work/modroot/lib/modules/<version>, a link to the package's directory.
modules=()
for name in can can-raw can-dev vcan; do
  if grep -qE "/${name}\.ko(\.(xz|gz|zst))?:" "$moddir/modules.dep"; then
    modules+=("$name")
  elif ! grep -qE "/${name}\.ko$" "$moddir/modules.builtin" 2>/dev/null; then
    die "module $name not found in $moddir (neither in modules.dep nor built in)"
  fi
done
mkdir -p "$work/modroot/lib/modules"
ln -s "$moddir" "$work/modroot/lib/modules/$uml_ver"

# Environment for the tests inside: what they would see natively, minus
# anything unsafe to pass on; PATH keeps the standard directories.
{
  printf 'HUG_VCAN_MODULES=(%s)\n' "${modules[*]}"
  printf 'HUG_VCAN_CWD=%q\n' "$PWD"
  printf 'HUG_VCAN_CTEST=(%s)\n' "$(printf '%q ' "${ctest_cmd[@]}")"
  printf 'HUG_VCAN_UML_VERSION=%q\n' "$uml_ver"
  inner_path=${PATH:-}
  for d in /usr/local/sbin /usr/local/bin /usr/sbin /usr/bin /sbin /bin; do
    case ":$inner_path:" in *":$d:"*) ;; *) inner_path=${inner_path:+$inner_path:}$d ;; esac
  done
  printf 'export PATH=%q\n' "$inner_path"
  printf 'export HOME=%q\n' "${HOME:-/root}"
  while IFS= read -r v; do
    printf 'export %s=%q\n' "$v" "${!v}"
  done < <(compgen -e | grep -E '^(LANG|LC_[A-Z]+|TZ|USER|LOGNAME|SHELL|TERM|(HUG|CMOCKA|CTEST|CYCLONEDDS|ASAN|UBSAN|LSAN|MSAN|TSAN)_[A-Za-z0-9_]*)$' |
           grep -v '^HUG_VCAN_')
} > "$work/env.sh"
install -m 0755 "$(dirname "$(readlink -f "$0")")/uml-init.sh" "$work/init" ||
  die "cannot copy uml-init.sh into $work"

say "inside User-Mode Linux $uml_ver (modules from $moddir, mem=$uml_mem, timeout ${timeout_s} s)"
# shellcheck disable=SC2054  # the commas belong to con0=fd:0,fd:1
cmdline=(mem="$uml_mem" root=/dev/root rootfstype=hostfs rootflags=/ rw
         init="$work/init" HUG_VCAN_WORK="$work"
         con=null con0=fd:0,fd:1 ssl=null quiet
         uml_dir="$work" umid=hug-vcan)
: > "$work/test.log"
launch=$(date +%s.%N)
# Standard input is always /dev/null: UML would put a terminal in raw mode.
# The console (kernel messages, init's own output) goes to a file; the tests'
# output goes to $work/test.log, written through hostfs as it is produced,
# and is streamed from here.
( cd "$work" && exec timeout -k 10 "$timeout_s" "$uml" "${cmdline[@]}" \
    </dev/null >"$work/console.log" 2>"$work/uml.stderr" ) &
uml_pid=$!
tail -n +1 -F -s 0.2 --pid="$uml_pid" "$work/test.log" 2>/dev/null &
tail_pid=$!
wait "$uml_pid"
urc=$?
uml_pid=""
wait "$tail_pid"
tail_pid=""
end=$(date +%s.%N)

elapsed() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.1f", b-a}'; }
show_console() {
  echo "---- UML console (last lines) ----" >&2
  tail -n 40 "$work/console.log" >&2
  echo "---- UML stderr ----" >&2
  tail -n 20 "$work/uml.stderr" >&2
  echo "----" >&2
}
[ "${HUG_VCAN_VERBOSE:-}" = 1 ] && show_console

if [ "$urc" -eq 124 ] || [ "$urc" -eq 137 ]; then
  show_console
  print_notes
  printf 'vcan: error: User-Mode Linux did not finish within %s s; killed\n' "$timeout_s" >&2
  exit 124
fi
if [ ! -f "$work/booted" ]; then
  show_console
  die "User-Mode Linux $uml_ver failed to boot (UML exit status $urc; its init script never ran)"
fi
if [ -s "$work/error" ]; then
  show_console
  die "inside User-Mode Linux: $(cat "$work/error")"
fi
if [ ! -s "$work/rc" ]; then
  show_console
  die "User-Mode Linux stopped (exit status $urc) before the tests finished"
fi
rc=$(cat "$work/rc")
booted=$(cat "$work/booted")
ready=$(cat "$work/ready" 2>/dev/null || echo "$booted")
done_t=$(cat "$work/finished" 2>/dev/null || echo "$end")
print_notes
say "UML: boot $(elapsed "$launch" "$booted") s, vcan ready $(elapsed "$launch" "$ready") s, tests $(elapsed "$ready" "$done_t") s, halt $(elapsed "$done_t" "$end") s, total $(elapsed "$launch" "$end") s"
say "inside User-Mode Linux $uml_ver: $(verdict "$rc")"
exit "$rc"
