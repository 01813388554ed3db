#!/usr/bin/env bash
# Counts the commands engine_loop records per steady-state frame (frames 4 -> 6, from outside the
# process with the LD_PRELOAD shim ../shared/tools/vkcount.c) for four scenes: 2 characters alone
# (9,344 triangles) and 214 (999,808), each at --resolution 128 and 1024, and 2 characters over the
# built-in static scene and the subdivided pawn at 128, and checks the frame's dependency chain: at
# most MAX_BARRIERS pipeline barriers and MAX_DISPATCHES dispatches per frame, and the same counts
# within 4 across the crowd-only scenes (the chain grows neither with the grid nor the scene).
# Usage: vkcount_chain_test.sh ENGINE_LOOP ASSETS_DIR VKCOUNT_C [MAX_BARRIERS [MAX_DISPATCHES]]
set -euo pipefail
engine=$1 assets=$2 shim=$3 maxb=${4:-32} maxd=${5:-48}
source "$(dirname "$0")/vkcount_lib.sh"
get() { count_get "$out/$1.json" "$2"; }
status=0 bmin=999999 bmax=0 dmin=999999 dmax=0
for config in "2 128 --crowd-only" "2 1024 --crowd-only" "214 128 --crowd-only" "214 1024 --crowd-only" "2 128"; do
    set -- $config
    name="$1-$2${3:-}"
    for n in 4 6; do
        count_run "$out/$name-$n.json" --backend vulkan --frames "$n" --instances "$1" --resolution "$2" ${3:-} --assets "$assets"
    done
    per() { echo $(( ($(get "$name-6" "$1") - $(get "$name-4" "$1")) / 2 )); }
    b=$(per vkCmdPipelineBarrier) d=$(( $(per vkCmdDispatch) + $(per vkCmdDispatchIndirect) )) p=$(per vkCmdBindPipeline)
    tris=$(sed -n 's/.* \([0-9]*\) triangles.*/\1/p' "$out/$name-6.log" | head -1)
    echo "--instances $1 --resolution $2 ${3:-} (${tris:-?} triangles): $b barriers, $d dispatches, $p pipeline binds per frame"
    [ "$b" -le "$maxb" ] || { echo "  more than $maxb barriers"; status=1; }
    [ "$d" -le "$maxd" ] || { echo "  more than $maxd dispatches"; status=1; }
    [ -n "${3:-}" ] || continue
    bmin=$(( b < bmin ? b : bmin )) bmax=$(( b > bmax ? b : bmax )) dmin=$(( d < dmin ? d : dmin )) dmax=$(( d > dmax ? d : dmax ))
done
echo "spread over the crowd-only scenes: barriers $bmin..$bmax, dispatches $dmin..$dmax (at most 4 each)"
[ $((bmax - bmin)) -le 4 ] && [ $((dmax - dmin)) -le 4 ] || status=1
exit $status
