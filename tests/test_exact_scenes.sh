#!/bin/sh
# test_exact_scenes.sh - the exact default renders every bundled scene
# (scenes/, scenes/paper/) and the OpenSCAD test models byte for byte as
# 000, which traces every pixel: colour, depth, normals and surface IDs in
# one float EXR, at an odd size and at 1920x1080, with each scene's own
# shadows and with them forced on.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_exact_scenes.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_exact_scenes
need_vecino=1
. "$(dirname "$0")/testlib.sh"

# same SCENE W H [OPTION]: auto and 000 write the same EXR bytes.
same() {
	scn=$1 w=$2 h=$3
	shift 3
	name="$(basename "$scn") ${w}x$h${1:+ $1}"
	for code in 000 auto; do
		if ! "$VECINO" -q "$@" --schedule $code -W "$w" -H "$h" \
		    --aov z,normal,id --exr-float "$scn" -o "$T/$code.exr" \
		    </dev/null 2>"$T/stderr"; then
			bad "$name: --schedule $code failed: $(head -c 200 "$T/stderr")"
			return
		fi
	done
	if cmp -s "$T/000.exr" "$T/auto.exr"; then
		ok "$name: auto is 000, byte for byte"
	else
		bad "$name: auto and 000 differ"
	fi
}

for scn in "$root"/scenes/*.scn "$root"/scenes/paper/*.scn \
    "$root"/tests/openscad/*.csg; do
	[ -f "$scn" ] || continue
	same "$scn" 641 479
	same "$scn" 641 479 --shadows
done
for scn in "$root"/scenes/paper/*.scn "$root"/scenes/bottle.scn; do
	same "$scn" 1920 1080 --shadows
done

finish
