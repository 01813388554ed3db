#!/usr/bin/env bash
# out_links_test.sh VIEWER OUTDIR: links inside the viewer's --out DIR, at its frame and contact-sheet
# names, are replaced by the files the viewer writes, never written through (bvx::OutputFile).
set -u
viewer=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir/out" || exit 1
echo victim > "$dir/victim"
for f in frame_0000.png frame_0001.png contact_sheet.png .frame_0000.png.tmp; do ln -s ../victim "$dir/out/$f"; done
"$viewer" --headless --frames 2 --size 64x36 --out "$dir/out" > "$dir/log" 2>&1 || { echo "FAIL: the viewer failed"; cat "$dir/log"; exit 1; }
[ "$(cat "$dir/victim")" = victim ] || { echo "FAIL: a link in --out DIR was written through"; exit 1; }
for f in frame_0000.png frame_0001.png contact_sheet.png; do
  [ -f "$dir/out/$f" ] && [ ! -L "$dir/out/$f" ] || { echo "FAIL: $f is still a link"; exit 1; }
done
echo "ok: links in --out DIR not followed"
