#!/usr/bin/env bash
# Counts the commands engine_loop records per steady-state frame (frames 4 -> 6, from outside the
# process with the LD_PRELOAD shim ../shared/tools/vkcount.c) at two grid sizes, and checks the
# frame's dependency chain: at most MAX_BARRIERS pipeline barriers per frame, and the same count
# within 4 at --resolution 128 and 1024 (the chain does not grow with the grid).
# Usage: vkcount_chain_test.sh ENGINE_LOOP ASSETS_DIR VKCOUNT_C [MAX_BARRIERS]
set -euo pipefail
engine=$1 assets=$2 shim=$3 max=${4:-52}
if [ ! -f "$shim" ]; then
    echo "missing $shim"
    [ "${CI:-}" = true ] && exit 1
    exit 77  # skipped outside CI
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cc -O2 -shared -fPIC -o "$out/vkcount.so" "$shim" -ldl
runtime=$(ldd "$engine" | awk '/lib[at]san\.so/ {print $3; exit}')
get() { sed -n "s/.*\"$2\": \([0-9]*\).*/\1/p" "$out/$1.json" | tail -1; }
status=0
declare -A barriers
for res in 128 1024; do
    for n in 4 6; do
        VKCOUNT_OUT="$out/$res-$n.json" LD_PRELOAD="${runtime:+$runtime:}$out/vkcount.so" "$engine" --backend vulkan --frames "$n" \
            --instances 2 --resolution "$res" --assets "$assets" > "$out/$res-$n.log"
    done
    per() { echo $(( ($(get "$res-6" "$1") - $(get "$res-4" "$1")) / 2 )); }
    b=$(per vkCmdPipelineBarrier) d=$(( $(per vkCmdDispatch) + $(per vkCmdDispatchIndirect) )) p=$(per vkCmdBindPipeline)
    echo "--resolution $res: $b barriers, $d dispatches, $p pipeline binds per frame (at most $max barriers)"
    [ "$b" -le "$max" ] || status=1
    barriers[$res]=$b
done
diff=$(( ${barriers[1024]} - ${barriers[128]} ))
echo "barriers at 1024 - at 128: $diff (at most 4 either way)"
[ "${diff#-}" -le 4 ] || status=1
exit $status
