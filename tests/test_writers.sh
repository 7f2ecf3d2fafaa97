#!/bin/sh
# test_writers.sh - the writers' options of the command (issue 11, items
# 1 and 3): each --exr-compression is the file's compression,
# --exr-float makes the colour 32-bit float, a file is written band by
# band as it renders (the same EXR or PNG, byte for byte, as the picture
# --no-stream renders whole, then writes), a failing streamed write
# leaves nothing behind, and the misuses are refused before any file is
# made.
tl_name=test_writers
need_vecino=1
. "$(dirname "$0")/testlib.sh"

s=$root/scenes/holes.scn

run() {
	"$VECINO" -q "$@" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

if ! command -v exrheader >/dev/null 2>&1; then
	skip "exrheader is missing (package openexr)"
else
	for c in none:none rle:run-length zips:individual zip:multi-scanline piz:piz; do
		name=${c%%:*}
		want=${c#*:}
		run "$s" -W 80 -H 61 --aov z,id --exr-compression "$name" -o "$T/$name.exr"
		if [ "$rc" -eq 0 ] && exrheader "$T/$name.exr" 2>&1 |
		   grep "^compression" | grep -q "$want"; then
			ok "--exr-compression $name: exrheader says $want"
		else
			bad "--exr-compression $name (exit $rc)"
		fi
	done
	run "$s" -W 40 -H 30 --exr-float -o "$T/float.exr"
	if [ "$rc" -eq 0 ] && [ "$(exrheader "$T/float.exr" |
	   grep -c '^ *[RGBA], 32-bit floating-point')" -eq 4 ]; then
		ok "--exr-float writes R G B A as 32-bit floats"
	else
		bad "--exr-float (exit $rc)"
	fi
fi

run "$s" -W 40 -H 30 --exr-compression lzw -o "$T/bad.exr"
if [ "$rc" -eq 2 ] && ! [ -e "$T/bad.exr" ] &&
   grep -q "unknown EXR compression 'lzw'" "$T/stderr"; then
	ok "an unknown --exr-compression exits 2"
else
	bad "--exr-compression lzw (exit $rc)"
fi
run "$s" -W 40 -H 30 --exr-float -o "$T/x.png"
if [ "$rc" -eq 2 ] && ! [ -e "$T/x.png" ]; then
	ok "--exr-float with a PNG output exits 2"
else
	bad "--exr-float -o x.png (exit $rc)"
fi
# DWAA is written where the OpenEXR core can, refused before the render
# where it cannot (Debian 12's 3.1.5).
run "$s" -W 40 -H 30 --exr-compression dwaa -o "$T/d.exr"
if [ "$rc" -eq 0 ] && [ "$(hexbytes "$T/d.exr" 0 4)" = 762f3101 ]; then
	ok "--exr-compression dwaa writes an EXR"
elif [ "$rc" -eq 1 ] && ! [ -e "$T/d.exr" ] && no_temps "$T" &&
     grep -q "cannot write DWAA" "$T/stderr"; then
	ok "--exr-compression dwaa is refused by this OpenEXR, no file made"
else
	bad "--exr-compression dwaa (exit $rc)"
fi

mkdir "$T/s"
for c in zip piz; do
	run "$s" -W 90 -H 77 --tile 40 --aov z,normal,id --exr-compression $c --no-stream -o "$T/s/whole.exr"
	wrc=$rc
	run "$s" -W 90 -H 77 --tile 40 --aov z,normal,id --exr-compression $c -o "$T/s/band.exr"
	if [ "$wrc" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$T/s/whole.exr" "$T/s/band.exr" && no_temps "$T/s"; then
		ok "a streamed EXR ($c) is the --no-stream one, byte for byte"
	else
		bad "the streamed EXR ($c) differs from the --no-stream one (exit $wrc, $rc)"
	fi
done
for a in "" --png16; do
	# shellcheck disable=SC2086  # $a is no word or one
	run "$s" -W 90 -H 77 --tile 40 $a --no-stream -o "$T/s/whole.png"
	wrc=$rc
	# shellcheck disable=SC2086
	run "$s" -W 90 -H 77 --tile 40 $a -o "$T/s/band.png"
	if [ "$wrc" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$T/s/whole.png" "$T/s/band.png" && no_temps "$T/s"; then
		ok "a streamed PNG${a:+ ($a)} is the --no-stream one, byte for byte"
	else
		bad "the streamed PNG${a:+ ($a)} differs from the --no-stream one (exit $wrc, $rc)"
	fi
done
run "$s" -W 90 -H 77 --stream -o "$T/s/band.png"
if [ "$rc" -eq 0 ] && is_png "$T/s/band.png" && no_temps "$T/s"; then
	ok "--stream writes a PNG"
else
	bad "--stream -o band.png (exit $rc)"
fi
if [ -w /dev/full ]; then
	ln -s /dev/full "$T/s/full.png"
	run "$s" -W 90 -H 77 --stream -o "$T/s/full.png"
	if [ "$rc" -eq 1 ] && grep -q "No space left on device" "$T/stderr" &&
	   no_temps "$T/s"; then
		ok "a streamed write onto a full device fails with its reason"
	else
		bad "--stream onto /dev/full (exit $rc)"
	fi
	rm -f "$T/s/full.png"
fi
mkdir "$T/s/ro"
chmod 555 "$T/s/ro"
run "$s" -W 90 -H 77 --stream -o "$T/s/ro/x.png"
if [ "$(id -u)" -ne 0 ] && [ "$rc" -eq 1 ] && ! [ -e "$T/s/ro/x.png" ]; then
	ok "a streamed write into a read-only directory fails before the render"
elif [ "$(id -u)" -eq 0 ]; then
	skip "a read-only directory (root writes anyway)"
else
	bad "--stream into a read-only directory (exit $rc)"
fi
chmod 755 "$T/s/ro"

finish
