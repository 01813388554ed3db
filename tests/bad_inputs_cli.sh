#!/bin/sh
# bad_inputs_cli.sh BRICKVOX ASSETS WORKDIR [--table]: every row is one bad command-line value or
# malformed file given to `brickvox voxelize | trace | bench`. Each must exit with status 2 (not 0,
# not 1, not a signal), within a time limit (no hang), with exactly one line on stderr that matches
# the row's pattern (it names the option or file and the problem). The README's "Bad input" table
# is this list: `--table` prints it as Markdown from the same rows.
# Malformed files are made here, in WORKDIR (nothing binary is committed). Needs the shared
# assets; without them the script skips, except under CI=true, where that fails.
set -u
bvx=$1 assets=$2 dir=$3 table=${4:-}
case $bvx in /*) ;; *) bvx=$(pwd)/$bvx ;; esac
case $dir in /*) ;; *) dir=$(pwd)/$dir ;; esac
cesium=$assets/gltf/CesiumMan/CesiumMan.glb
pawn=$assets/opensubdiv/catmark_pawn.obj
if [ ! -f "$cesium" ] || [ ! -f "$pawn" ]; then
    if [ "${CI:-}" = true ]; then echo "FAIL: assets missing under $assets (CI=true)"; exit 1; fi
    echo "SKIP: assets missing under $assets"; exit 0
fi
rm -rf "$dir" && mkdir -p "$dir" || exit 1
cd "$dir" || exit 1

# gltf FILE HEX*9: a one-triangle glTF whose 9 vertex coordinates are the given float32 bit
# patterns (big-endian hex), its buffer a base64 data URI.
gltf() {
    out=$1
    shift
    esc=""
    for w in "$@"; do
        for k in 7 5 3 1; do esc="$esc\\$(printf '%03o' "0x$(printf '%s' "$w" | cut -c"$k"-$((k + 1)))")"; done
    done
    b64=$(printf "$esc" | base64 | tr -d '\n')
    printf '%s\n' '{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"scene":0,"nodes":[{"mesh":0}],' \
        '"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],' \
        '"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],' \
        '"bufferViews":[{"buffer":0,"byteLength":36}],' \
        "\"buffers\":[{\"byteLength\":36,\"uri\":\"data:application/octet-stream;base64,$b64\"}]}" > "$out"
}
Z=00000000 ONE=3f800000
gltf nan.gltf $Z $Z $Z 7fc00000 $Z $Z $Z $ONE $Z      # vertex 1: x = NaN
gltf inf.gltf $Z $Z $Z 7f800000 $Z $Z $Z $ONE $Z      # vertex 1: x = +inf
gltf huge.gltf $Z $Z $Z 7f7fffff $Z $Z $Z $ONE $Z     # vertex 1: x = FLT_MAX
gltf tiny.gltf $Z $Z $Z 3727c5ac $Z $Z $Z 3727c5ac $Z # a triangle 10 micrometres across
head -c 100 "$cesium" > truncated.glb
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n' > badindex.obj
printf 'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n' > nan.obj
printf 'v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n' > point.obj # one triangle without area: no ray hits it
printf 'v 1e38 1e38 1e38\nv 1e38 1.1e38 1e38\nv 1e38 1e38 1.1e38\nf 1 2 3\n' > far.obj
printf 'BVXR' > short.bin
printf 'BVXR\001\000\000\000\000\000\000\000\000\000\000\000' > norays.bin # a well-formed ray file of 0 rays
# ref FILE URI [BYTELENGTH]: the one-triangle glTF with its buffer in an external file URI.
ref() {
    printf '%s\n' '{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"scene":0,"nodes":[{"mesh":0}],' \
        '"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],' \
        '"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],' \
        '"bufferViews":[{"buffer":0,"byteLength":36}],' \
        "\"buffers\":[{\"byteLength\":${3:-36},\"uri\":\"$2\"}]}" > "$1"
}
mkfifo buf.fifo || exit 1
mkdir buf.dir || exit 1
truncate -s 2G buf.huge || exit 1 # sparse: 2 GB that a reader would have to read whole
head -c 20 /dev/zero > buf.short
truncate -s 5G big.gltf || exit 1 # sparse: over the 4 GiB a model may have, refused before it is read
ref fifo-buffer.gltf buf.fifo
ref dir-buffer.gltf buf.dir
ref huge-buffer.gltf buf.huge
ref short-buffer.gltf buf.short
mkfifo fifo out.vdb.tmp || exit 1
mkdir adir || exit 1
ln -s /dev/null devnull # a link to a device: replacing it must be refused (the link is what would go)

# A good ray file for the --hits rows, and a model to name as an output.
"$bvx" trace --size 8x8 --write-rays rays.bin > /dev/null 2>&1 || { echo "FAIL: cannot write a ray file"; exit 1; }
cp "$assets/gltf/Box/Box.glb" box.glb || exit 1

fails=0 rows=0
[ "$table" = --table ] && printf '| input | command | what it gets |\n|---|---|---|\n'
# row INPUT PATTERN ARGS...: brickvox ARGS must exit 2 with one stderr line matching PATTERN.
row() {
    what=$1 re=$2
    shift 2
    rows=$((rows + 1))
    timeout 120 "$bvx" "$@" > out.txt 2> err.txt < /dev/null
    rc=$?
    msg=$(cat err.txt)
    lines=$(wc -l < err.txt)
    shown=brickvox
    for a in "$@"; do [ -n "$a" ] && shown="$shown $a" || shown="$shown ''"; done
    shown=$(printf '%s' "$shown" | sed "s#$assets#ASSETS#g; s#$dir/##g")
    if [ "$table" = --table ]; then
        printf '| %s | `%s` | %s: `%s` |\n' "$what" "$shown" "$rc" "$(printf '%s' "$msg" | sed "s#$assets#ASSETS#g; s#$dir/##g; s#|#\\\\|#g")"
        return
    fi
    if [ "$rc" -ne 2 ]; then
        echo "FAIL [$what] $shown: exit $rc, expected 2: $msg"
        fails=$((fails + 1))
    elif [ "$lines" -ne 1 ]; then
        echo "FAIL [$what] $shown: $lines lines on stderr, expected 1: $msg"
        fails=$((fails + 1))
    elif ! printf '%s' "$msg" | grep -E -q -- "$re"; then
        echo "FAIL [$what] $shown: message does not match /$re/: $msg"
        fails=$((fails + 1))
    else
        echo "ok [$what] $msg"
    fi
}

# Numbers out of range, malformed, negative where unsigned, beyond 64 bits.
row "resolution 0" "resolution 0 is out of range: it must be 4\.\.2048" voxelize --resolution 0
row "resolution beyond 64 bits" "resolution 99999999999999999999999 is out of range: it must be 4\.\.2048" voxelize --resolution 99999999999999999999999
row "resolution not a number" "--resolution expects a non-negative integer, got 'abc'" voxelize --resolution abc
row "negative thread count" "--threads expects a non-negative integer, got '-1'" voxelize --threads -1
row "huge thread count" "--threads must be 0\.\.1024, got 99999999" voxelize --threads 99999999
row "trace thread count beyond 64 bits" "--threads must be 0\.\.1024, got 99999999999999999999" trace --threads 99999999999999999999
row "memory budget 0" "--memory 0 is out of range: it must be 1\.\.16777216 MB" voxelize --memory 0
row "memory budget beyond 64 bits" "--memory 99999999999999999999 is out of range \(more than 18446744073709551615\)" voxelize --memory 99999999999999999999
row "memory budget above the machine's" "--memory 16777216 MB is more than this machine's [0-9]+ MiB of memory" voxelize --memory 16777216
row "grid with 6 numbers" "--grid expects X,Y,Z,S,NX,NY,NZ \(7 finite numbers\)" voxelize --grid 0,0,0,1,4,4
row "grid with a fractional cell count" "--grid cell counts NX,NY,NZ must be whole numbers 1\.\.16384" voxelize --grid 0,0,0,1,4.5,4,4
row "grid with a NaN origin" "--grid expects X,Y,Z,S,NX,NY,NZ \(7 finite numbers\), got 'nan" voxelize --grid nan,0,0,1,4,4,4
row "grid cell size 1e-30" "--grid: grid: cellSize .* is too small \(at least 2\^-38\)" voxelize --grid 0,0,0,1e-30,4,4,4
row "negative cell size" "--cell-size expects a positive cell size, got '-1'" voxelize --cell-size -1
row "cell size 1e-30" "--cell-size 1e-30 is out of range: it must be 2\^-38\.\.2\^62" voxelize --cell-size 1e-30
row "NaN time" "--time expects seconds \(a finite number\), got 'nan'" voxelize "$cesium" --time nan
row "time beyond double range" "--time expects seconds \(a finite number\), got '1e400'" voxelize "$cesium" --time 1e400
row "trace time beyond float range" "--time expects seconds \(a finite number within float range\), got '1e300'" trace "$cesium" --time 1e300
row "frames with step 0" "--frames STEP must be > 0" voxelize "$cesium" --frames 0:1:0
row "frames whose step does not advance A" "--frames STEP 1 does not advance A 1e\+17" voxelize "$cesium" --frames 1e17:1.0000000000000001e17:1
row "frames: 10^12 frames" "--frames 0:1e9:0.001 gives 1000000000001 frames, more than the limit of 100000" voxelize "$cesium" --frames 0:1e9:0.001
row "frames spanning the double range" "--frames -1e308:1e308:1 gives [0-9]+ frames, more than the limit of 100000" voxelize "$cesium" --frames -1e308:1e308:1
row "frames with B < A" "--frames needs A <= B" voxelize "$cesium" --frames 1:0:0.5
row "frames with two numbers" "--frames expects A:B:STEP \(3 finite numbers\)" voxelize "$cesium" --frames 0:1
row "animation index beyond 64 bits" "CesiumMan.glb: --animation 99999999999999999999: no animation with that index \(the file has 1\)" voxelize "$cesium" --animation 99999999999999999999
row "unknown animation name" "CesiumMan.glb: no animation named 'nosuch'" voxelize "$cesium" --animation nosuch
row "instances near the maximum" "--instances 9000 x 4672 triangles = 42048000 triangles, more than the 16777216 a frame may have \(--instances at most 3591" voxelize "$cesium" --instances 9000
row "instances 0" "--instances must be 1\.\.10000, got 0" voxelize "$cesium" --instances 0
row "subdivision level 50" "--subdiv must be 1\.\.4, got 50" voxelize "$pawn" --subdiv 50 --time 0
row "unknown backend" "unknown backend 'gpu' \(cpu or vulkan\)" voxelize --backend gpu
row "device index beyond 64 bits" "--device index 99999999999999999999 is out of range \(0\.\.65535\)" voxelize --backend vulkan --device 99999999999999999999
row "unknown option" "unknown option --frobnicate" voxelize --frobnicate
row "option without its value" "option --resolution needs a value" voxelize --resolution
row "two scenes" "expected at most one SCENE, got 2" voxelize a.glb b.glb
row "empty scene name" "SCENE is an empty file name" voxelize ""
# Malformed and unusual input files.
row "missing file" "/nonexistent/model.glb: file not found" voxelize /nonexistent/model.glb
row "truncated .glb" "truncated.glb: Invalid glTF binary" voxelize "$dir/truncated.glb"
row "NaN vertex (static)" "nan.gltf: mesh 'mesh0' primitive 0: vertex 1 has a non-finite world position" voxelize "$dir/nan.gltf"
row "NaN vertex with --time" "nan.gltf: mesh 'mesh0#0': vertex 1 has a non-finite position" voxelize "$dir/nan.gltf" --time 0.5
row "infinite vertex with --time (trace)" "inf.gltf: mesh 'mesh0#0': vertex 1 has a non-finite position" trace "$dir/inf.gltf" --time 0.5 --size 8x8
row "FLT_MAX vertex with --time" "huge.gltf: build failed at t=0.5: automatic grid: no grid can hold the scene \(bounds \(0, 0, 0\) to \(3.40282e\+38, 1, 0\)\).*coordinates within \+-2\^92" voxelize "$dir/huge.gltf" --time 0.5
row "OBJ vertices near 1e38 (no grid holds them)" "far.obj: build failed: automatic grid: no grid can hold the scene \(bounds \(1e\+38, 1e\+38, 1e\+38\) to \(1e\+38, 1.1e\+38, 1.1e\+38\)\)" voxelize "$dir/far.obj"
row "OBJ vertices near 1e38 on the GPU" "far.obj: build failed: automatic grid: no grid can hold the scene \(bounds \(1e\+38, 1e\+38, 1e\+38\) to \(1e\+38, 1.1e\+38, 1.1e\+38\)\)" voxelize "$dir/far.obj" --backend vulkan
row "OBJ vertices near 1e38, fitted grid" "far.obj: build failed: scene bounds are too large for a fitted grid: an extent of 1e\+37 needs cells of" trace "$dir/far.obj" --size 8x8
row "FLT_MAX vertex, fitted grid" "huge.gltf: build failed: scene bounds are too large for a fitted grid" trace "$dir/huge.gltf" --size 8x8
row "FLT_MAX vertex, 2 instances" "huge.gltf: --instances 2: the model's extent 3.40282e\+38 is too large to place the copies side by side" voxelize "$dir/huge.gltf" --instances 2
row "OBJ face index out of range" "badindex.obj:4: face index 99 out of range" voxelize "$dir/badindex.obj"
row "OBJ NaN coordinate" "nan.obj:2: non-finite number 'nan'" voxelize "$dir/nan.obj"
row "scene is a FIFO (would block)" "fifo: is a FIFO, not a regular file" voxelize "$dir/fifo"
row "scene is a device (never ends)" "/dev/zero: is a character device, not a regular file" voxelize /dev/zero
row "scene is a directory" "adir: is a directory, not a regular file" trace "$dir/adir"
row "ray file of 4 bytes" "short.bin: truncated header \(4 bytes" trace --rays "$dir/short.bin" --hits "$dir/h.bin"
row "ray file is a FIFO" "fifo: is a FIFO, not a regular file" trace --rays "$dir/fifo" --hits "$dir/h.bin"
# Exit 0 means something was built or compared: an empty grid, a validation or benchmark of nothing.
row "voxelize --validate on an empty grid" "CesiumMan.glb: --validate: nothing to compare: the grid holds no occupied sub-cell \(4672 triangles accepted, 4672 wholly outside the grid" voxelize "$cesium" --grid 100,100,100,1,4,4,4 --validate
row "voxelize with every triangle outside the grid" "CesiumMan.glb: nothing was built: the grid holds no occupied sub-cell" voxelize "$cesium" --grid 100,100,100,1,4,4,4
row "voxelize --frames, every frame empty" "nothing was built: the grid holds no occupied sub-cell in any of the 3 frames" voxelize "$cesium" --grid 100,100,100,1,4,4,4 --frames 0:1:0.5
row "ray file of 0 rays (nothing to trace)" "norays.bin: the ray file holds 0 rays: nothing to trace" trace --rays "$dir/norays.bin" --hits "$dir/h.bin" --check
row "bench of a scene no ray hits (no shadow rays to time)" "nothing to compare: 3072 primary rays, 0 shadow and 0 AO rays .*no time or ratio of rays never traced is reported" bench --scene "$dir/point.obj" --resolution 128 --repeat 1 --size 64x48 --no-openvdb
# Files a glTF refers to: the model file's checks, before anything is read or allocated.
row "glTF model file of 5 GB" "big.gltf: larger than 4 GiB \(5368709120 bytes\)" voxelize "$dir/big.gltf"
row "glTF buffer URI names a FIFO (would block)" "fifo-buffer.gltf: buffer 0 \(uri 'buf.fifo'\): is a FIFO, not a regular file" voxelize "$dir/fifo-buffer.gltf"
row "glTF buffer URI names a directory" "dir-buffer.gltf: buffer 0 \(uri 'buf.dir'\): is a directory, not a regular file" voxelize "$dir/dir-buffer.gltf"
row "glTF buffer of 36 bytes whose URI names a 2 GB file" "huge-buffer.gltf: buffer 0 \(uri 'buf.huge'\): the file is 2147483648 bytes, but the buffer's byteLength is 36" voxelize "$dir/huge-buffer.gltf"
row "glTF buffer file shorter than its byteLength" "short-buffer.gltf: buffer 0 \(uri 'buf.short'\): the file is 20 bytes, but the buffer's byteLength is 36" trace "$dir/short-buffer.gltf" --size 8x8
# Outputs that are not regular files: refused before anything is built, nothing replaced.
row "--out a link to /dev/null" "--out .*devnull: is a character device; only a regular file is replaced" voxelize --out "$dir/devnull"
row "--out a FIFO" "--out .*fifo: is a FIFO; only a regular file is replaced" trace --out "$dir/fifo"
row "--out a directory" "--out .*adir: is a directory; only a regular file is replaced" voxelize --out "$dir/adir"
row "--out that is the SCENE" "--out .*box.glb: is the same file as SCENE .*box.glb; refusing to replace it" voxelize "$dir/box.glb" --out "$dir/box.glb"
row "--hits that is the --rays file" "--hits .*rays.bin: is the same file as --rays .*rays.bin; refusing to replace it" trace --rays "$dir/rays.bin" --hits "$dir/rays.bin"
row "--out in a missing directory" "--out /nonexistent-dir/x.vdb: directory /nonexistent-dir does not exist" voxelize --out /nonexistent-dir/x.vdb
row "--hits a directory" "--hits .*adir: is a directory; only a regular file is replaced" trace --rays "$dir/rays.bin" --hits "$dir/adir"
row "--write-rays a link to /dev/null" "--write-rays .*devnull: is a character device" trace --write-rays "$dir/devnull"
row "export of a model 10 micrometres across" "--out .*x.vdb: the sub-cell size .* is below the smallest voxel an OpenVDB file takes \(1.4422e-05" voxelize "$dir/tiny.gltf" --out "$dir/x.vdb"
# trace's picture and camera.
row "size at the old documented maximum" "--size 16384x16384 is 268435456 pixels, more than the limit of 16777216" trace --size 16384x16384
row "size 0 wide" "--size expects WxH with 1\.\.16384 pixels each, got '0x10'" trace --size 0x10
row "size with one number" "--size expects WxH \(two whole numbers\), got '64'" trace --size 64
row "camera eye = target" "--camera: the eye and the target must be apart" trace --camera 0,0,0,0,0,0,0,1,0,50
row "camera up along the view" "--camera: the up vector must be nonzero and not along the view direction" trace --camera 0,0,5,0,0,0,0,0,1,50
row "camera field of view 180" "--camera: the field of view must be between 0 and 180 degrees, got 180" trace --camera 0,0,5,0,0,0,0,1,0,180
row "camera with 9 numbers" "--camera expects ex,ey,ez,tx,ty,tz,ux,uy,uz,fov \(10 finite numbers\)" trace --camera 0,0,5,0,0,0,0,1,0
row "max steps beyond 32 bits" "--max-steps must be 0\.\.4294967295, got 4294967296" trace --max-steps 4294967296
row "ao rays 0" "--ao-rays must be 1\.\.1024, got 0" trace --ao-rays 0
row "trace repeat 101" "--repeat must be 1\.\.100, got 101" trace --repeat 101
row "17 billion AO rays" "--mode ao: 4096x4096 pixels x --ao-rays 1024 = 17179869184 rays, more than the limit of 268435456" trace --size 4096x4096 --mode ao --ao-rays 1024
row "unknown mode" "unknown mode 'x' \(normals, shaded, ao or heat\)" trace --mode x
# bench.
row "bench resolution 3" "--resolution must be 4\.\.2048, got 3" bench --resolution 3
row "bench crowd of 1001" "--instances must be 0\.\.1000, got 1001" bench --instances 1001
row "bench repeat 0" "--repeat must be 1\.\.100, got 0" bench --repeat 0
row "bench unknown backend" "--backends takes cpu and vulkan, comma-separated; got 'gpu'" bench --backends gpu
row "bench empty backend list" "--backends takes cpu and vulkan, comma-separated; got ''" bench --backends ""
row "bench where every build fails" "1 of 1 builds failed: .*huge.gltf \(cpu\): scene bounds are too large" bench "$dir/huge.gltf" --backends cpu --repeat 1
row "bench device index beyond 64 bits" "--device index 99999999999 is out of range \(0\.\.65535\)" bench --device 99999999999
row "bench --scene at its documented size maximum" "--size 8192x8192 with --ao 4 makes up to 402653184 rays \(W\*H\*\(2\+ao\)\), more than the limit of 67108864" bench --scene builtin --size 8192x8192
row "bench --scene FIFO" "fifo: is a FIFO, not a regular file" bench --scene "$dir/fifo"
row "bench --plot a FIFO" "--plot .*fifo: is a FIFO, not a directory" bench --scene builtin --plot "$dir/fifo"

[ "$table" = --table ] && exit 0
# Nothing refused was replaced.
[ -L devnull ] && [ -c devnull ] || { echo "FAIL: the link to /dev/null was replaced"; fails=$((fails + 1)); }
[ -p fifo ] && [ -p out.vdb.tmp ] || { echo "FAIL: the FIFO was replaced"; fails=$((fails + 1)); }
[ -d adir ] || { echo "FAIL: the directory was replaced"; fails=$((fails + 1)); }
[ ! -e x.vdb ] || { echo "FAIL: x.vdb was written"; fails=$((fails + 1)); }
# A buffer URI naming a 2 GB file or a FIFO, and a 5 GB model, are refused at once, not read (10 s and 2 GB) or waited on.
for m in huge-buffer fifo-buffer big; do
    t0=$(date +%s%N)
    timeout 5 "$bvx" voxelize "$dir/$m.gltf" > /dev/null 2>&1
    ms=$((($(date +%s%N) - t0) / 1000000))
    if [ "$ms" -lt 1000 ]; then echo "ok [$m.gltf refused in $ms ms]"; else echo "FAIL: $m.gltf took $ms ms"; fails=$((fails + 1)); fi
done
# The model 10 micrometres across validates (below OpenVDB's smallest voxel, so validated scaled by a power of two).
if "$bvx" voxelize "$dir/tiny.gltf" --validate 2>&1 | grep -q "validation passed: missed 0, spurious 0"; then
    echo "ok [tiny model validates]"
else
    echo "FAIL: the model 10 micrometres across does not validate"
    fails=$((fails + 1))
fi
if [ "$fails" -ne 0 ]; then
    echo "FAIL: $fails of $rows bad inputs"
    exit 1
fi
echo "ok: $rows bad inputs, each exit 2 with one line naming the problem"
