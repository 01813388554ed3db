#!/usr/bin/env bash
# Counts engine_loop's host-side Vulkan calls from outside the process with the LD_PRELOAD shim
# ../shared/tools/vkcount.c, for 4 and for 12 frames, and checks the 8 frames between: at most one
# vkQueueSubmit and one vkWaitForFences per frame (the sample's own), no queue or device idle wait,
# no vkAllocateMemory and no vkMapMemory. Usage: vkcount_test.sh ENGINE_LOOP ASSETS_DIR VKCOUNT_C
set -euo pipefail
engine=$1 assets=$2 shim=$3
source "$(dirname "$0")/vkcount_lib.sh"
for n in 4 12; do
    count_run "$out/$n.json" --backend vulkan --frames "$n" --instances 3 --resolution 96 --assets "$assets"
done
get() { count_get "$out/$1.json" "$2"; }
status=0
for call in vkQueueSubmit vkWaitForFences vkQueueWaitIdle vkDeviceWaitIdle vkAllocateMemory vkMapMemory; do
    d=$(( $(get 12 $call) - $(get 4 $call) ))
    case $call in vkQueueSubmit|vkWaitForFences) limit=8 ;; *) limit=0 ;; esac
    echo "$call: $d in frames 4..12 (at most $limit)"
    [ "$d" -le "$limit" ] || status=1
done
exit $status
