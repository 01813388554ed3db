#!/bin/sh
# expect.sh RC PATTERN COMMAND...: runs COMMAND, passes when it exits with RC and its output
# (stdout + stderr) matches the extended regex PATTERN. Command-line tests check both.
want=$1
pattern=$2
shift 2
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out" | tail -n 40
if [ "$rc" != "$want" ]; then
  echo "FAIL: exit code $rc, expected $want"
  exit 1
fi
if ! printf '%s\n' "$out" | grep -Eq -- "$pattern"; then
  echo "FAIL: output does not match: $pattern"
  exit 1
fi
echo "ok: exit $rc, output matches"
