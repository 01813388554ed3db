#!/usr/bin/env bash
# Counts engine_loop's host-side Vulkan calls from outside the process with the LD_PRELOAD shim
# ../shared/tools/vkcount.c, for 4 and for 12 frames, and checks the 8 frames between: at most one
# vkQueueSubmit and one vkWaitForFences per frame (the sample's own), no queue or device idle wait,
# no vkAllocateMemory and no vkMapMemory. Usage: vkcount_test.sh ENGINE_LOOP ASSETS_DIR VKCOUNT_C
set -euo pipefail
engine=$1 assets=$2 shim=$3
if [ ! -f "$shim" ]; then
    echo "missing $shim"
    [ "${CI:-}" = true ] && exit 1
    exit 77  # skipped outside CI
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cc -O2 -shared -fPIC -o "$out/vkcount.so" "$shim" -ldl
# A sanitizer build (BRICKVOX_SANITIZE) links the ASan/TSan runtime dynamically, and it must come
# first among the loaded libraries: preload it ahead of the shim.
runtime=$(ldd "$engine" | awk '/lib[at]san\.so/ {print $3; exit}')
for n in 4 12; do
    VKCOUNT_OUT="$out/$n.json" LD_PRELOAD="${runtime:+$runtime:}$out/vkcount.so" "$engine" --backend vulkan --frames "$n" --instances 3 \
        --resolution 96 --assets "$assets" > "$out/$n.log"
done
get() { sed -n "s/.*\"$2\": \([0-9]*\).*/\1/p" "$out/$1.json" | head -1; }
status=0
for call in vkQueueSubmit vkWaitForFences vkQueueWaitIdle vkDeviceWaitIdle vkAllocateMemory vkMapMemory; do
    d=$(( $(get 12 $call) - $(get 4 $call) ))
    case $call in vkQueueSubmit|vkWaitForFences) limit=8 ;; *) limit=0 ;; esac
    echo "$call: $d in frames 4..12 (at most $limit)"
    [ "$d" -le "$limit" ] || status=1
done
exit $status
