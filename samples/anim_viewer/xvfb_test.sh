#!/bin/sh
# The windowed viewer under Xvfb (lavapipe on CI): a fixed number of frames with the validation
# layer on (exit 3 on any message), and a screenshot of the X display taken while it runs, which
# must not be blank. Usage: xvfb_test.sh VIEWER OUTDIR [SCENE]
set -u
viewer=$1
out=$2
scene=${3:-}
for tool in xvfb-run import identify; do
  command -v "$tool" > /dev/null || { echo "FAIL: $tool not found (apt-get install xvfb xauth imagemagick)"; exit 1; }
done
mkdir -p "$out"
rm -f "$out/screen.png" "$out/log"
xvfb-run -a -s "-screen 0 480x360x24" sh -c '
  viewer=$1; out=$2; scene=$3
  "$viewer" $scene --frames 48 --size 320x240 --vk-validation > "$out/log" 2>&1 &
  pid=$!
  i=0
  while ! grep -q "^frame 30:" "$out/log" && kill -0 $pid 2> /dev/null && [ $i -lt 1500 ]; do sleep 0.2; i=$((i + 1)); done
  import -window root "$out/screen.png"
  wait $pid
' sh "$viewer" "$out" "$scene"
rc=$?
cat "$out/log"
[ "$rc" = 0 ] || { echo "FAIL: the viewer exited with $rc"; exit 1; }
[ -f "$out/screen.png" ] || { echo "FAIL: no screenshot"; exit 1; }
sd=$(identify -format '%[fx:standard_deviation]' "$out/screen.png")
echo "screenshot $out/screen.png: standard deviation $sd"
awk -v s="$sd" 'BEGIN { exit !(s > 0.02) }' || { echo "FAIL: the screenshot is blank"; exit 1; }
# Resizing: the swapchain and the render targets are recreated while frames are in flight.
xvfb-run -a -s "-screen 0 640x480x24" "$viewer" $scene --frames 24 --size 200x150 --resize-every 5 --vk-validation > "$out/resize.log" 2>&1
rc=$?
tail -n 3 "$out/resize.log"
[ "$rc" = 0 ] || { echo "FAIL: the resizing run exited with $rc"; exit 1; }
grep -q "render size 300x112" "$out/resize.log" && grep -q "render size 200x150" "$out/resize.log" ||
  { cat "$out/resize.log"; echo "FAIL: the window was not resized"; exit 1; }
echo "ok"
