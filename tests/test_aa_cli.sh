#!/bin/sh
# test_aa_cli.sh - anti-aliasing and transparent backgrounds from the
# command line: --aa 1 gives today's bytes, --aa N and the filters change
# only the colour, bad values are usage errors, `background none` and
# --background none / --transparent give alpha below 1 (an RGBA PNG whose
# alpha is not all 255, checked with python3's zlib), and a solid may
# still be called none.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_aa_cli.sh

tl_name=test_aa_cli
need_vecino=1
. "$(dirname "$0")/testlib.sh"

scene=$root/scenes/bottle.scn

run() {
	"$VECINO" -q "$@" </dev/null >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

run -W 120 -H 90 "$scene" -o "$T/plain.png"
run -W 120 -H 90 --aa 1 --aa-filter tent --aa-threshold 0.5 "$scene" -o "$T/one.png"
if [ "$rc" -eq 0 ] && cmp -s "$T/plain.png" "$T/one.png"; then
	ok "--aa 1 writes the bytes of a render without the option"
else
	bad "--aa 1 differs from the render without it (exit $rc)"
fi

for n in 2 4 8; do
	for f in box tent; do
		run -W 120 -H 90 --aa $n --aa-filter $f "$scene" -o "$T/aa$n$f.png"
		if [ "$rc" -eq 0 ] && is_png "$T/aa$n$f.png" &&
		   ! cmp -s "$T/plain.png" "$T/aa$n$f.png"; then
			ok "--aa $n --aa-filter $f renders another picture"
		else
			bad "--aa $n --aa-filter $f (exit $rc)"
		fi
	done
done

run --stats=json -W 120 -H 90 --aa 4 "$scene" -o "$T/s.png"
if [ "$rc" -eq 0 ] && grep -q '"aa":4' "$T/stderr" &&
   grep -q '"aa_subdivided":[1-9]' "$T/stderr"; then
	ok "--stats=json reports aa 4 and the pixels it subdivided"
else
	bad "--stats=json lacks aa or aa_subdivided (exit $rc)"
fi

# --aa-strict subdivides every pixel the neighbourhood rule would spare
sub() { sed -n 's/.*"aa_subdivided":\([0-9]*\).*/\1/p' "$T/stderr"; }
run --stats=json -W 120 -H 90 --aa 4 "$root/scenes/paper/ansi.scn" -o "$T/r.png"
rule=$(sub)
run --stats=json -W 120 -H 90 --aa 4 --aa-strict "$root/scenes/paper/ansi.scn" \
	-o "$T/st.png"
if [ "$rc" -eq 0 ] && [ -n "$rule" ] && [ "$(sub)" -gt "$rule" ] &&
   ! cmp -s "$T/r.png" "$T/st.png"; then
	ok "--aa-strict subdivides more pixels ($(sub) against $rule)"
else
	bad "--aa-strict: exit $rc, subdivided $(sub) against $rule"
fi

for bad_arg in "--aa 3" "--aa 0" "--aa 32" "--aa x" "--aa-threshold -1" \
               "--aa-threshold 2" "--aa-filter gauss" "--background nonesuch"; do
	# shellcheck disable=SC2086
	run $bad_arg "$scene" -o "$T/bad.png"
	if [ "$rc" -eq 2 ] && ! [ -e "$T/bad.png" ]; then
		ok "$bad_arg is a usage error"
	else
		bad "$bad_arg: exit $rc, want 2 and no file"
	fi
done

# alpha_min FILE: the smallest alpha of an 8-bit RGBA PNG (python3).
alpha_min() {
	python3 - "$1" <<'PY'
import struct, sys, zlib
b = open(sys.argv[1], 'rb').read()
pos, idat, w = 8, b'', 0
while pos < len(b):
    n, kind = struct.unpack('>I4s', b[pos:pos + 8])
    data = b[pos + 8:pos + 8 + n]
    if kind == b'IHDR':
        w, h, depth, ctype = struct.unpack('>IIBB', data[:10])
        assert depth == 8 and ctype == 6
    elif kind == b'IDAT':
        idat += data
    pos += 12 + n
raw = zlib.decompress(idat)
row, prev, low = 4 * w, bytearray(4 * w), 255
for y in range(len(raw) // (row + 1)):
    f, line = raw[y * (row + 1)], bytearray(raw[y * (row + 1) + 1:(y + 1) * (row + 1)])
    for i in range(row):
        a = line[i - 4] if i >= 4 else 0
        c = prev[i - 4] if i >= 4 else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + prev[i]) & 255
        elif f == 3: line[i] = (line[i] + (a + prev[i]) // 2) & 255
        elif f == 4:
            p = a + prev[i] - c
            pa, pb, pc = abs(p - a), abs(p - prev[i]), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else prev[i] if pb <= pc else c)) & 255
    low = min(low, min(line[3::4]))
    prev = line
print(low)
PY
}

if command -v python3 >/dev/null 2>&1; then
	run -W 120 -H 90 "$scene" -o "$T/opaque.png"
	[ "$rc" -eq 0 ] && [ "$(alpha_min "$T/opaque.png")" = 255 ] &&
		ok "an opaque background: alpha 255 everywhere" ||
		bad "an opaque background has alpha below 255"
	for opt in "--transparent" "--background none"; do
		# shellcheck disable=SC2086
		run -W 120 -H 90 --aa 4 $opt "$root/scenes/paper/botella.scn" -o "$T/clear.png"
		if [ "$rc" -eq 0 ] && [ "$(alpha_min "$T/clear.png")" = 0 ]; then
			ok "$opt: a transparent background (alpha 0)"
		else
			bad "$opt: no alpha 0 (exit $rc)"
		fi
	done
	printf 'image 40 30\nbackground none\nsolid none = sphere { radius 1 }\nobject none\n' >"$T/none.scn"
	run "$T/none.scn" -o "$T/none.png"
	if [ "$rc" -eq 0 ] && [ "$(alpha_min "$T/none.png")" = 0 ]; then
		ok "background none in a scene, beside a solid called none"
	else
		bad "background none in a scene (exit $rc)"
	fi
	run --background 0.2,0.2,0.2 "$T/none.scn" -o "$T/colour.png"
	if [ "$rc" -eq 0 ] && [ "$(alpha_min "$T/colour.png")" = 255 ]; then
		ok "--background R,G,B over a scene's background none"
	else
		bad "--background R,G,B over background none (exit $rc)"
	fi
else
	skip "alpha checks: no python3"
fi

finish
