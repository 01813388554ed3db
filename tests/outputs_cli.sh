#!/usr/bin/env bash
# outputs_cli.sh BRICKVOX ASSETS WORKDIR: the output discipline (bvx::OutputFile) from outside.
# - A full disk (ulimit -f with SIGXFSZ ignored) during each writer (PNG, .vdb, ray file, hit file,
#   charts) exits non-zero, leaves its previous output byte-identical and no temporary behind.
# - Links at the old fixed temporary names are not written through; a link at the target is
#   replaced by the file, not followed.
# - An output that is the run's input, or another output of the run, is refused (exit 2).
set -u
bvx=$1
assets=$2
dir=$3
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir" || exit 1
fails=0
fail() {
  echo "FAIL: $*"
  fails=$((fails + 1))
}
model="$assets/gltf/Box/Box.glb"
[ -f "$model" ] || { echo "FAIL: $model missing"; exit 1; }

# The previous outputs, kept as references.
"$bvx" trace "$model" --size 48x48 --out pic.png > /dev/null 2>&1 || fail "first trace --out"
"$bvx" voxelize "$model" --resolution 32 --out occ.vdb > /dev/null 2>&1 || fail "first voxelize --out"
"$bvx" trace "$model" --size 48x48 --write-rays rays.bin > /dev/null 2>&1 || fail "first --write-rays"
"$bvx" trace "$model" --rays rays.bin --hits hits.bin > /dev/null 2>&1 || fail "first --hits"
for f in pic.png occ.vdb rays.bin hits.bin; do cp "$f" "ref.$f"; done

# Each writer with at most 1 KiB per file: the write fails (EFBIG), the previous file stays.
full() { (trap '' XFSZ; ulimit -f 1; "$@"); }
check_full() {
  f=$1
  shift
  out=$(full "$bvx" "$@" 2>&1)
  rc=$?
  [ "$rc" -ne 0 ] || fail "$f: exit 0 with a full disk"
  cmp -s "$f" "ref.$f" || fail "$f: changed by the failed run"
  case "$f" in *.vdb) ;; *) echo "$out" | grep -q "File too large" || fail "$f: the reason is not named: $out" ;; esac
  [ -z "$(ls -A | grep '\.tmp$')" ] || fail "$f: a temporary was left: $(ls -A | grep '\.tmp$')"
}
check_full pic.png trace "$model" --size 256x256 --out pic.png
check_full occ.vdb voxelize "$model" --resolution 256 --out occ.vdb
check_full rays.bin trace "$model" --size 256x256 --write-rays rays.bin
cp ref.rays.bin big-rays.bin
check_full hits.bin trace "$model" --rays big-rays.bin --hits hits.bin
mkdir -p plots
"$bvx" bench --scene builtin --resolution 128 --repeat 1 --size 64x48 --no-openvdb --plot plots > /dev/null 2>&1 || true
first=$(ls plots | head -1)
if [ -n "$first" ]; then
  cp "plots/$first" "ref.$first"
  (trap '' XFSZ; ulimit -f 1; "$bvx" bench --scene builtin --resolution 128 --repeat 1 --size 64x48 --no-openvdb --plot plots > /dev/null 2>&1)
  cmp -s "plots/$first" "ref.$first" || fail "plots/$first: changed by the failed run"
  [ -z "$(ls -A plots | grep '\.tmp$')" ] || fail "plots: a temporary was left"
fi

# Links at the old fixed temporary names and at the target.
echo victim > victim
ln -s victim .pic.png.tmp
ln -s victim pic.png.tmp
ln -s victim occ.vdb.tmp
"$bvx" trace "$model" --size 32x32 --out pic.png > /dev/null 2>&1 || fail "trace --out with links beside it"
"$bvx" voxelize "$model" --resolution 32 --out occ.vdb > /dev/null 2>&1 || fail "voxelize --out with links beside it"
[ "$(cat victim)" = victim ] || fail "a link at a temporary name was written through"
ln -s victim link.png
"$bvx" trace "$model" --size 32x32 --out link.png > /dev/null 2>&1 || fail "trace --out a link"
[ "$(cat victim)" = victim ] || fail "the link at the target was written through"
[ -f link.png ] && [ ! -L link.png ] || fail "the link at the target was not replaced by the file"

# Outputs that are inputs or each other.
refuse() {
  what=$1
  shift
  out=$("$bvx" "$@" 2>&1)
  rc=$?
  [ "$rc" -eq 2 ] && echo "$out" | grep -q "is the same file as" || fail "$what: not refused (exit $rc): $out"
}
cp "$model" model.glb
cp model.glb model-before.glb
refuse "voxelize --out the SCENE" voxelize model.glb --out model.glb
refuse "trace --out the SCENE" trace model.glb --out ./model.glb
refuse "--hits the --rays file" trace --rays rays.bin --hits rays.bin
refuse "--write-rays the --out file" trace model.glb --out same.png --write-rays same.png
ln -s rays.bin rays-link.bin
refuse "--hits a link to the --rays file" trace --rays rays-link.bin --hits rays.bin
cmp -s model.glb model-before.glb || fail "the input was replaced"

# A report to a full stdout (/dev/full) is an error, not a success with half a report.
out=$("$bvx" voxelize "$model" --resolution 32 --json 2>&1 > /dev/full)
rc=$?
[ "$rc" -ne 0 ] && echo "$out" | grep -q "cannot write to standard output: No space left on device" || fail "stdout to /dev/full: exit $rc: $out"

if [ "$fails" -eq 0 ]; then echo "ok: outputs"; else echo "FAIL: $fails output checks"; exit 1; fi
