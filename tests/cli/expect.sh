#!/bin/sh
# usage: expect.sh EXIT_CODE REGEX COMMAND [ARG...]
# Runs COMMAND, and passes when it exits with EXIT_CODE and its standard
# output plus standard error match the extended regular expression REGEX.
want=$1; re=$2; shift 2
out=$("$@" 2>&1); got=$?
printf '%s\n' "$out" | tail -n 40
if [ "$got" -ne "$want" ]; then
  echo "expect.sh: exit status $got, expected $want" >&2
  exit 1
fi
if ! printf '%s\n' "$out" | grep -Eq -- "$re"; then
  echo "expect.sh: output does not match /$re/" >&2
  exit 1
fi
exit 0
