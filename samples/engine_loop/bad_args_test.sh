#!/usr/bin/env bash
# Each bad argument gets exit 2 and one line naming the option and its limits (no atoi defaults).
set -u
bin="$1"
fails=0
check() {  # check 'ARGS' 'EXPECTED SUBSTRING'
  local out rc
  out="$("$bin" $1 2>&1)"
  rc=$?
  if [ "$rc" != 2 ] || [ "$(printf '%s\n' "$out" | wc -l)" != 1 ] || [[ "$out" != *"$2"* ]]; then
    echo "FAIL: engine_loop $1 -> rc $rc: $out (expected rc 2 and '$2')"
    fails=$((fails + 1))
  fi
}
check "--frames 12x" "--frames: expected an integer in 1..100000, got '12x'"
check "--frames 0" "--frames: expected an integer in 1..100000"
check "--frames" "--frames: expected an integer in 1..100000, got 'nothing'"
check "--instances 99999999999999999999" "--instances: expected an integer in 0..256"
check "--instances -1" "--instances: expected an integer in 0..256"
check "--resolution 4" "--resolution: expected an integer in 16..2048"
check "--frames-in-flight 1" "--frames-in-flight: expected an integer in 2..16"
check "--cell-size nan" "--cell-size: expected a number in 1e-6..1e6, got 'nan'"
check "--cell-size 1e99" "--cell-size: expected a number"
check "--backend gpu" "--backend: expected cpu or vulkan, got 'gpu'"
check "--assets" "--assets: expected a folder"
check "--bogus" "unknown option '--bogus'"
[ "$fails" = 0 ] && echo "all bad arguments refused"
exit "$fails"
