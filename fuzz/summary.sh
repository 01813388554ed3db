#!/usr/bin/env bash
# Per-target totals of the runs logged in BUILD/fuzz-log.tsv (fuzz/run.sh appends one line a run).
# Usage: fuzz/summary.sh [BUILD]   (default build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
log="${1:-${BRICKVOX_FUZZ_BUILD:-build-fuzz}}/fuzz-log.tsv"
awk -F'\t' '
  { runs[$1]++; wall[$1] += $2; cpu[$1] += $3; execs[$1] += ($4 == "?" ? 0 : $4); corpus[$1] = $5; crashes[$1] += $6 }
  END {
    printf "| target | runs | wall s | CPU s | executions | corpus files (last run) | crash files |\n|---|---|---|---|---|---|---|\n"
    n = split("gltf obj subdiv_obj build trace", order, " ")
    for (i = 1; i <= n; ++i) { t = order[i]; if (t in runs)
      printf "| %s | %d | %.0f | %.0f | %d | %d | %d |\n", t, runs[t], wall[t], cpu[t], execs[t], corpus[t], crashes[t] }
  }' "$log"
