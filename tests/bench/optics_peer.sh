#!/bin/sh
# optics_peer.sh - the paper's five objects in glass over a mirror floor
# and as mirrors over a grey floor, rendered by vecino and by POV-Ray 3.7
# with the same materials (vecino(5), SHADING), camera and lights, shadows
# on (and the glass once more with shadows off): picture agreement as PSNR and the count of pixels that differ at
# all in the 8-bit PNGs.  The variants are made from scenes/paper/*.scn
# and tests/bench/povray/*.pov by the seds below: the object's colour
# becomes the variant's material, POV-Ray's unions become merges (a
# union keeps its inner surfaces, which glass shows), and a floor box is
# laid just under the object's bounding sphere.  POV-Ray counts the
# primary ray in max_trace_level, vecino does not: max_trace_level 6 is
# max_depth 5.  Times are each program's own (vecino's "render seconds",
# POV-Ray's "Trace Time"), the second of two runs; OPTICS_THREADS sets both
# programs' threads (default 2), OPTICS_SIZE the pictures' (640x480) and
# OPTICS_OBJECTS which objects are rendered (all five).  With
# OPTICS_WRITE=dir the variants are only written, as
# dir/<object>_<variant>.scn and .pov, for counting work on them.
#
# usage: VECINO=build/vecino sh tests/bench/optics_peer.sh [outdir]
# Writes outdir/optics_peer.md's table to standard output and
# outdir/side_optics/<object>_<variant>.png (POV-Ray left, vecino right).
set -eu

vecino=${VECINO:-build/vecino}
out=${1:-tests/bench}
size=${OPTICS_SIZE:-640x480}
w=${size%x*}
h=${size#*x}
threads=${OPTICS_THREADS:-2}
objects=${OPTICS_OBJECTS:-"ansi botella decaucho dif_cilin empaque"}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT HUP INT TERM
write=${OPTICS_WRITE:-}
if [ -n "$write" ]; then mkdir -p "$write"; else
mkdir -p "$out/side_optics"
command -v povray >/dev/null || { echo "optics_peer.sh: povray not found" >&2; exit 1; }
command -v compare >/dev/null || { echo "optics_peer.sh: ImageMagick not found" >&2; exit 1; }
fi

# the materials, in both languages
scn_glass='material optic { color 0 0 0  ambient 0  diffuse 0  specular 1 1 1
  shininess 200  reflection 1 1 1  transmission 1 1 1  ior 1.5  fresnel }
material floor { color 0.3 0.3 0.32  reflection 0.6 0.6 0.6 }'
pov_glass='#declare Optic = material {
  texture { pigment { color rgbt <0, 0, 0, 1> }
    finish { ambient 0 diffuse 0 specular 1 roughness 1/200 phong 0
             reflection { 0, 1 fresnel on } conserve_energy } }
  interior { ior 1.5 } }
#declare Floor = texture { pigment { color rgb <0.3, 0.3, 0.32> }
  finish { ambient 1 diffuse 1 specular 0 phong 0 reflection { 0.6 } } }'
scn_mirror='material optic { color 0.2 0.2 0.22  diffuse 0.3  specular 0.8 0.8 0.8
  shininess 60  reflection 0.6 0.6 0.6 }
material floor { color 0.6 0.6 0.6 }'
pov_mirror='#declare Optic = material {
  texture { pigment { color rgb <0.2, 0.2, 0.22> }
    finish { ambient 1 diffuse 0.3 specular 0.8 roughness 1/60 phong 0
             reflection { 0.6 } } } }
#declare Floor = texture { pigment { color rgb <0.6, 0.6, 0.6> }
  finish { ambient 1 diffuse 1 specular 0 phong 0 } }'

# Faces that coincide inside a merge, which POV-Ray keeps in part as
# inner surfaces that glass shows (vecino merges them): botella's body
# cylinder and shoulder cone share the disc z = 3, empaque's plate and
# tab their top and bottom faces, and decaucho's four bars their end
# faces x = +-2.2 and its two boxes their bottom z = 0.  As botella.pov
# does for its inner cone, POV-Ray's copy moves one of each pair off the
# other, the shape changing by under 0.001 (vecino's pictures of the
# moved shapes differ from its own on 4 pixels of 307,200 each in
# botella and empaque); decaucho's upper box ends 0.0001 short of the
# lower one and its cylinders 0.0002 short, so that no two of the end
# faces meet, and its bottom is 0.0001 up.
pov_apart='s|cone     { <0, 0, 3>,   1, <0, 0, 4>, 0.36 }|cone     { <0, 0, 3 - 0.001>, 1 + 0.001 * 0.64, <0, 0, 4>, 0.36 }|
s|box { <-0.65, -2.45, 0>, <0.65, -1.8, 0.15> }|box { <-0.65, -2.45, 0.0001>, <0.65, -1.8, 0.1499> }|
s|box { <-2.2, -0.5, 0>, <2.2, 0.5, 1.5> }|box { <-2.2 + 0.0001, -0.5, 0.0001>, <2.2 - 0.0001, 0.5, 1.5> }|
s|cylinder { <-2.2, \([ -]*0.5\), 1>, <2.2, \([ -]*0.5\), 1>, 0.5 }|cylinder { <-2.2 + 0.0002, \1, 1>, <2.2 - 0.0002, \2, 1>, 0.5 }|'

