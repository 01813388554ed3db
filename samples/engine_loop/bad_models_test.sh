#!/bin/sh
# bad_models_test.sh ENGINE_LOOP ASSETS DIR: a character model engine_loop cannot animate (no
# animation, no mesh, not skinned, a buffer that is a FIFO) gets exit 2 and one line naming the file
# and the problem, within seconds: no crash, no hang.
set -u
bin=$1 assets=$2 dir=$3
. "$(dirname "$0")/../../tests/synth_models.sh"
rm -rf "$dir" && mkdir -p "$dir" && synth_models "$dir" || exit 1
fails=0
check() {  # check MODEL 'EXPECTED SUBSTRING'
    timeout 60 "$bin" --backend cpu --frames 2 --instances 2 --crowd-only --character "$1" > "$dir/out.txt" 2> "$dir/err.txt"
    rc=$? msg=$(cat "$dir/err.txt")
    case $msg in
        *"$2"*) [ "$rc" = 2 ] && [ "$(wc -l < "$dir/err.txt")" = 1 ] && { echo "ok: $msg"; return; } ;;
    esac
    echo "FAIL: engine_loop --character $1 -> rc $rc: $msg (expected rc 2 and '$2')"
    fails=$((fails + 1))
}
check "$dir/noanim.gltf" "noanim.gltf: no animation (the crowd plays animation 0)"
check "$dir/nomesh.gltf" "nomesh.gltf: no triangle mesh to animate"
check "$dir/empty.gltf" "empty.gltf: no triangle mesh to animate"
check "$dir/fifo-buffer.gltf" "fifo-buffer.gltf: buffer 0 (uri 'buf.fifo'): is a FIFO, not a regular file"
check "$dir/missing.glb" "missing.glb: file not found"
if [ -f "$assets/gltf/BoxAnimated/BoxAnimated.glb" ]; then
    check "$assets/gltf/BoxAnimated/BoxAnimated.glb" "is not skinned (the crowd is skinned characters)"
fi
[ "$fails" = 0 ] && echo "all bad character models refused"
exit "$fails"
