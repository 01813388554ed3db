#!/bin/sh
# bad_models_test.sh VIEWER DIR: models the headless viewer must refuse with exit 2 and a line
# naming the file and the problem, within seconds (a buffer URI naming a FIFO, a directory or a
# 2 GB file; no mesh), and a model without animation, which it shows still (exit 0).
set -u
bin=$1 dir=$2
. "$(dirname "$0")/../../tests/synth_models.sh"
rm -rf "$dir" && mkdir -p "$dir" && synth_models "$dir" || exit 1
fails=0
check() {  # check RC MODEL 'EXPECTED SUBSTRING'
    t0=$(date +%s)
    timeout 120 "$bin" "$dir/$2" --headless --frames 1 --size 64x36 --out "$dir/out-$2" > "$dir/out.txt" 2>&1
    rc=$? msg=$(cat "$dir/out.txt") secs=$(($(date +%s) - t0))
    case $msg in
        *"$3"*) [ "$rc" = "$1" ] && { echo "ok ($secs s): $2: rc $rc: $3"; return; } ;;
    esac
    echo "FAIL: brickvox-viewer $2 -> rc $rc: $msg (expected rc $1 and '$3')"
    fails=$((fails + 1))
}
check 2 fifo-buffer.gltf "fifo-buffer.gltf: buffer 0 (uri 'buf.fifo'): is a FIFO, not a regular file"
check 2 dir-buffer.gltf "dir-buffer.gltf: buffer 0 (uri 'buf.dir'): is a directory, not a regular file"
check 2 huge-buffer.gltf "huge-buffer.gltf: buffer 0 (uri 'buf.huge'): the file is 2147483648 bytes, but the buffer's byteLength is 36"
check 2 nomesh.gltf "nomesh.gltf: no triangles to show"
check 2 empty.gltf "empty.gltf: no triangles to show"
check 0 noanim.gltf "contact sheet"
[ "$fails" = 0 ] && echo "all bad models handled"
exit "$fails"
