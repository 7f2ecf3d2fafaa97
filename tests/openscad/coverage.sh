#!/bin/sh
# coverage.sh - the coverage of OpenSCAD's bundled examples (README,
# "OpenSCAD coverage"): each example exported to .csg by OpenSCAD, read
# by vecino, and, where it renders, its silhouette compared with
# OpenSCAD's own preview of the same .csg at 640x480 (intersection over
# union of the pixels that are not background).  '#' parts are made
# plain and '%' parts disabled in both, so that neither picture has
# ghosts and both frame the same model.  Not part of `make check`: it
# needs openscad and xvfb-run (`apt-get install openscad xvfb`), python3
# and ImageMagick, and takes minutes.
#
# Usage: VECINO=build/vecino sh tests/openscad/coverage.sh OUTDIR [vecino options]
# Writes OUTDIR/coverage.txt (one line an example: name, ok and IoU, or
# refused and the message) and OUTDIR/montage.png (OpenSCAD | vecino).
# A render still going 10 s after the minute's SIGTERM is killed: vecino
# answers the signal at once while it reads and compiles, and during the
# render within a row of a tile, which on a model of 10^4 primitives can
# still take a while.

set -u
out=${1:?usage: coverage.sh OUTDIR [vecino options]}
shift
V=${VECINO:-build/vecino}
ex=${EXAMPLES:-/usr/share/openscad/examples}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/csg" "$out/ref" "$out/png"
: >"$out/coverage.txt"
for f in "$ex"/*/*.scad; do
	b=$(basename "$(dirname "$f")")_$(basename "$f" .scad)
	d=$(dirname "$f")
	cp "$d"/*.stl "$d"/*.dxf "$d"/*.dat "$d"/*.png "$out/csg/" 2>/dev/null
	(cd "$d" && openscad -o "$out/csg/$b.raw.csg" "$(basename "$f")" >/dev/null 2>&1)
	sed -e 's/^\([[:space:]!*]*\)#/\1/' -e 's/^\([[:space:]!*#]*\)%/\1*/' \
	    "$out/csg/$b.raw.csg" >"$out/csg/$b.csg"
	if err=$(timeout -k 10 60 "$V" -q "$@" "$out/csg/$b.csg" -o "$out/png/$b.png" 2>&1 >/dev/null); then
		[ -f "$out/ref/$b.png" ] || (cd "$out/csg" && timeout 200 xvfb-run -a openscad \
		    --viewall --autocenter --imgsize=640,480 -o "$out/ref/$b.png" "$b.csg" >/dev/null 2>&1)
		echo "$b ok $(python3 "$here/iou.py" "$out/ref/$b.png" "$out/png/$b.png")" >>"$out/coverage.txt"
	else
		rc=$?
		why=$(echo "$err" | grep -v warning | head -1 | sed 's/^[^ ]* //')
		# killed after the minute's SIGTERM went unanswered (mid-tile)
		[ "$rc" -eq 137 ] && why="over a minute (killed)"
		echo "$b refused $why" >>"$out/coverage.txt"
	fi
done
# the montage: for each example that renders, OpenSCAD's preview, then
# vecino's, labelled with the IoU
tiles=""
for b in $(awk '$2 == "ok" { print $1 }' "$out/coverage.txt"); do
	convert "$out/ref/$b.png" "$out/png/$b.png" -resize 200x150 +append \
	    "$out/png/$b.pair.png"
	tiles="$tiles -label $b:$(awk -v b="$b" '$1 == b { print $3 }' "$out/coverage.txt") $out/png/$b.pair.png"
done
# shellcheck disable=SC2086
[ -n "$tiles" ] && montage $tiles -tile 3x -geometry +4+4 -pointsize 11 "$out/montage.png"
cat "$out/coverage.txt"
