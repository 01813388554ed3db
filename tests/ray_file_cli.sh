#!/bin/sh
# ray_file_cli.sh BRICKVOX MODEL WORKDIR: `brickvox trace` writes the primary rays of a picture as a
# ray file, replays them with --rays/--hits (the same hits, checked against brute force), and a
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
echo "ok: round trip, any hit, truncated and foreign files"
