#!/usr/bin/env bash
# One command for a machine with a GPU: names the device, runs the Vulkan test suites on it (every
# shared model and animated frames GPU = CPU, validation on), times the frame's passes (GPU
# timestamps) for the animated crowd at grids 256 and 512 and a scene of about 1M triangles, the
# public GLSL traversal's primary and shadow rays, and the viewer's passes at 1920x1080; writes
# OUT/gpu-check.json (the tools' own JSON objects, gathered) and OUT/gpu-check.md (a table).
# --small: the same steps at sizes lavapipe runs in a minute or two (CI runs it so).
#
# A bare GPU machine (a driver, nothing else) gets a bundle made here: bench/gpu-bundle.sh packs the
# binaries, their libraries, the Vulkan loader, the validation layer and the models; --bundle FILE
# unpacks and uses it. What is still missing (a driver, glibc too old, perl) is named, exit 3.
#
# Usage: bench/gpu-check.sh [--small] [--bundle FILE.tar.gz] [--build DIR] [--assets DIR] [--out DIR]
#                           [--device N|NAME] [--help]
# Exit: 0 every step passed; 1 a test or a check failed (the report says which); 2 bad usage;
#       3 something the machine lacks.
set -uo pipefail
small=0 bundle="" build=build assets=../shared/assets out=gpu-check-out device=""
usage() { sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
    case "$1" in
        --small) small=1 ;;
        --bundle) bundle=${2:?--bundle needs a file}; shift ;;
        --build) build=${2:?--build needs a folder}; shift ;;
        --assets) assets=${2:?--assets needs a folder}; shift ;;
        --out) out=${2:?--out needs a folder}; shift ;;
        --device) device=${2:?--device needs an index or a name}; shift ;;
        -h|--help) usage; exit 0 ;;
        *) echo "gpu-check: unknown option '$1' (--help lists them)"; exit 2 ;;
    esac
    shift
done
mkdir -p "$out" || { echo "gpu-check: cannot create $out"; exit 2; }
out=$(cd "$out" && pwd)
log=$out/log.txt
: > "$log"
rm -f "$out"/bench-*.json "$out"/bench-*.json.label
say() { echo "$*" | tee -a "$log"; }
lack() { say "gpu-check: missing: $*"; exit 3; }
command -v perl > /dev/null || lack "perl (Debian: perl-base), which reads the tools' JSON"

# ---- the binaries: a bundle, or a build tree
if [ -n "$bundle" ]; then
    [ -f "$bundle" ] || { echo "gpu-check: no bundle $bundle (make one with bench/gpu-bundle.sh)"; exit 2; }
    rm -rf "$out/bundle"
    case "$bundle" in
        *.xz) command -v xz > /dev/null || lack "xz (Debian: xz-utils), to unpack $bundle"; tar -C "$out" -xJf "$bundle" ;;
        *) tar -C "$out" -xzf "$bundle" ;;
    esac || { echo "gpu-check: cannot unpack $bundle"; exit 2; }
    root=$out/bundle
    tools=$root/bin tests=$root/bin
    [ "$assets" = ../shared/assets ] && assets=$root/assets
    export LD_LIBRARY_PATH="$root/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
    export VK_LAYER_PATH="$root/layers${VK_LAYER_PATH:+:$VK_LAYER_PATH}"
else
    tools=$build/tools tests=$build/tests
fi
brickvox=$tools/brickvox viewer=$tools/brickvox-viewer
[ -x "$brickvox" ] || { echo "gpu-check: $brickvox is missing: build first (bash scripts/setup.sh) or pass --bundle"; exit 2; }
[ -d "$assets" ] || { echo "gpu-check: no models folder $assets (--assets)"; exit 2; }
assets=$(cd "$assets" && pwd)
export BRICKVOX_ASSETS=$assets
[ -n "$device" ] && export BRICKVOX_DEVICE=$device
missing=$(ldd "$brickvox" "$viewer" 2>&1 | awk '/not found/ {print $1}' | sort -u | tr '\n' ' ')
[ -z "$missing" ] || lack "shared libraries $missing(make a bundle with bench/gpu-bundle.sh and pass --bundle)"
if ! "$brickvox" --help > /dev/null 2>&1; then
    lack "a runnable $brickvox: $("$brickvox" --help 2>&1 | head -1) (a glibc older than the build machine's?)"
