#!/bin/bash
# PID 1 of the User-Mode Linux that run-vcan.sh boots.  NEVER run it on a host:
# it mounts, sets the hostname and the console log level, and halts.
#
# run-vcan.sh copies this file into its scratch directory and passes that
# directory as HUG_VCAN_WORK on the kernel command line (the kernel hands
# unknown name=value parameters to init as environment variables).  The root
# file system is the host's (hostfs), so the build directory and the programs
# are the host's.
#
# Files in $HUG_VCAN_WORK:  env.sh (in: modules, ctest command, environment),
# modroot/lib/modules/<version> (in: link to the UML package's modules),
# booted / ready / finished (out: time stamps), test.log (out: ctest's output,
# streamed by run-vcan.sh), rc (out: ctest's exit status), error (out: why the
# set-up failed), init.err (out: stderr of failed set-up commands); fstab,
# ip.batch, step.err (scratch).
#
# Each program started inside UML costs ~0.1 s (fork+exec through ptrace), so
# the set-up uses bash built-ins and one call each of mount, modprobe and ip.
W=${HUG_VCAN_WORK:-}
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin

halt_now() {
  sync
  # Debian's halt/poweroff are systemctl's; -f calls reboot(2) directly.
  poweroff -f >/dev/null 2>&1
  halt -f >/dev/null 2>&1
  echo o > /proc/sysrq-trigger 2>/dev/null
  # Only reached when neither poweroff -f nor halt -f could run: SysRq 'o'
  # powers off from a kernel work queue; this is its grace before the
  # last resort.  Not a wait for anything: the results (rc) are written
  # before halt_now, and either way UML ends.
  sleep 5
  exit 1  # init exits: the kernel panics, which ends UML too
}
fail() {
  echo "uml-init: $*"
  [ -n "$W" ] && echo "$*" > "$W/error"
  halt_now
}

# Refuse to run anywhere but as PID 1 with a scratch directory.
if [ "$$" -ne 1 ] || [ -z "$W" ] || [ ! -f "$W/env.sh" ]; then
  echo "uml-init: not PID 1 of run-vcan.sh's User-Mode Linux; refusing to run" >&2
  [ "$$" -eq 1 ] && halt_now
  exit 2
fi

stamp() { echo "$EPOCHREALTIME" > "$W/$1"; }
stamp booted

# Run a set-up command; on failure, stop with its stderr.
step() {
  local err
  "$@" 2>"$W/step.err" && return 0
  err=$(<"$W/step.err")
  cat "$W/step.err" >> "$W/init.err"
  fail "'$*' failed: ${err//$'\n'/; }"
}

ulimit -c 0
# UML mounts its own devtmpfs on /dev (not the host's /dev): it has no shm,
# pts or fd links, which on the host are separate mounts.  /run is private
# (the host's would be shared through hostfs).  TMPDIR is a tmpfs of its own
# (unix sockets and mmap behave as on a normal /tmp; nothing is left on the
# host); /tmp itself stays the host's (hostfs, writable as root), since the
# build directory may live under it.
printf '%s\n' \
  "proc   /proc     proc   nosuid,nodev,noexec 0 0" \
  "sysfs  /sys      sysfs  nosuid,nodev,noexec 0 0" \
  "devpts /dev/pts  devpts nosuid,noexec,gid=5,mode=620,ptmxmode=666,X-mount.mkdir 0 0" \
  "tmpfs  /dev/shm  tmpfs  nosuid,nodev,mode=1777,X-mount.mkdir 0 0" \
  "tmpfs  /run      tmpfs  nosuid,nodev,mode=755 0 0" \
  "tmpfs  $W/tmp    tmpfs  nosuid,nodev,mode=1777,X-mount.mkdir 0 0" > "$W/fstab"
step mount -a -T "$W/fstab"
echo "1 4 1 7" > /proc/sys/kernel/printk   # UML console: errors only
echo hug-uml > /proc/sys/kernel/hostname
for l in fd:/proc/self/fd stdin:/proc/self/fd/0 stdout:/proc/self/fd/1 stderr:/proc/self/fd/2; do
  [ -e "/dev/${l%%:*}" ] || ln -s "${l#*:}" "/dev/${l%%:*}"
done

# shellcheck source=/dev/null
. "$W/env.sh" 2>>"$W/init.err" || fail "cannot read $W/env.sh"

# Network: loopback and vcan0, nothing else (UML has no other interface).
# vcan0 carries CAN FD (MTU 72), as a real FD-capable controller would, so
# that the tests can send CAN FD frames at the bench and hugctl.
(( ${#HUG_VCAN_MODULES[@]} )) &&
  step modprobe -d "$W/modroot" -S "$HUG_VCAN_UML_VERSION" -a "${HUG_VCAN_MODULES[@]}"
printf '%s\n' "link set dev lo up" "link add dev vcan0 type vcan" "link set dev vcan0 mtu 72" \
  "link set dev vcan0 up" \
  > "$W/ip.batch"
step ip -batch "$W/ip.batch"
flags=0
read -r flags < /sys/class/net/vcan0/flags || fail "no vcan0 after 'ip link add'"
(( flags & 1 )) || fail "vcan0 is not up (flags $flags)"
read -r flags < /sys/class/net/lo/flags || fail "no lo"
(( flags & 1 )) || fail "lo is not up (flags $flags)"

export TMPDIR="$W/tmp" HUG_VCAN_IF=vcan0 HUG_VCAN_RUNNER=uml HUG_VCAN_NOTES="$W/notes"
stamp ready
cd "$HUG_VCAN_CWD" 2>/dev/null || cd / || fail "no working directory"
{
  echo "vcan: inside User-Mode Linux $HUG_VCAN_UML_VERSION: vcan0 and lo up; running ${HUG_VCAN_CTEST[*]}"
  "${HUG_VCAN_CTEST[@]}"
} </dev/null >>"$W/test.log" 2>&1
rc=$?
stamp finished
echo "$rc" > "$W/rc.tmp" && mv "$W/rc.tmp" "$W/rc"
halt_now
