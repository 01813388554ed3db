# Sourced by vkcount_test.sh and vkcount_chain_test.sh with engine=ENGINE_LOOP and shim=VKCOUNT_C set:
# skips (77) or fails under CI=true without the shim, builds it into $out (removed at exit), and
# defines count_run OUT.json ARGS... (engine_loop ARGS under the shim, its log beside OUT) and
# count_get OUT.json NAME (the last total NAME in OUT).
if [ ! -f "$shim" ]; then
    echo "missing $shim"
    [ "${CI:-}" = true ] && exit 1
    exit 77  # skipped outside CI
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cc -O2 -shared -fPIC -o "$out/vkcount.so" "$shim" -ldl
# A sanitizer build (BRICKVOX_SANITIZE) links the ASan/TSan runtime dynamically, and it must come
# first among the loaded libraries: preload it ahead of the shim.
runtime=$(ldd "$engine" | awk '/lib[at]san\.so/ {print $3; exit}')
count_run() {
    local json=$1
    shift
    VKCOUNT_OUT="$json" LD_PRELOAD="${runtime:+$runtime:}$out/vkcount.so" "$engine" "$@" > "${json%.json}.log"
}
count_get() { sed -n "s/.*\"$2\": \([0-9]*\).*/\1/p" "$1" | tail -1; }