fi
# A driver: the usual manifests, or NVIDIA's where containers mount it, or one written for libGLX_nvidia.
if [ -z "${VK_DRIVER_FILES:-}${VK_ICD_FILENAMES:-}" ]; then
    manifests=$(ls /usr/share/vulkan/icd.d/*.json /etc/vulkan/icd.d/*.json /usr/local/share/vulkan/icd.d/*.json 2>/dev/null | head -1)
    if [ -z "$manifests" ]; then
        if [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
            export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
        else
            glx=$( (ldconfig -p 2>/dev/null | awk '/libGLX_nvidia.so.0/ {print $NF; exit}'; ls /usr/lib/x86_64-linux-gnu/libGLX_nvidia.so.0 2>/dev/null) | head -1)
            [ -n "$glx" ] || lack "a Vulkan driver: no ICD manifest in /usr/share/vulkan/icd.d, /etc/vulkan/icd.d or /usr/local/nvidia, and no libGLX_nvidia.so.0"
            printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "%s", "api_version": "1.3.0"}}\n' "$glx" > "$out/nvidia_icd.json"
            export VK_DRIVER_FILES=$out/nvidia_icd.json
        fi
    fi
fi

# ---- the device
probe=$("$brickvox" voxelize --backend vulkan --resolution 16 --json 2>&1)
name=$(echo "$probe" | sed -n 's/.*"device": "\([^"]*\)".*/\1/p' | head -1)
[ -n "$name" ] || lack "a Vulkan device brickvox can use: $(echo "$probe" | tail -1)"
say "device: $name"
case "$name" in *llvmpipe*) [ $small = 1 ] || say "note: this is lavapipe (Vulkan on the CPU), not a GPU: the figures below say nothing of GPU speed" ;; esac
failed=""
json=$out/gpu-check.json
printf '{"device": "%s", "small": %s' "$name" "$([ $small = 1 ] && echo true || echo false)" > "$json"

