#!/bin/sh
# test_io_sizes.sh - pictures of a size the chosen writer cannot take are
# refused before the render, with a message that says why: PNG (libpng)
# takes at most 1000000 pixels a side, OpenEXR at most 2 GiB in a chunk
# of 16 lines.  Sizes just inside those limits are not refused.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_io_sizes.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_io_sizes
need_vecino=1
. "$(dirname "$0")/testlib.sh"

mkdir "$T/out" || exit 1

# A scene whose render takes seconds at a million pixels wide.
heavy_scene "$T/heavy.scn"

# refused DESC WANT ARGS...: vecino ARGS -o $T/out/x.png (or .exr as ARGS
# say) exits 1 within 3 seconds, with WANT as its whole standard error,
# and leaves no file: the size was refused before the render.
refused() {
	rf_desc=$1
	rf_want=$2
	shift 2
	t0=$(date +%s)
	"$VECINO" --threads 1 "$@" </dev/null >"$T/stdout" 2>"$T/stderr"
	rc=$?
	t1=$(date +%s)
	if [ "$rc" -ne 1 ] || [ "$(cat "$T/stderr")" != "$rf_want" ]; then
		bad "$rf_desc: exit $rc, want 1 and '$rf_want'"
	elif [ $((t1 - t0)) -gt 3 ]; then
		bad "$rf_desc: refused after $((t1 - t0)) s: it rendered first"
	elif [ -n "$(ls -A "$T/out")" ]; then
		bad "$rf_desc: left files: $(ls -A "$T/out")"
	else
		ok "$rf_desc: refused at once, '$rf_want'"
	fi
}

refused "-W 1000001 -H 24 to PNG" \
	"vecino: a 1000001x24 picture cannot be written as PNG: libpng takes at most 1000000 pixels a side" \
	"$T/heavy.scn" -W 1000001 -H 24 -o "$T/out/x.png"
refused "-W 24 -H 1000001 to 16-bit PNG on standard output" \
	"vecino: a 24x1000001 picture cannot be written as PNG: libpng takes at most 1000000 pixels a side" \
	"$T/heavy.scn" -W 24 -H 1000001 --png16 -o -

printf 'image 268435456 1\nobject sphere {}\n' >"$T/wide.scn"
refused "image 268435456 1 to PNG" \
	"vecino: a 268435456x1 picture cannot be written as PNG: libpng takes at most 1000000 pixels a side" \
	"$T/wide.scn" -o "$T/out/x.png"
refused "image 268435456 1 to OpenEXR" \
	"vecino: a 268435456x1 picture cannot be written as OpenEXR: a chunk of its lines (16 at most) would pass the format's 2 GiB" \
	"$T/wide.scn" -o "$T/out/x.exr"
printf 'image 8388608 32\nobject sphere {}\n' >"$T/wide.scn"
refused "image 8388608 32 with every AOV to OpenEXR" \
	"vecino: a 8388608x32 picture cannot be written as OpenEXR: a chunk of its lines (16 at most) would pass the format's 2 GiB" \
	"$T/wide.scn" --aov z,normal,id -o "$T/out/x.exr"

# Just inside the limits: written.
"$VECINO" -W 1000000 -H 1 "$T/heavy.scn" -o "$T/out/edge.png" </dev/null \
	>"$T/stdout" 2>"$T/stderr"
rc=$?
if [ "$rc" -eq 0 ] && is_png "$T/out/edge.png" &&
   [ "$(hexbytes "$T/out/edge.png" 16 8)" = 000f424000000001 ]; then
	ok "-W 1000000 -H 1: a PNG of 1000000x1"
else
	bad "-W 1000000 -H 1: exit $rc"
fi

finish