# povray_time FILE: POV-Ray's own trace time in seconds, from its report
povray_time() {
	sed -n 's/^ *Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$1" | tail -n 1
}

[ -n "$write" ] || echo "| object | variant | PSNR (dB) | pixels that differ | of | POV-Ray s | vecino s | POV-Ray / vecino |"
[ -n "$write" ] || echo "|---|---|---|---|---|---|---|---|"
for o in $objects; do
	scn=scenes/paper/$o.scn
	pov=tests/bench/povray/$o.pov
	# the floor: a slab under the bounding sphere, four radii wide
	set -- $("$vecino" --info "$scn" | sed -n 's/^bounds //p')
	cx=$1 cy=$2 cz=$3 r=$4
	fl=$(awk -v x="$cx" -v y="$cy" -v z="$cz" -v r="$r" 'BEGIN {
		printf "%.9g %.9g %.9g %.9g %.9g %.9g", x - 4 * r, y - 4 * r,
		       z - 1.25 * r, x + 4 * r, y + 4 * r, z - r }')
	set -- $fl
	for v in glass glass-unlit mirror; do
		sh=1 sflag=--shadows
		case $v in
		glass) sm=$scn_glass; pm=$pov_glass ;;
		mirror) sm=$scn_mirror; pm=$pov_mirror ;;
		*)	# shadows off, so without highlights: POV-Ray's shadowless
			# lights make none
			sm=$(printf '%s\n' "$scn_glass" | sed 's/specular 1 1 1//')
			pm=$(printf '%s\n' "$pov_glass" | sed 's/specular 1 roughness 1\/200/specular 0/')
			sh=0 sflag=--no-shadows ;;
		esac
		{
			printf '%s\n' "max_depth 5" "$sm"
			sed 's/^} { color [0-9. ]* }$/} { material optic }/' "$scn"
			echo "object box { min $1 $2 $3  max $4 $5 $6 } { material floor }"
		} > "$tmp/v.scn"
		# the variant's declarations, after #version
		printf '%s\n' "$pm" > "$tmp/decl.inc"
		{
			sed -e 's/union {/merge {/g' -e 's/texture { Paint }/material { Optic }/' \
			    -e "$pov_apart" \
			    -e 's/^global_settings {/global_settings { max_trace_level 6 /' \
			    -e "/^#version/r $tmp/decl.inc" "$pov"
			echo "box { <$1, $2, $3>, <$4, $5, $6> texture { Floor } }"
		} > "$tmp/v.pov"
		grep -q 'material optic' "$tmp/v.scn" && grep -q 'material { Optic }' "$tmp/v.pov" || {
			echo "optics_peer.sh: $o: the object's paint was not found" >&2; exit 1; }
		if [ -n "$write" ]; then
			cp "$tmp/v.scn" "$write/${o}_$v.scn"
			cp "$tmp/v.pov" "$write/${o}_$v.pov"
			continue
		fi
		for i in 1 2; do
			povray +I"$tmp/v.pov" +O"$tmp/p.png" +W"$w" +H"$h" -D -A +WT$threads \
				Declare=SHADOWS=$sh > "$tmp/p.log" 2>&1 || {
				echo "optics_peer.sh: povray failed on $o $v" >&2; cat "$tmp/p.log" >&2; exit 1; }
			# --no-stream: a streamed file is written band by band during
			# the render, which render seconds would count
			"$vecino" -q $sflag --threads "$threads" -W "$w" -H "$h" --stats \
				--no-stream "$tmp/v.scn" -o "$tmp/v.exr" 2> "$tmp/v.log"
		done
		"$vecino" -q $sflag --threads "$threads" -W "$w" -H "$h" "$tmp/v.scn" \
			-o "$tmp/v.png"
		pt=$(povray_time "$tmp/p.log")
		vt=$(sed -n 's/^ *render seconds *\([0-9.]*\)/\1/p' "$tmp/v.log")
		ratio=$(awk -v p="$pt" -v v="$vt" 'BEGIN { if (v > 0) printf "%.2f", p / v }')
		psnr=$(compare -metric PSNR "$tmp/p.png" "$tmp/v.png" "$tmp/d.png" 2>&1 || true)
		ae=$(compare -metric AE "$tmp/p.png" "$tmp/v.png" null: 2>&1 || true)
		montage "$tmp/p.png" "$tmp/v.png" -tile 2x1 -geometry +2+0 \
			"$out/side_optics/${o}_$v.png"
		echo "| $o | $v | $psnr | $ae | $((w * h)) | $pt | $vt | $ratio |"
	done
done
