#!/usr/bin/env bash
# Derives seed inputs from the shared models (never committed) into BUILD/seeds/TARGET/:
# glTF/GLB files as they are (the fuzz target loads from memory, so a .gltf's external .bin is
# refused: its JSON is still a seed), the OpenSubdiv OBJ shapes for the OBJ loader, and the same
# shapes behind the subdivision target's leading byte (scheme from the name prefix, level 1 and 2).
# Usage: fuzz/seeds.sh [BUILD]   (default build-fuzz; models from $BRICKVOX_ASSETS or ../shared/assets)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-${BRICKVOX_FUZZ_BUILD:-build-fuzz}}"
assets="${BRICKVOX_ASSETS:-../shared/assets}"
out="$build/seeds"
rm -rf "$out"
mkdir -p "$out"/{gltf,obj,subdiv_obj,build,trace}
if [ ! -d "$assets" ]; then
  echo "seeds.sh: no models at $assets; only the committed corpus is used" >&2
  exit 0
fi
find "$assets" -type f \( -name '*.glb' -o -name '*.gltf' \) -print0 | while IFS= read -r -d '' f; do
  cp "$f" "$out/gltf/$(basename "$f")"
done
find "$assets" -type f -name '*.obj' -print0 | while IFS= read -r -d '' f; do
  name="$(basename "$f")"
  cp "$f" "$out/obj/$name"
  case "$name" in
    loop*) scheme=1 ;;
    bilinear*) scheme=2 ;;
    *) scheme=0 ;;
  esac
  # Byte 0: scheme in bits 0-1, level - 1 in bit 2 (fuzz_subdiv_obj.cpp).
  for level in 0 1; do
    { printf "\\$(printf '%03o' $((scheme | level << 2)))"; cat "$f"; } > "$out/subdiv_obj/L$((level + 1))_$name"
  done
done
echo "seeds.sh: $(find "$out" -type f | wc -l) seeds from $assets in $out"
