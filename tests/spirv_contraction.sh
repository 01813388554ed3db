#!/usr/bin/env bash
# SPIR-V contraction check: GPU = CPU bit for bit needs the GPU to round every float operation as
# the CPU does, and drivers fuse a*b+c into one FMA (one rounding) unless the SPIR-V forbids it
# (NoContraction, from `precise` in GLSL). This finds, in every shader embedded by the build
# (the *_spv.h headers in the given folders), each float multiply whose result feeds an add or a
# subtract, directly or through composite construct / extract / shuffle / copy, where neither the
# multiply nor the add carries NoContraction. The SPIR-V is first fully inlined (spirv-opt), so a
# multiply in a helper function is paired with the add it feeds in its caller.
# Usage: spirv_contraction.sh DIR...         exit 0: no unprotected pair; 1: some (listed)
#        spirv_contraction.sh --self-test GLSLANG_VALIDATOR SHADERS_DIR
#               compiles setup_clip.comp as shipped and with `precise` dropped from the snap's exact
#               product, and checks that the check passes the first and fails the second.
set -euo pipefail
for tool in spirv-opt spirv-dis perl; do
    command -v "$tool" > /dev/null || { echo "spirv_contraction: $tool is missing (apt-get install spirv-tools perl)"; exit 2; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Unprotected pairs in one SPIR-V binary, one line each, on stdout.
check_spv() {
    spirv-opt --scalar-block-layout --merge-return --inline-entry-points-exhaustive --eliminate-dead-functions --ssa-rewrite \
        "$1" -o "$tmp/opt.spv"
    spirv-dis --raw-id --no-color "$tmp/opt.spv" | awk '
        /OpDecorate %[0-9]+ NoContraction/ { nc[$2] = 1; next }
        /^ *%[0-9]+ = Op/ {
            id = $1; op = $3
            if (op ~ /^Op(FMul|VectorTimesScalar|MatrixTimesScalar|VectorTimesMatrix|MatrixTimesVector|MatrixTimesMatrix)$/) {
                if (!(id in nc)) mul[id] = op
                next
            }
            if (op ~ /^Op(CompositeExtract|CompositeConstruct|CopyObject|VectorShuffle)$/) {
                for (i = 5; i <= NF; ++i) if ($i in mul) { mul[id] = mul[$i]; break }
                next
            }
            if (op ~ /^Op(FAdd|FSub)$/ && !(id in nc)) {
                for (i = 5; i <= NF; ++i) if ($i in mul) { print "  " mul[$i] " " $i " -> " op " " id; bad++ }
            }
        }
        END { exit bad > 0 }'
}

# The words of a glslangValidator --vn header as a SPIR-V binary.
header_to_spv() { perl -ne 'push @w, map { hex } /0x([0-9a-fA-F]{8})/g; END { print pack("V*", @w) }' "$1" > "$2"; }

if [ "${1:-}" = "--self-test" ]; then
    glslang=$2 shaders=$3
    # The snap's clip as shipped, and with `precise` dropped from the error terms of its exact
    # product (twoProd: e1 = ah * bh - p, e2 = e1 + ah * bl, ...), as a careless edit would.
    cp -r "$shaders" "$tmp/edited"
    sed -i 's/^\( *\)precise float \(e[123]\?\) = \(.*\) \* /\1float \2 = \3 * /' "$tmp/edited/snap.glsl"
    cmp -s "$shaders/snap.glsl" "$tmp/edited/snap.glsl" && { echo "self-test: snap.glsl has no twoProd error terms to edit"; exit 1; }
    for kind in shipped edited; do
        dir=$shaders; [ $kind = edited ] && dir=$tmp/edited
        "$glslang" --target-env vulkan1.2 -V --quiet -I"$dir" -o "$tmp/$kind.spv" "$dir/setup_clip.comp"
    done
    if check_spv "$tmp/edited.spv" > "$tmp/edited.txt"; then echo "self-test: the unprotected products in the edited snap were not found"; exit 1; fi
    if ! check_spv "$tmp/shipped.spv" > "$tmp/shipped.txt"; then echo "self-test: the shipped snap was flagged:"; cat "$tmp/shipped.txt"; exit 1; fi
    echo "self-test: setup_clip with the edited snap has $(wc -l < "$tmp/edited.txt") unprotected pairs, as shipped none"
    exit 0
fi

[ $# -ge 1 ] || { echo "usage: spirv_contraction.sh DIR... | --self-test GLSLANG_VALIDATOR SHADERS_DIR"; exit 2; }
status=0 shaders=0
for dir in "$@"; do
    for h in "$dir"/*_spv.h; do
        [ -e "$h" ] || { echo "no *_spv.h in $dir"; exit 2; }
        header_to_spv "$h" "$tmp/s.spv"
        shaders=$((shaders + 1))
        if ! check_spv "$tmp/s.spv" > "$tmp/pairs.txt"; then
            echo "$(basename "$h" _spv.h): unprotected multiply -> add/sub (mark it precise):"
            cat "$tmp/pairs.txt"
            status=1
        fi
    done
done
echo "$shaders shaders checked"
exit $status
