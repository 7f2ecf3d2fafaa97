#!/bin/sh
# test_paper.sh - the paper's five test objects (scenes/paper/*.scn) have
# exactly the surface counts of its Table 1, as `vecino --info` reports
# them, and each renders without error.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_paper.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_paper
need_vecino=1
. "$(dirname "$0")/testlib.sh"
# count NAME: the value of the line "NAME N" of $T/info, empty if none.
count() {
	sed -n "s/^$1 \\([0-9][0-9]*\\)\$/\\1/p" "$T/info" | head -n 1
}

# check OBJECT PLANES SPHERES CYLINDERS CONES: Table 1's row for OBJECT.
check() {
	name=$1
	scn=$root/scenes/paper/$name.scn
	want="planes $2, spheres $3, cylinders $4, cones $5"
	: >"$T/stderr"
	if ! [ -f "$scn" ]; then
		bad "$name: no scene $scn"
		return
	fi
	if ! "$VECINO" --info "$scn" >"$T/info" 2>"$T/stderr" </dev/null; then
		bad "$name: vecino --info failed"
	else
		got="planes $(count planes), spheres $(count spheres)"
		got="$got, cylinders $(count cylinders), cones $(count cones)"
		if [ "$got" = "$want" ]; then
			ok "$name: counts as Table 1 ($got)"
		else
			bad "$name: counts $got, Table 1 has $want"
		fi
	fi
	rm -f "$T/out.png"
	if ! "$VECINO" -W 64 -H 48 -o "$T/out.png" "$scn" \
		>/dev/null 2>"$T/stderr" </dev/null; then
		bad "$name: render at 64x48 failed"
	elif ! [ -s "$T/out.png" ] ||
		[ "$(od -An -tx1 -N8 "$T/out.png" | tr -d ' \n')" != 89504e470d0a1a0a ]; then
		bad "$name: render at 64x48 wrote no PNG"
	else
		ok "$name: renders at 64x48"
	fi
}

#     object    planes spheres cylinders cones
check ansi      62     0       7         0
check botella   20     2       4         2
check decaucho  32     0       4         0
check dif_cilin  8     4       2         0
check empaque   86     0       22        0

finish
