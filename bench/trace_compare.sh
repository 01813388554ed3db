#!/bin/bash
# Primary-ray throughput of several brickvox builds, side by side (how the README's sparse-vs-dense
# tracing table is measured):
#   bench/trace_compare.sh [options] BIN1 BIN2 ...
# Each BIN is a `brickvox` executable (e.g. a build of an older commit). For every scene, the
# binaries run in turn, ROUNDS rounds, each process tracing the same 1024x1024 primary rays REPEAT
# times (`trace --repeat`; a binary without that option traces once per process unless it was built
# with the README's BVX_REPEAT loop); the best of the rounds' medians is printed, with each
# binary's ratio to BIN1. Run it on an otherwise idle machine.
# Options (environment): ROUNDS (3), REPEAT (9), RES (256), THREADS (all), PIN (a taskset CPU list),
# SCENES (default: builtin, every shared model, and `stadium`; a build older than that scene name
# fails on it and reads 0: give such builds the stadium as a mesh file in SCENES).
set -euo pipefail
if [ $# -lt 1 ] || [ "$1" = --help ] || [ "$1" = -h ]; then sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit $(( $# < 1 )); fi
ROUNDS=${ROUNDS:-3} REPEAT=${REPEAT:-9} RES=${RES:-256}
ASSETS=${BRICKVOX_ASSETS:-$(cd "$(dirname "$0")/../.." && pwd)/shared/assets}
if [ -z "${SCENES:-}" ]; then
  SCENES="builtin $(ls "$ASSETS"/gltf/*/*.gl* "$ASSETS"/opensubdiv/*.obj | tr '\n' ' ') stadium"
fi
for b in "$@"; do [ -x "$b" ] || { echo "trace_compare.sh: $b: not an executable" >&2; exit 2; }; done
errFile=$(mktemp); trap 'rm -f "$errFile"' EXIT
pin=(); [ -n "${PIN:-}" ] && pin=(taskset -c "$PIN")
th=(); [ -n "${THREADS:-}" ] && th=(--threads "$THREADS")
run() {  # binary scene -> Mrays/s (median of the process's repeats)
  local rep=(); "$1" trace --help | grep -q -- '--repeat' && rep=(--repeat "$REPEAT")
  local arg=(); [ "$2" != builtin ] && arg=("$2")
  local out
  if ! out=$(BVX_REPEAT=$REPEAT BRICKVOX_ASSETS=$ASSETS "${pin[@]}" "$1" trace "${arg[@]}" --size 1024x1024 --mode normals \
      --resolution "$RES" "${th[@]}" "${rep[@]}" --json 2>"$errFile"); then
    echo "trace_compare.sh: $1 failed on $2 (reported as 0): $(tail -1 "$errFile")" >&2
    echo 0; return
  fi
  echo "$out" | python3 -c "import json,sys; print(json.load(sys.stdin)['mrays_per_s'])"
}
printf '| scene |'; for b in "$@"; do printf ' %s |' "$b"; done; for b in "${@:2}"; do printf ' / BIN1 |'; done; echo
printf '|---|'; for b in "$@" "${@:2}"; do printf -- '---:|'; done; echo
for s in $SCENES; do
  best=(); for b in "$@"; do best+=(0); done
  for r in $(seq "$ROUNDS"); do
    i=0; for b in "$@"; do
      v=$(run "$b" "$s"); best[$i]=$(python3 -c "print(max(${best[$i]}, $v))"); i=$((i + 1))
    done
  done
  printf '| %s |' "$(basename "$s")"; for v in "${best[@]}"; do printf ' %.2f |' "$v"; done
  for v in "${best[@]:1}"; do python3 -c "print(' %.2f |' % ($v / ${best[0]} if ${best[0]} > 0 else float('nan')), end='')"; done; echo
done
