#!/usr/bin/env bash
# Packs what bench/gpu-check.sh needs on a machine that has a GPU and its driver but nothing else
# (no Vulkan loader, no build tools, none of the Debian libraries the tools link): the tools and
# the Vulkan test binaries from BUILD, every shared library they load except glibc's own (which
# the target's must provide, at least the version of this machine's), the Vulkan loader, the
# Khronos validation layer with a manifest that finds it, and the shared models. Writes OUT, a
# .tar.gz (gzip is on every Debian system, xz is not); bench/gpu-check.sh --bundle OUT unpacks it.
# Usage: bench/gpu-bundle.sh [BUILD] [OUT] [ASSETS]   (defaults: build, gpu-bundle.tar.gz, ../shared/assets)
set -euo pipefail
build=${1:-build} out=${2:-gpu-bundle.tar.gz} assets=${3:-../shared/assets}
case "${1:-}" in -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
root=$tmp/bundle
mkdir -p "$root/bin" "$root/lib" "$root/layers" "$root/assets"
bins=("$build/tools/brickvox" "$build/tools/brickvox-viewer")
for t in test_vulkan_context test_vulkan_build test_vulkan_record test_trace_vulkan test_snap_vulkan test_radix_sort test_garbage test_stadium \
         test_dynamic_scene test_subdiv_vulkan; do
    bins+=("$build/tests/$t")
done
for b in "${bins[@]}"; do
    [ -x "$b" ] || { echo "gpu-bundle: $b is missing: build first (bash scripts/setup.sh)"; exit 1; }
    cp "$b" "$root/bin/"
done
layer=$(ls /usr/lib/x86_64-linux-gnu/libVkLayer_khronos_validation.so 2>/dev/null || true)
[ -n "$layer" ] || { echo "gpu-bundle: the validation layer is missing (apt-get install vulkan-validationlayers)"; exit 1; }
# Every library the binaries and the layer load, but glibc's (the target's loader must match it).
for f in "${bins[@]}" "$layer" /usr/lib/x86_64-linux-gnu/libvulkan.so.1; do
    ldd "$f" | awk '$3 ~ /^\// {print $3}'
done | sort -u | grep -Ev '/(ld-linux|libc|libm|libdl|libpthread|librt|libresolv)\.so' | while read -r lib; do cp -L "$lib" "$root/lib/"; done
cp -L /usr/lib/x86_64-linux-gnu/libvulkan.so.1 "$layer" "$root/lib/"
sed 's|"library_path": *"[^"]*"|"library_path": "../lib/libVkLayer_khronos_validation.so"|' \
    /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json > "$root/layers/VkLayer_khronos_validation.json"
cp -r "$assets"/. "$root/assets/"
tar -C "$tmp" -czf "$out.part" bundle
mv "$out.part" "$out"
echo "gpu-bundle: $out, $(du -h "$out" | cut -f1) ($(du -sh "$root" | cut -f1) unpacked, ${#bins[@]} binaries, $(ls "$root/lib" | wc -l) libraries)"
