#!/usr/bin/env bash
# Builds (if needed) and runs one libFuzzer target for SECONDS, over the committed binary inputs
# (fuzz/corpus/TARGET), the hand-made model-file seeds (fuzz/handmade.sh), seeds from the shared models (fuzz/seeds.sh) and what earlier runs found
# (BUILD/corpus/TARGET, where new inputs go). Used by CI (short runs) and for long runs.
# Usage: fuzz/run.sh TARGET SECONDS [libFuzzer flags...]
#   TARGET: gltf | obj | subdiv_obj | build | trace
# Env: BRICKVOX_FUZZ_BUILD (build dir, default build-fuzz), BRICKVOX_FUZZ_JOBS (build -j, default 2),
#      BRICKVOX_ASSETS (models, default ../shared/assets), BRICKVOX_FUZZ_NICE (the fuzzer's nice level,
#      default 19; long runs beside other work use a lower one to get CPU time).
# Crashes, leaks, timeouts (-timeout=10), RSS or single allocations over 2 GiB land in
# BUILD/artifacts/TARGET/ and make the exit status nonzero. One line per run is appended to
# BUILD/fuzz-log.tsv: target, wall s, CPU s, executions, corpus files, crash files, command.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  sed -n '2,/^set /{/^#/s/^# \{0,1\}//p}' "$0" >&2
  exit 2
fi
target="$1" seconds="$2"
shift 2
case "$target" in gltf | obj | subdiv_obj | build | trace) ;; *) echo "run.sh: unknown target '$target'" >&2; exit 2 ;; esac
build="${BRICKVOX_FUZZ_BUILD:-build-fuzz}"
jobs="${BRICKVOX_FUZZ_JOBS:-2}"
nicelevel="${BRICKVOX_FUZZ_NICE:-19}"

if [ ! -f "$build/CMakeCache.txt" ]; then
  mkdir -p "$build"
  # The library and the fuzz targets only, instrumented (see BRICKVOX_BUILD_FUZZ).
  nice -n 19 cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBRICKVOX_BUILD_FUZZ=ON -DBRICKVOX_BUILD_TESTS=OFF -DBRICKVOX_BUILD_TOOLS=OFF \
    -DBRICKVOX_BUILD_SAMPLES=OFF -DBRICKVOX_BUILD_BENCH=OFF -DBRICKVOX_WITH_OPENVDB=OFF \
    > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
fi
# Locked: two runs started together must not build the same tree at once.
flock "$build/.build.lock" nice -n 19 cmake --build "$build" --target "fuzz_$target" -j"$jobs" \
  > "$build/fuzz_$target.build.log" 2>&1 ||
  { tail -50 "$build/fuzz_$target.build.log"; exit 1; }
[ -d "$build/seeds" ] || bash fuzz/seeds.sh "$build"

bash fuzz/handmade.sh "$build/handmade"  # the hand-made text/GLB seeds, written here (not committed)
work="$build/corpus/$target" artifacts="$build/artifacts/$target"
inputs=("$work")
for d in "fuzz/corpus/$target" "$build/handmade/$target" "$build/seeds/$target"; do [ -d "$d" ] && inputs+=("$d"); done
mkdir -p "$work" "$artifacts"
case "$target" in
  gltf | obj | subdiv_obj) maxlen=65536 ;;  # the largest shared OBJ is 37 KB; bigger GLBs are cut
  *) maxlen=4096 ;;
esac
log="$build/fuzz_$target.log"
cmd=(nice -n "$nicelevel" "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048
     -malloc_limit_mb=2048 -max_len="$maxlen" -print_final_stats=1 -artifact_prefix="$artifacts/" "$@"
     "${inputs[@]}")
echo "run.sh: ${cmd[*]}"
stamp="$build/fuzz_$target.stamp"
touch "$stamp"
TIMEFORMAT='%R %U %S'
set +e
{ time "${cmd[@]}" > "$log" 2>&1; } 2> "$build/fuzz_$target.time"
rc=$?
set -e
read -r wall user sys < <(tail -1 "$build/fuzz_$target.time")
execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
corpus="$(find "$work" -type f | wc -l)"
crashes="$(find "$artifacts" -type f -newer "$stamp" | wc -l)"  # this run's only
cpu="$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", u + s }')"
printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$target" "$wall" "$cpu" "${execs:-?}" "$corpus" "$crashes" "${cmd[*]}" >> "$build/fuzz-log.tsv"
echo "run.sh: $target: wall ${wall}s, CPU ${cpu}s, ${execs:-?} executions, corpus $corpus, crash files $crashes, exit $rc"
if [ "$rc" != 0 ]; then
  grep -E 'ERROR|SUMMARY|invariant|runtime error|Test unit written' "$log" | head -20
  tail -40 "$log"
fi
exit "$rc"
