#!/bin/sh
# adversarial.sh - odd models against OpenSCAD: facet settings at their
# extremes, polygons with holes, touching, crossing or without area,
# degenerate extrusions and revolutions, hulls of few, flat or huge
# points, offsets that vanish, huge and tiny sizes.  Each line of
# adversarial.txt (name|OpenSCAD source) is exported to .csg by
# OpenSCAD, read by vecino, and where both render, the silhouettes
# compared at 320x240 (iou.py).  Not part of `make check`: it needs
# openscad, xvfb-run, python3 and ImageMagick.  What it checks is that
# vecino ends every case with a picture or a file:line:col message, no
# crash (exit status below 128) and no sanitizer report (run it with a
# SANITIZE=1 build), and how near the pictures are.
#
# Usage: VECINO=build/vecino sh tests/openscad/adversarial.sh OUTDIR
# Writes OUTDIR/adversarial.txt: name, vecino's exit status, the IoU
# (- without a picture, none when OpenSCAD's preview made none), the
# count of sanitizer lines and vecino's first message.  The run kept in
# adversarial-run.txt is of a SANITIZE=1 build.

set -u
out=${1:?usage: adversarial.sh OUTDIR}
V=${VECINO:-build/vecino}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
: >"$out/adversarial.txt"
while IFS='|' read -r name text; do
	printf '%s\n' "$text" >"$out/$name.scad"
	if ! (cd "$out" && timeout 60 openscad -o "$name.csg" "$name.scad" >/dev/null 2>&1); then
		printf '%s openscad-refuses\n' "$name" >>"$out/adversarial.txt"
		continue
	fi
	rm -f "$out/$name.png"
	err=$(timeout -k 5 120 "$V" -q -W 320 -H 240 "$out/$name.csg" -o "$out/$name.png" 2>&1 >/dev/null)
	rc=$?
	san=$(printf '%s' "$err" | grep -c "Sanitizer\|runtime error")
	iou=-
	if [ -f "$out/$name.png" ]; then
		[ -f "$out/$name.ref.png" ] || (cd "$out" && timeout 100 xvfb-run -a openscad \
		    --viewall --autocenter --imgsize=320,240 -o "$name.ref.png" "$name.csg" >/dev/null 2>&1)
		iou=none
		[ -f "$out/$name.ref.png" ] && iou=$(python3 "$here/iou.py" "$out/$name.ref.png" "$out/$name.png")
	fi
	printf '%s rc=%s iou=%s san=%s %s\n' "$name" "$rc" "$iou" "$san" \
	    "$(printf '%s' "$err" | grep -v warning | head -1 | sed 's/^[^ ]* //')" >>"$out/adversarial.txt"
done <"$here/adversarial.txt"
cat "$out/adversarial.txt"
