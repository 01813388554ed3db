#!/bin/sh
# ray_file_cli.sh BRICKVOX MODEL WORKDIR: `brickvox trace` writes the primary rays of a picture as a
# ray file, replays them with --rays/--hits (the same hits, checked against brute force; the same
# again with --repeat 3), and a
# truncated or foreign file is refused with exit status 2 and one line naming it and the problem.
set -u
bvx=$1 model=$2 dir=$3
mkdir -p "$dir"
fail() { echo "FAIL: $*"; exit 1; }
out=$("$bvx" trace "$model" --size 64x48 --write-rays "$dir/rays.bin" --json) || fail "picture run: $out"
hits=$(printf '%s' "$out" | grep -o '"hits": [0-9]*' | head -n 1)
[ "$(wc -c < "$dir/rays.bin")" -eq $((16 + 32 * 64 * 48)) ] || fail "ray file size"
rep=$("$bvx" trace "$model" --rays "$dir/rays.bin" --hits "$dir/hits.bin" --check --json) || fail "replay: $rep"
printf '%s\n' "$rep"
printf '%s' "$rep" | grep -q "\"rays\": $((64 * 48)), $hits," || fail "replay hits differ from the picture's ($hits)"
printf '%s' "$rep" | grep -q '"mismatches": 0' || fail "replay mismatches brute force"
[ "$(wc -c < "$dir/hits.bin")" -eq $((16 + 20 * 64 * 48)) ] || fail "hit file size"
# --repeat: the same rays traced 3 times give the same hit file, and the median and best times.
rep3=$("$bvx" trace "$model" --rays "$dir/rays.bin" --hits "$dir/hits3.bin" --repeat 3 --json) || fail "repeat replay: $rep3"
cmp -s "$dir/hits.bin" "$dir/hits3.bin" || fail "--repeat 3 wrote other hits than one trace"
printf '%s' "$rep3" | grep -q '"repeat": 3, "trace_ms_best": [0-9.e+-]*, "mrays_per_s_best"' || fail "repeat keys: $rep3"
pic3=$("$bvx" trace "$model" --size 64x48 --repeat 3 --json) || fail "repeat picture run: $pic3"
printf '%s' "$pic3" | grep -q "$hits, .*\"repeat\": 3, \"trace_ms\": [0-9.e+-]*, \"mrays_per_s\": [0-9.e+-]*, \"trace_ms_best\"" || fail "repeat picture: $pic3"
# Any-hit replay of the same file.
"$bvx" trace "$model" --rays "$dir/rays.bin" --hits "$dir/any.bin" --any-hit --check --json | grep -q '"mismatches": 0' || fail "any-hit replay"
# Bad files: exit 2, one line naming the file and the problem.
head -c 1000 "$dir/rays.bin" > "$dir/short.bin"
msg=$("$bvx" trace "$model" --rays "$dir/short.bin" --hits "$dir/x.bin" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "truncated file: exit $rc, expected 2"
[ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] || fail "truncated file: more than one line: $msg"
printf '%s' "$msg" | grep -q "$dir/short.bin: truncated: the header says 3072 rays" || fail "truncated file message: $msg"
msg=$("$bvx" trace "$model" --rays "$dir/hits.bin" --hits "$dir/x.bin" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "hit file as rays: exit $rc, expected 2"
printf '%s' "$msg" | grep -q "$dir/hits.bin: not a brickvox ray file (magic 'BVXH', expected 'BVXR')" || fail "magic message: $msg"
[ ! -e "$dir/x.bin" ] || fail "a hit file was written for a bad ray file"
echo "ok: round trip, --repeat, any hit, truncated and foreign files"
