#!/bin/sh
# test_cli.sh - end-to-end tests of the vecino command: options, exit
# status, input from a file or standard input, PNG and EXR output to a
# file or standard output, error places, and file safety.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_cli.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_cli
need_vecino=1
. "$(dirname "$0")/testlib.sh"
# run ARGS...: runs vecino with standard input from /dev/null; sets rc and
# leaves its output in $T/stdout and $T/stderr.
run() {
	"$VECINO" "$@" <"$T/null" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

# run_in FILE ARGS...: the same with standard input from FILE.
run_in() {
	run_in_file=$1
	shift
	"$VECINO" "$@" <"$run_in_file" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

is_exr() {
	[ -f "$1" ] && [ "$(hexbytes "$1" 0 4)" = 762f3101 ]
}

# expect_rc WANT DESCRIPTION: a case passes when the last run exited WANT.
expect_rc() {
	if [ "$rc" -eq "$1" ]; then
		ok "$2"
	else
		bad "$2 (exit $rc, want $1)"
	fi
}

: >"$T/null"
scene=$root/scenes/bottle.scn
if ! [ -f "$scene" ]; then
	echo "test_cli.sh: no $scene" >&2
	exit 1
fi

cat >"$T/small.scn" <<'EOF'
# a small scene of the test
image 64 48
light { position 4 -6 8 }
object sphere { radius 1 } { color 0.8 0.3 0.2 }
EOF

# A scene whose parser error is at line 3, column 24 (near 'oops').
cat >"$T/bad.scn" <<'EOF'
# a malformed scene
image 64 48
object sphere { radius oops }
EOF

# ---- options ---------------------------------------------------------------

run --help
if [ "$rc" -eq 0 ] && grep -q '^usage: vecino' "$T/stdout"; then
	ok "--help exits 0 with a usage line"
else
	bad "--help exits 0 with a usage line (exit $rc)"
fi

# Every long option of the getopt_long table in src/cli/args.c, and every short one
# of its option string, must appear in the help.
longs=$(sed -n 's/^[[:space:]]*{ *"\([a-z0-9-]*\)",.*/\1/p' "$root/src/cli/args.c")
shorts=$(sed -n 's/.*getopt_long([^"]*"\([^"]*\)".*/\1/p' "$root/src/cli/args.c" |
         tr -d ':' | fold -w 1)
if [ -z "$longs" ] || [ -z "$shorts" ]; then
	bad "--help: cannot read the option table of src/cli/args.c"
else
	missing=
	nlong=0
	nshort=0
	for o in $longs; do
		nlong=$((nlong + 1))
		grep -Eq -e "--$o([^a-z0-9-]|\$)" "$T/stdout" || missing="$missing --$o"
	done
	for o in $shorts; do
		nshort=$((nshort + 1))
		grep -q -- "-$o," "$T/stdout" || missing="$missing -$o"
	done
	if [ -z "$missing" ]; then
		ok "--help lists all $nlong long and $nshort short options of src/cli/args.c"
	else
		bad "--help does not list:$missing"
	fi
fi

run -h
if [ "$rc" -eq 0 ] && grep -q '^usage: vecino' "$T/stdout"; then
	ok "-h is --help"
else
	bad "-h is --help (exit $rc)"
fi

version=$(sed -n 's/^#define VC_VERSION "\(.*\)"/\1/p' "$root/include/vecino.h")
run --version
if [ "$rc" -eq 0 ] && [ "$(cat "$T/stdout")" = "vecino $version" ]; then
	ok "--version prints 'vecino $version'"
else
	bad "--version prints 'vecino $version' (exit $rc, got '$(cat "$T/stdout")')"
fi

run --no-such-option "$T/small.scn" -o "$T/u.png"
if [ "$rc" -eq 2 ] && [ -s "$T/stderr" ] && ! [ -e "$T/u.png" ]; then
	ok "an unknown long option exits 2 with a message"
else
	bad "an unknown long option exits 2 with a message (exit $rc)"
fi

run -x "$T/small.scn" -o "$T/u.png"
expect_rc 2 "an unknown short option exits 2"

run "$T/small.scn" -o
expect_rc 2 "an option without its value exits 2"

run "$T/small.scn" "$T/small.scn" -o "$T/u.png"
expect_rc 2 "two scenes exit 2"

for v in 0 -5 abc 12x ''; do
	run -W "$v" "$T/small.scn" -o "$T/u.png"
	expect_rc 2 "-W '$v' exits 2"
done
run -H 0 "$T/small.scn" -o "$T/u.png"
expect_rc 2 "-H 0 exits 2"
run --threads 0 "$T/small.scn" -o "$T/u.png"
expect_rc 2 "--threads 0 exits 2"
run --format jpeg "$T/small.scn" -o "$T/u.png"
expect_rc 2 "--format jpeg exits 2"
run --aov bogus "$T/small.scn" -o "$T/u.exr"
expect_rc 2 "--aov bogus exits 2"
run --aov z "$T/small.scn" -o "$T/u.png"
expect_rc 2 "--aov with a PNG output exits 2"
if [ -e "$T/u.png" ] || [ -e "$T/u.exr" ]; then
	bad "usage errors write no output"
else
	ok "usage errors write no output"
fi

# ---- input and output ------------------------------------------------------

# Through a pipe on purpose: standard input that cannot seek.
# shellcheck disable=SC2002
cat "$scene" | "$VECINO" - -W 64 -H 48 -o "$T/stdin.png" >"$T/stdout" 2>"$T/stderr"
rc=$?
if [ "$rc" -eq 0 ] && is_png "$T/stdin.png"; then
	ok "a scene on standard input ('-') renders to PNG"
else
	bad "a scene on standard input ('-') renders to PNG (exit $rc)"
fi

# shellcheck disable=SC2002
cat "$scene" | "$VECINO" - -W 64 -H 48 -o "$T/stdin.exr" >"$T/stdout" 2>"$T/stderr"
rc=$?
if [ "$rc" -eq 0 ] && is_exr "$T/stdin.exr"; then
	ok "a scene on standard input renders to EXR (magic 76 2f 31 01)"
else
	bad "a scene on standard input renders to EXR (exit $rc)"
fi

run_in "$scene" -W 64 -H 48 -o "$T/noarg.png"
if [ "$rc" -eq 0 ] && cmp -s "$T/noarg.png" "$T/stdin.png"; then
	ok "no scene argument reads standard input"
else
	bad "no scene argument reads standard input (exit $rc)"
fi

run "$scene" -W 64 -H 48 -o "$T/file.png"
if [ "$rc" -eq 0 ] && cmp -s "$T/file.png" "$T/stdin.png"; then
	ok "a scene file renders like the same scene on standard input"
else
	bad "a scene file renders like the same scene on standard input (exit $rc)"
fi

run "$scene" -W 64 -H 48 -o -
if [ "$rc" -eq 0 ] && is_png "$T/stdout" && cmp -s "$T/stdout" "$T/file.png"; then
	ok "-o - writes the PNG to standard output"
else
	bad "-o - writes the PNG to standard output (exit $rc)"
fi

run "$scene" -W 64 -H 48 --format exr -o -
if [ "$rc" -eq 0 ] && is_exr "$T/stdout"; then
	ok "-o - --format exr writes an EXR to standard output"
else
	bad "-o - --format exr writes an EXR to standard output (exit $rc)"
fi

run "$scene" -W 64 -H 48 --aov z,normal,id -o "$T/aov.exr"
if [ "$rc" -eq 0 ] && is_exr "$T/aov.exr"; then
	ok "--aov z,normal,id writes an EXR"
	if command -v exrheader >/dev/null 2>&1; then
		exrheader "$T/aov.exr" >"$T/header" 2>&1
		missing=
		for ch in R G B A Z N.X N.Y N.Z id; do
			grep -q "^[[:space:]]*$ch," "$T/header" || missing="$missing $ch"
		done
		if [ -z "$missing" ]; then
			ok "exrheader lists channels R G B A Z N.X N.Y N.Z id"
		else
			bad "exrheader does not list channels:$missing"
			sed 's/^/       | /' "$T/header"
		fi
	else
		echo "skip - exrheader is absent (package openexr): channels not checked"
	fi
else
	bad "--aov z,normal,id writes an EXR (exit $rc)"
fi

run "$T/small.scn" --format exr -o "$T/fmt.png"
if [ "$rc" -eq 0 ] && is_exr "$T/fmt.png"; then
	ok "--format exr overrides a .png extension"
else
	bad "--format exr overrides a .png extension (exit $rc)"
fi

run "$T/small.scn" --format png -o "$T/fmt.img"
if [ "$rc" -eq 0 ] && is_png "$T/fmt.img"; then
	ok "--format png gives an unknown extension a format"
else
	bad "--format png gives an unknown extension a format (exit $rc)"
fi

for name in out.jpg noextension; do
	run "$T/small.scn" -o "$T/$name"
	if [ "$rc" -eq 2 ] && [ -s "$T/stderr" ] && ! [ -e "$T/$name" ]; then
		ok "'$name' without --format exits 2 and writes nothing"
	else
		bad "'$name' without --format exits 2 and writes nothing (exit $rc)"
	fi
done

run "$T/small.scn" -W 40 -H 30 -o "$T/size.png"
if [ "$rc" -eq 0 ] && [ "$(hexbytes "$T/size.png" 12 12)" = \
     49484452000000280000001e ]; then
	ok "-W 40 -H 30 gives an IHDR of 40x30"
else
	bad "-W 40 -H 30 gives an IHDR of 40x30 (exit $rc," \
	    "IHDR $(hexbytes "$T/size.png" 12 12))"
fi

run "$T/small.scn" -W 40 -o "$T/size.png"
if [ "$rc" -eq 0 ] && [ "$(hexbytes "$T/size.png" 16 8)" = 0000002800000030 ]; then
	ok "-W 40 alone keeps the scene's height 48"
else
	bad "-W 40 alone keeps the scene's height 48 (exit $rc," \
	    "IHDR $(hexbytes "$T/size.png" 16 8))"
fi

busy=$root/scenes/shadows.scn
[ -f "$busy" ] || busy=$scene
run "$busy" -W 160 -H 120 --threads 1 -o "$T/t1.png"
rc1=$rc
run "$busy" -W 160 -H 120 --threads 2 -o "$T/t2.png"
if [ "$rc1" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$T/t1.png" "$T/t2.png"; then
	ok "--threads 1 and --threads 2 give byte-identical PNGs"
else
	bad "--threads 1 and --threads 2 give byte-identical PNGs" \
	    "(exits $rc1 and $rc)"
fi

run "$T/small.scn" --stats -o "$T/stats.png"
if [ "$rc" -eq 0 ] && grep -q 'surface tests' "$T/stderr" && ! [ -s "$T/stdout" ]
then
	ok "--stats prints 'surface tests' on standard error"
else
	bad "--stats prints 'surface tests' on standard error (exit $rc)"
fi

# ---- --info ----------------------------------------------------------------

# A box has 6 planes, a cylinder 2 caps, a cone 2 bounding planes (one at
# its apex); a CSG block of k solids is k - 1 binary nodes.
cat >"$T/info.scn" <<'EOF'
object difference {
  box { min -1 -1 -1  max 1 1 1 }
  sphere { radius 1.3 }
  cylinder { from 0 0 -2  to 0 0 2  radius 0.5 }
}
object union {
  cone { from 3 0 0  to 3 0 1  radius 0.5 0 }
  sphere { center 3 0 -0.5  radius 0.5 }
}
object plane { normal 0 0 1  offset -3 }
EOF
run --info "$T/info.scn"
if [ "$rc" -eq 0 ]; then
	missing=
	for want in "planes 11" "spheres 2" "cylinders 1" "cones 1" \
	            "primitives 6" "csg_nodes 3" "objects 3"; do
		grep -qx "$want" "$T/stdout" || missing="$missing, '$want'"
	done
	if [ -z "$missing" ]; then
		ok "--info counts planes, spheres, cylinders, cones, primitives," \
		   "csg_nodes"
	else
		bad "--info lacks the lines ${missing#, }"
		sed 's/^/       | /' "$T/stdout"
	fi
else
	bad "--info exits 0 (exit $rc)"
fi

# ---- errors ----------------------------------------------------------------

run_in "$T/bad.scn" - -o "$T/bad.png"
if [ "$rc" -eq 1 ] && grep -q '<stdin>:3:24: ' "$T/stderr" &&
   ! [ -e "$T/bad.png" ]; then
	ok "a malformed scene on stdin: '<stdin>:3:24: ', exit 1, no output"
else
	bad "a malformed scene on stdin: '<stdin>:3:24: ', exit 1, no output" \
	    "(exit $rc)"
fi

run "$T/bad.scn" -o "$T/bad.png"
if [ "$rc" -eq 1 ] && grep -qF "$T/bad.scn:3:24: " "$T/stderr" &&
   ! [ -e "$T/bad.png" ]; then
	ok "a malformed scene file: 'path:3:24: ', exit 1, no output"
else
	bad "a malformed scene file: 'path:3:24: ', exit 1, no output (exit $rc)"
fi

printf 'object sphere { }\nbogus\n' >"$T/bad2.scn"
run_in "$T/bad2.scn" -o "$T/bad.png"
if [ "$rc" -eq 1 ] && grep -q '<stdin>:2:1: ' "$T/stderr"; then
	ok "an unknown statement is placed at '<stdin>:2:1: '"
else
	bad "an unknown statement is placed at '<stdin>:2:1: ' (exit $rc)"
fi

mkdir "$T/keep"
printf 'an earlier picture\n' >"$T/keep/out.png"
cp "$T/keep/out.png" "$T/keep.orig"
run "$T/bad.scn" -o "$T/keep/out.png"
if [ "$rc" -eq 1 ] && cmp -s "$T/keep/out.png" "$T/keep.orig" &&
   no_temps "$T/keep"; then
	ok "a malformed scene leaves an existing output byte-identical"
else
	bad "a malformed scene leaves an existing output byte-identical (exit $rc)"
fi

run "$T/no-such-scene.scn" -o "$T/missing.png"
if [ "$rc" -eq 1 ] && grep -q 'no-such-scene\.scn' "$T/stderr" &&
   ! [ -e "$T/missing.png" ]; then
	ok "a missing scene file exits 1 with a message naming it"
else
	bad "a missing scene file exits 1 with a message naming it (exit $rc)"
fi

if [ -w /dev/full ]; then
	"$VECINO" "$T/small.scn" -o - >/dev/full 2>"$T/stderr" <"$T/null"
	rc=$?
	if [ "$rc" -eq 1 ] && [ -s "$T/stderr" ]; then
		ok "writing to a full standard output exits 1 with a message"
	else
		bad "writing to a full standard output exits 1 with a message" \
		    "(exit $rc)"
	fi
else
	echo "skip - no writable /dev/full"
fi

run "$T/small.scn" -o "$T/no-such-dir/out.png"
if [ "$rc" -eq 1 ] && [ -s "$T/stderr" ] && ! [ -e "$T/no-such-dir" ]; then
	ok "an output in a missing directory exits 1 and creates nothing"
else
	bad "an output in a missing directory exits 1 and creates nothing" \
	    "(exit $rc)"
fi

# The writers write a temporary file beside the output and rename it: the
# file is replaced (a new inode), never rewritten in place.
mkdir "$T/atomic"
echo "not a picture" >"$T/atomic/out.png"
# shellcheck disable=SC2012  # ls -i is the portable way to an inode
inode_old=$(ls -i "$T/atomic/out.png" | awk '{ print $1 }')
run "$T/small.scn" -o "$T/atomic/out.png"
# shellcheck disable=SC2012
inode_new=$(ls -i "$T/atomic/out.png" | awk '{ print $1 }')
if [ "$rc" -eq 0 ] && is_png "$T/atomic/out.png" &&
   [ "$inode_old" != "$inode_new" ] &&
   [ "$(ls -A "$T/atomic")" = out.png ]; then
	ok "an existing output is replaced by rename; no *.tmp* files remain"
else
	bad "an existing output is replaced by rename; no *.tmp* files remain" \
	    "(exit $rc, inode $inode_old -> $inode_new, files: $(ls -A "$T/atomic"))"
fi

(umask 022 && "$VECINO" "$T/small.scn" -o "$T/atomic/new.exr" \
	<"$T/null" >"$T/stdout" 2>"$T/stderr")
rc=$?
# shellcheck disable=SC2012
mode=$(ls -l "$T/atomic/new.exr" 2>/dev/null | cut -c1-10)
if [ "$rc" -eq 0 ] && [ "$mode" = "-rw-r--r--" ] && no_temps "$T/atomic"; then
	ok "a new output's mode follows the umask (-rw-r--r-- under 022)"
else
	bad "a new output's mode follows the umask (exit $rc, mode '$mode')"
fi

# ---- OpenSCAD input ---------------------------------------------------------

csg=$root/tests/openscad/csg.csg
run --info "$csg"
if [ "$rc" -eq 0 ] && grep -qx 'primitives 12' "$T/stdout" && grep -qx 'fov 22.5' "$T/stdout"; then
	ok "a .csg file is read as OpenSCAD's export, with OpenSCAD's camera"
else
	bad "a .csg file is read as OpenSCAD's export, with OpenSCAD's camera (exit $rc)"
fi
cp "$csg" "$T/upper.CSG"
run --info "$T/upper.CSG"
if [ "$rc" -eq 0 ] && grep -qx 'primitives 12' "$T/stdout"; then
	ok "the .csg extension is matched in either case"
else
	bad "the .csg extension is matched in either case (exit $rc)"
fi
run_in "$csg" --format openscad -W 64 -H 48 -o -
if [ "$rc" -eq 0 ] && [ "$(hexbytes "$T/stdout" 0 8)" = 89504e470d0a1a0a ]; then
	ok "--format openscad reads standard input and the picture goes out as PNG"
else
	bad "--format openscad reads standard input and the picture goes out as PNG (exit $rc)"
fi
rm -f "$T/osc.exr"
run_in "$csg" --input-format openscad --format exr -W 64 -H 48 -o "$T/osc.exr"
if [ "$rc" -eq 0 ] && is_exr "$T/osc.exr"; then
	ok "--input-format openscad with --format exr: input and output formats apart"
else
	bad "--input-format openscad with --format exr: input and output formats apart (exit $rc)"
fi
run_in "$csg" --info
if [ "$rc" -eq 1 ] && grep -qx "<stdin>:1:1: unexpected 'difference'" "$T/stderr"; then
	ok "standard input is the scene language unless told otherwise"
else
	bad "standard input is the scene language unless told otherwise (exit $rc)"
fi
run --input-format scn --info "$csg"
expect_rc 1 "--input-format scn reads a .csg file as the scene language"
printf 'cube(1);\nresize(newsize = 1);\n' >"$T/bad.csg"
run --info "$T/bad.csg"
if [ "$rc" -eq 1 ] && grep -qx "$T/bad.csg:2:1: unsupported OpenSCAD construct 'resize'" "$T/stderr"; then
	ok "an unsupported OpenSCAD construct is reported at its place"
else
	bad "an unsupported OpenSCAD construct is reported at its place (exit $rc)"
fi
run --info --skip-unsupported "$T/bad.csg"
if [ "$rc" -eq 0 ] && grep -qx 'primitives 1' "$T/stdout" \
   && grep -qx "$T/bad.csg:2:1: warning: skipped unsupported OpenSCAD construct 'resize'" "$T/stderr"; then
	ok "--skip-unsupported renders the rest and names what it left out"
else
	bad "--skip-unsupported renders the rest and names what it left out (exit $rc)"
fi
printf 'cylinder(r = 1, h = 1, $fn = 6);\n' >"$T/hex.csg"
run --info "$T/hex.csg"
out_auto=$(grep '^planes' "$T/stdout")
run --info --facets exact "$T/hex.csg"
if [ "$out_auto" = "planes 12" ] && grep -qx 'planes 2' "$T/stdout" \
   && grep -qx 'cylinders 1' "$T/stdout"; then
	ok "--facets: a hexagon (6 sides in a box) by default, the true cylinder with exact"
else
	bad "--facets: a hexagon (6 sides in a box) by default, the true cylinder with exact ($out_auto)"
fi
run --facets round "$T/hex.csg"
expect_rc 2 "--facets round is a usage error"
run --look openscad --light 10,-10,10,1,1,1 --background 0.5,0.5,0.5 -W 32 -H 24 -o "$T/look.png" "$T/hex.csg"
expect_rc 0 "--look openscad, --light and --background render a model"
run --look povray "$T/hex.csg"
expect_rc 2 "--look povray is a usage error"
run --light 1,2 "$T/hex.csg"
expect_rc 2 "--light with two numbers is a usage error"
run -W 32 -H 24 -o "$T/nofloor.png" "$T/hex.csg"
run --floor -1,0.2,0.3,0.9 -W 32 -H 24 -o "$T/floor.png" "$T/hex.csg"
if [ "$rc" -eq 0 ] && is_png "$T/floor.png" && ! cmp -s "$T/floor.png" "$T/nofloor.png"; then
	ok "--floor puts a floor under a model"
else
	bad "--floor puts a floor under a model (exit $rc)"
fi
run --floor 0,1 "$T/hex.csg"
expect_rc 2 "--floor with two numbers is a usage error"
rm -f "$T/floor_scn.png"
run --floor 0 -o "$T/floor_scn.png" "$T/small.scn"
if [ "$rc" -eq 2 ] && grep -q 'for OpenSCAD models' "$T/stderr" && ! [ -e "$T/floor_scn.png" ]; then
	ok "--floor with a scene file is a usage error, and writes nothing"
else
	bad "--floor with a scene file is a usage error, and writes nothing (exit $rc)"
fi
run --input-format png "$csg"
expect_rc 2 "--input-format png is a usage error"
run --info --eye 10,-10,10 --fov 30 "$csg"
if [ "$rc" -eq 0 ] && grep -qx 'eye 10 -10 10' "$T/stdout" && grep -qx 'fov 30' "$T/stdout"; then
	ok "--eye and --fov override OpenSCAD's camera"
else
	bad "--eye and --fov override OpenSCAD's camera (exit $rc)"
fi

# ---- the scenes of scenes/ ------------------------------------------------

nscenes=0
for f in "$root"/scenes/*.scn; do
	[ -f "$f" ] || continue
	nscenes=$((nscenes + 1))
	rm -f "$T/scene.png"
	run "$f" -W 64 -H 48 -o "$T/scene.png"
	if [ "$rc" -eq 0 ] && is_png "$T/scene.png" && ! [ -s "$T/stderr" ]; then
		ok "scenes/${f##*/} renders at 64x48"
	else
		bad "scenes/${f##*/} renders at 64x48 (exit $rc)"
	fi
done
if [ "$nscenes" -eq 0 ]; then
	bad "scenes/ holds no *.scn file"
fi

finish