# ---- the Vulkan suites on this device (validation on: the suites enable it and fail on any message;
# synchronization validation too, but for --small, where lavapipe would take too long)
say ""
say "## tests"
printf ', "tests": [' >> "$json"
first=1
run_suite() {  # BINARY FILTER
    local bin=$tests/$1 filter=$2 start=$SECONDS
    [ -x "$bin" ] || { say "  $1: missing"; failed+=" $1"; return; }
    CI=true BRICKVOX_TEST_SYNC_VALIDATION=$((1 - small)) "$bin" --gtest_filter="$filter" --gtest_brief=1 > "$out/$1.txt" 2>&1
    local rc=$? passed
    passed=$(sed -n 's/.*\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$out/$1.txt" | tail -1)
    say "  $1: $([ $rc = 0 ] && echo ok || echo FAILED), ${passed:-0} passed, $((SECONDS - start)) s"
    [ $rc = 0 ] || failed+=" $1"
    [ $first = 1 ] || printf ', ' >> "$json"
    first=0
    printf '{"suite": "%s", "ok": %s, "passed": %s, "seconds": %s}' "$1" "$([ $rc = 0 ] && echo true || echo false)" "${passed:-0}" "$((SECONDS - start))" >> "$json"
}
if [ $small = 1 ]; then
    run_suite test_vulkan_context '*'
    run_suite test_radix_sort '*'
    run_suite test_vulkan_record '*'
    run_suite test_vulkan_build '*CesiumMan*:*Box*'
    run_suite test_dynamic_scene '*Vulkan*'
else
    for s in test_vulkan_context test_radix_sort test_snap_vulkan test_vulkan_build test_vulkan_record test_trace_vulkan test_garbage test_stadium \
             test_dynamic_scene test_subdiv_vulkan; do
        run_suite "$s" '*'
    done
fi
printf ']' >> "$json"

# ---- the frame's passes (GPU timestamps, medians of the builds)
say ""
say "## frame passes (ms, GPU timestamps)"
printf ', "bench": [' >> "$json"
first=1
bench() {  # LABEL ARGS...
    local label=$1
    shift
    benches=$((benches + 1))
    local file=$out/bench-$benches.json
    "$brickvox" bench --assets "$assets" --backends vulkan --no-dense --json "$@" > "$file" 2> "$out/bench.err" ||
        { say "  $label: bench failed: $(tail -1 "$out/bench.err")"; failed+=" bench"; return; }
    echo "$label" > "$file.label"
    [ $first = 1 ] || printf ', ' >> "$json"
    first=0
    printf '{"label": "%s", "result": %s}' "$label" "$(cat "$file")" >> "$json"
    # The crowd's row (CesiumMan xN), then the animated frame.
    perl -ne 'while (/"scene": "[^"]*CesiumMan\.glb x(\d+)", "triangles": (\d+), "backends": \[\{[^]]*?"passes_ms": \{([^}]*)\}, "stages_total_ms": ([0-9.]+)/g) {
                  my ($n, $t, $p, $s) = ($1, $2, $3, $4); $p =~ s/"//g; $p =~ s/: /=/g;
                  printf "  %s: %d CesiumMan, %d triangles: build %.3f ms (%s)\n", $ARGV[0] // "", $n, $t, $s, $p }
              if (/"animated": \{.*?"frame_ms": ([0-9.]+)/) { printf "  animated frame (deform + build, host): %.3f ms\n", $1 }' \
        "$file" | sed "s/^  : /  $label: /" > "$out/bench.txt"
    grep -q "CesiumMan" "$out/bench.txt" || { echo "  $label: no crowd in the bench's output (CesiumMan missing from $assets?)" >> "$out/bench.txt"; failed+=" bench"; }
    tee -a "$log" < "$out/bench.txt"
}
benches=0
if [ $small = 1 ]; then
    bench "crowd at 64" --instances 2 --resolution 64 --repeat 2
else
    bench "crowd at 256" --instances 20 --resolution 256 --repeat 9
    bench "crowd at 512" --instances 20 --resolution 512 --repeat 9
    bench "1M triangles at 512" --instances 214 --resolution 512 --repeat 5
fi
printf ']' >> "$json"

# ---- rays through the public GLSL traversal (trace.comp over brickvox_trace.glsl)
say ""
say "## rays (Mrays/s, GPU time)"
size=1920x1080 repeat=5
[ $small = 1 ] && size=128x128 repeat=1
if "$brickvox" trace --backend vulkan --mode shaded --size $size --repeat $repeat --json > "$out/trace.json" 2> "$out/trace.err"; then
    perl -ne 'if (/"gpu_mrays_per_s": ([0-9.]+).*"secondary": \{"rays": (\d+), "hits": \d+, "capped": \d+, "ms": [0-9.]+, "mrays_per_s": ([0-9.]+)/) {
                  printf "  primary: %.2f Mrays/s, shadow (any hit): %.2f Mrays/s over %d rays\n", $1, $3, $2 }' "$out/trace.json" | tee -a "$log"
    printf ', "trace": %s' "$(cat "$out/trace.json")" >> "$json"
else
    say "  trace failed: $(tail -1 "$out/trace.err")"
    failed+=" trace"
fi

# ---- the viewer's passes
say ""
say "## viewer (ms per pass, GPU timestamps, last frame)"
vsize=1920x1080 frames=10
[ $small = 1 ] && vsize=320x180 frames=3
if [ -x "$viewer" ] && "$viewer" --headless --frames $frames --size $vsize --out "$out/viewer" --json > "$out/viewer.json" 2> "$out/viewer.err"; then
    perl -0ne 'my @f = /"gpu_ms": \{([^}]*)\}/g; if (@f) { my $p = $f[-1]; $p =~ s/"//g; $p =~ s/: /=/g; print "  '"$vsize"': $p\n" }' \
        "$out/viewer.json" | tee -a "$log"
    printf ', "viewer": %s' "$(cat "$out/viewer.json")" >> "$json"
else
    say "  viewer failed: $(tail -1 "$out/viewer.err" 2>/dev/null)"
    failed+=" viewer"
fi
printf ', "failed": "%s"}\n' "${failed# }" >> "$json"

# ---- the Markdown tables: the crowd's passes per run, then the log
{
    echo "# gpu-check on $name"
    echo
    perl -e 'my (@labels, %ms, @order);
        for my $f (@ARGV) {
            open(my $l, "<", "$f.label") or next; my $label = <$l>; chomp $label; push @labels, $label;
            open(my $j, "<", $f) or next; local $/; my $t = <$j>;
            next unless $t =~ /"scene": "[^"]*CesiumMan\.glb x\d+", "triangles": (\d+), "backends": \[\{[^]]*?"passes_ms": \{([^}]*)\}, "stages_total_ms": ([0-9.]+)/;
            $ms{$label}{triangles} = $1; $ms{$label}{total} = $3;
            for my $kv (split /, /, $2) { my ($k, $v) = $kv =~ /"([^"]+)": ([0-9.]+)/; push @order, $k unless grep { $_ eq $k } @order; $ms{$label}{$k} = $v }
        }
        exit unless @labels;
        print "| pass (ms) | ", join(" | ", @labels), " |\n|---|", join("|", map { "---:" } @labels), "|\n";
        print "| triangles | ", join(" | ", map { $ms{$_}{triangles} // "" } @labels), " |\n";
        for my $k (@order, "total") { printf "| %s | %s |\n", $k, join(" | ", map { defined $ms{$_}{$k} ? sprintf("%.3f", $ms{$_}{$k}) : "" } @labels) }
        print "\n";' "$out"/bench-*.json
    echo
    echo '```'
    sed -n '/^## /,$p' "$log"
    echo '```'
    echo
    echo "command: bench/gpu-check.sh $([ $small = 1 ] && echo --small)$([ -n "$bundle" ] && echo " --bundle $(basename "$bundle")")"
} > "$out/gpu-check.md"
say ""
say "wrote $json and $out/gpu-check.md"
[ -z "$failed" ] || { say "FAILED:$failed"; exit 1; }
exit 0
