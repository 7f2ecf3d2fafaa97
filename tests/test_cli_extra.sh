#!/bin/sh
# test_cli_extra.sh - the vecino command in scripts and at a terminal: the
# progress bar (drawn on a terminal only, silenced by --quiet, at most
# about ten redraws a second), pipelines through standard input and
# output, --stats=json and what its counters prove of the optical model
# (issue 14), and the man pages covering every option of src/cli/args.c
# and every reserved word of the scene language.
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_cli_extra.sh
# A terminal is made with util-linux script(1) or python3's pty module;
# without either the terminal cases are skipped.  Prints one "ok", "FAIL"
# or "skip" line a case; exits 1 when any case failed.

tl_name=test_cli_extra
need_vecino=1
. "$(dirname "$0")/testlib.sh"

# count STRING: how many words in it.
count() {
	printf '%s\n' "$1" | wc -w | tr -d ' '
}

# run ARGS...: vecino with standard input from /dev/null and no terminal;
# sets rc, leaves the output in $T/stdout and $T/stderr.
run() {
	"$VECINO" "$@" <"$T/null" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

: >"$T/null"
scene=$root/scenes/bottle.scn
if ! [ -f "$scene" ]; then
	echo "test_cli_extra.sh: no $scene" >&2
	exit 1
fi

# ---- a terminal ------------------------------------------------------------

# in_pty OUT ARGS...: runs vecino ARGS with standard input and standard
# error on a new terminal and standard output to $T/stdout; what reached
# the terminal goes to OUT.  Sets rc.  Returns 1 when no terminal can be
# made.
pty_tool=
if command -v python3 >/dev/null 2>&1 &&
   python3 -c 'import pty, os' >/dev/null 2>&1; then
	pty_tool=python3
elif script --version 2>/dev/null | grep -q util-linux; then
	pty_tool=script
fi

in_pty() {
	in_pty_out=$1
	shift
	# the command, quoted once, in a file: neither tool needs to quote it
	{
		printf 'exec'
		for a in "$VECINO" "$@"; do
			printf " '%s'" "$(printf '%s' "$a" | sed "s/'/'\\\\''/g")"
		done
		printf ' >"%s"\n' "$T/stdout"
	} >"$T/cmd.sh"
	case $pty_tool in
	python3)
		cat >"$T/in_pty.py" <<'EOF'
import os, pty, sys
pid, fd = pty.fork()
if pid == 0:
    os.execvp("sh", ["sh", sys.argv[1]])
out = b""
while True:
    try:
        data = os.read(fd, 65536)
    except OSError:          # EIO: the child closed the terminal
        break
    if not data:
        break
    out += data
_, status = os.waitpid(pid, 0)
sys.stdout.buffer.write(out)
sys.exit(os.WEXITSTATUS(status) if os.WIFEXITED(status) else 128)
EOF
		python3 "$T/in_pty.py" "$T/cmd.sh" >"$in_pty_out" <"$T/null"
		rc=$?
		;;
	script)
		script -qec "sh '$T/cmd.sh'" /dev/null >"$in_pty_out" <"$T/null"
		rc=$?
		;;
	*)
		return 1
		;;
	esac
	return 0
}

cr=$(printf '\r')
big="-W 640 -H 480 --tile 16"
# shellcheck disable=SC2086  # $big is split on purpose
if in_pty "$T/tty" $big --threads 1 "$scene" -o "$T/tty.png"; then
	ntiles=$(( (640 / 16) * (480 / 16) ))
	if [ "$rc" -eq 0 ] && is_png "$T/tty.png" &&
	   grep -q "\] 100% $ntiles/$ntiles tiles, [0-9:]* elapsed, ~[0-9:]* left" "$T/tty" &&
	   grep -q "^$cr\[[#.]*\] " "$T/tty"; then
		ok "on a terminal ($pty_tool) stderr shows the bar: 100%" \
		   "$ntiles/$ntiles tiles, elapsed, time left"
	else
		bad "on a terminal ($pty_tool) stderr shows the bar (exit $rc)"
		od -c "$T/tty" | sed 's/^/       | /' | head -20
	fi
	# After the last redraw: carriage return, blanks, carriage return.
	if [ "$(tail -c 1 "$T/tty")" = "$cr" ] &&
	   tr '\r' '\n' <"$T/tty" | tail -n 1 | grep -q '^  *$'; then
		ok "the bar is wiped off its line at the end"
	else
		bad "the bar is not wiped off its line at the end"
	fi

	# the throttle: redraws against the render time that --stats=json gives
	# shellcheck disable=SC2086
	in_pty "$T/tty2" $big --threads 1 --stats=json "$scene" -o "$T/tty.png"
	redraws=$(tr '\r' '\n' <"$T/tty2" | grep -c '^\[[#.]*\] ')
	secs=$(sed -n 's/.*"seconds":\([0-9.]*\),.*/\1/p' "$T/tty2")
	if [ "$rc" -eq 0 ] && [ -n "$secs" ] && [ "$redraws" -ge 1 ] &&
	   awk -v n="$redraws" -v s="$secs" 'BEGIN { exit !(n <= 10 * s + 3) }'
	then
		ok "$redraws redraws in $secs s: at most ~10 a second"
	else
		bad "$redraws redraws in '$secs' s: more than ~10 a second (exit $rc)"
	fi

	# shellcheck disable=SC2086
	in_pty "$T/tty3" $big --quiet "$scene" -o "$T/tty.png"
	if [ "$rc" -eq 0 ] && ! [ -s "$T/tty3" ] && is_png "$T/tty.png"; then
		ok "--quiet on a terminal: nothing on stderr"
	else
		bad "--quiet on a terminal: nothing on stderr (exit $rc," \
		    "$(wc -c <"$T/tty3" | tr -d ' ') bytes)"
	fi

	in_pty "$T/tty4" -q "$T/no-such.scn" -o "$T/tty.png"
	if [ "$rc" -eq 1 ] && grep -q 'no-such\.scn' "$T/tty4"; then
		ok "-q keeps error messages"
	else
		bad "-q keeps error messages (exit $rc)"
	fi
else
	skip "no util-linux script(1) nor python3 pty: terminal cases"
fi

# shellcheck disable=SC2086
run $big "$scene" -o "$T/notty.png"
if [ "$rc" -eq 0 ] && ! [ -s "$T/stderr" ] && is_png "$T/notty.png"; then
	ok "without a terminal: stderr is empty"
else
	bad "without a terminal: stderr is empty (exit $rc)"
fi

# ---- pipelines -------------------------------------------------------------

# shellcheck disable=SC2002  # a pipe on purpose: input that cannot seek
sig=$(cat "$scene" | "$VECINO" - -W 64 -H 48 -o - 2>"$T/stderr" |
      od -An -tx1 -N24 | tr -d ' \n')
if [ "$sig" = 89504e470d0a1a0a0000000d494844520000004000000030 ]; then
	ok "cat scene | vecino - -o - | od: PNG signature, IHDR 64x48"
else
	bad "cat scene | vecino - -o - | od: got '$sig'"
fi

# The input from a pipe, the picture to a pipe, the PNG read back whole,
# by ImageMagick's convert (not by a stand-in of that name that cannot
# write a JPEG).
if command -v convert >/dev/null 2>&1 &&
   convert -version 2>/dev/null | grep -q '^Version: ImageMagick'; then
	# shellcheck disable=SC2002
	cat "$scene" | "$VECINO" -W 64 -H 48 -o - 2>"$T/stderr" |
		convert - "$T/pipe.jpg" 2>>"$T/stderr"
	size=
	command -v identify >/dev/null 2>&1 &&
		size=$(identify -format '%wx%h' "$T/pipe.jpg" 2>/dev/null)
	if [ "$(hexbytes "$T/pipe.jpg" 0 3)" = ffd8ff ] &&
	   { [ -z "$size" ] || [ "$size" = 64x48 ]; }; then
		ok "cat scene | vecino -o - | convert - x.jpg: a JPEG${size:+ of $size}"
	else
		bad "cat scene | vecino -o - | convert - x.jpg (size '$size')"
	fi
else
	skip "ImageMagick convert is absent: the convert pipeline"
fi

# shellcheck disable=SC2002
cat "$scene" | "$VECINO" -W 64 -H 48 --format exr -o - 2>"$T/stderr" |
	cat >"$T/pipe.exr"
if [ "$(hexbytes "$T/pipe.exr" 0 4)" = 762f3101 ]; then
	ok "cat scene | vecino --format exr -o - | cat: an EXR"
else
	bad "cat scene | vecino --format exr -o - | cat: no EXR magic"
fi

# ---- --stats=json ----------------------------------------------------------

if command -v python3 >/dev/null 2>&1; then
	run --stats=json --schedule 212 -W 96 -H 64 "$scene" -o "$T/json.png"
	if [ "$rc" -eq 0 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] &&
	   python3 -m json.tool "$T/stderr" >"$T/pretty" 2>"$T/jsonerr"; then
		ok "--stats=json prints one line of valid JSON (python3 -m json.tool)"
	else
		bad "--stats=json prints one line of valid JSON (exit $rc)"
		sed 's/^/       | /' "$T/jsonerr" 2>/dev/null
	fi

	# Every field of vc_stats and of vc_level_stats in the header is a
	# key; the level table has levels + 1 rows; pixels is width * height.
	fields() {
		sed -n "/^typedef struct $1 {/,/^} $1;/p" "$root/include/vecino.h" |
			sed -n 's/^[[:space:]]*[a-z_0-9]* \([a-z_]*\)\(\[[A-Z_ +0-9]*\]\)\{0,1\};.*/\1/p'
	}
	top=$(fields vc_stats | tr '\n' ' ')
	per=$(fields vc_level_stats | tr '\n' ' ')
	algs=$(sed -n 's/^[[:space:]]*VC_ALG_\([A-Z]*\),.*/\1/p' "$root/include/vecino.h" |
	       grep -vx COUNT | tr 'A-Z\n' 'a-z ')
	algs=${algs% }
	cat >"$T/check.py" <<'EOF'
import json, sys
st = json.load(open(sys.argv[1]))
top, per, algs = sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split()
bad = [k for k in top if k not in st]
bad += ["level." + k for k in per if any(k not in l for l in st.get("level", []))]
if not top or not per:
    bad.append("(no fields read from vecino.h)")
if not algs:
    bad.append("(no VC_ALG_ constants read from vecino.h)")
if len(st.get("level", [])) != st.get("levels", -2) + 1:
    bad.append("level rows != levels + 1")
elif any(set(l["points"]) != set(algs) for l in st["level"]):
    bad.append("level.points keys")
if st.get("pixels") != st.get("width", 0) * st.get("height", 0):
    bad.append("pixels != width * height")
if sum(sum(l["points"].values()) for l in st.get("level", [])) != st.get("pixels"):
    bad.append("the points of the levels do not add up to pixels")
print(" ".join(bad))
sys.exit(1 if bad else 0)
EOF
	if python3 "$T/check.py" "$T/stderr" "$top" "$per" "$algs" >"$T/check" 2>&1
	then
		ok "--stats=json has every field of vc_stats ($(count "$top"))," \
		   "of vc_level_stats per level ($(count "$per")) and the" \
		   "points of every algorithm ($algs)"
	else
		bad "--stats=json lacks or mismatches: $(cat "$T/check")"
	fi
else
	skip "python3 is absent: --stats=json not validated"
fi

run --stats=text -W 32 -H 24 "$scene" -o "$T/text.png"
cp "$T/stderr" "$T/text1"
run --stats -W 32 -H 24 "$scene" -o "$T/text.png"
if [ "$rc" -eq 0 ] && grep -q 'surface tests' "$T/stderr" &&
   [ "$(grep -vc seconds "$T/stderr")" -eq "$(grep -vc seconds "$T/text1")" ]
then
	ok "--stats and --stats=text print the same text report"
else
	bad "--stats and --stats=text print the same text report (exit $rc)"
fi

run --stats=xml "$scene" -o "$T/xml.png"
if [ "$rc" -eq 2 ] && grep -q "stats format 'xml'" "$T/stderr" &&
   ! [ -e "$T/xml.png" ]; then
	ok "--stats=xml exits 2 and writes nothing"
else
	bad "--stats=xml exits 2 and writes nothing (exit $rc)"
fi

run --stats=json --quiet -W 32 -H 24 "$scene" -o "$T/q.png"
if [ "$rc" -eq 0 ] && grep -q '"pixels":768' "$T/stderr"; then
	ok "--quiet does not silence --stats=json"
else
	bad "--quiet does not silence --stats=json (exit $rc)"
fi

# ---- what the counters prove (issue 14) ------------------------------------

# json_field NAME: the value of "NAME": in $T/stderr.
json_field() {
	sed -n "s/.*\"$1\":\([0-9]*\).*/\1/p" "$T/stderr"
}

# A scene of plain materials with shadows off: no secondary ray, no
# shadow ray, no AOV buffer.
run --stats=json -q --no-shadows -W 64 -H 48 "$scene" -o "$T/plain.png"
if [ "$rc" -eq 0 ] && [ "$(json_field secondary_rays)" = 0 ] &&
   [ "$(json_field secondary_surface_tests)" = 0 ] &&
   [ "$(json_field shadow_rays)" = 0 ] && [ "$(json_field aov_buffers)" = 0 ] &&
   [ "$(json_field rays)" -gt 0 ]; then
	ok "plain materials, shadows off, no --aov: 0 secondary rays, 0 shadow rays, 0 AOV buffers"
else
	bad "plain materials, shadows off, no --aov: counters (exit $rc): $(head -c 300 "$T/stderr")"
fi
run --stats=json -q --shadows --aov z,normal,id -W 64 -H 48 "$scene" -o "$T/aov.exr"
if [ "$rc" -eq 0 ] && [ "$(json_field secondary_rays)" = 0 ] &&
   [ "$(json_field shadow_rays)" -gt 0 ] && [ "$(json_field aov_buffers)" = 3 ]; then
	ok "shadows on and three AOVs asked: shadow rays counted, 3 AOV buffers, still 0 secondary rays"
else
	bad "shadows on and three AOVs asked: counters (exit $rc)"
fi

# Mirrors and glass: secondary rays of every kind, each kind beside the
# total, shadow rays through the glass.
cat >"$T/glass.scn" <<'SCN'
image 64 48
camera { eye 0 -8 3  target 0 0 0.8  fov 40 }
light { position 5 -6 9 }
shadows
material mirror { color 0.1 0.1 0.1 reflection 0.8 0.8 0.8 }
material glass { color 0 0 0 ambient 0 diffuse 0 reflection 1 1 1
                 transmission 1 1 1 ior 1.5 fresnel }
object box { min -4 -4 -0.5 max 4 4 0 } { material mirror }
object sphere { center -1.2 0 1 radius 1 } { material glass }
object box { min 0.5 -0.8 0 max 2.1 0.8 1.6 } { material glass rotate 0 0 30 }
SCN
run --stats=json -q "$T/glass.scn" -o "$T/glass.png"
sec=$(json_field secondary_rays); rl=$(json_field reflection_rays)
rr=$(json_field refraction_rays); ri=$(json_field internal_reflection_rays)
if [ "$rc" -eq 0 ] && [ "$rl" -gt 0 ] && [ "$rr" -gt 0 ] && [ "$ri" -gt 0 ] &&
   [ "$sec" -eq $((rl + rr + ri)) ] && [ "$(json_field shadow_transmissions)" -gt 0 ]; then
	ok "mirror and glass: secondary_rays $sec = $rl reflected + $rr refracted + $ri internal"
else
	bad "mirror and glass: secondary ray counters (exit $rc): $sec $rl $rr $ri"
fi
run --stats=json -q --schedule 000 "$T/glass.scn" -o "$T/glass000.png"
if [ "$rc" -eq 0 ] && cmp -s "$T/glass.png" "$T/glass000.png" &&
   [ "$(json_field secondary_rays)" = "$sec" ]; then
	ok "mirror and glass: the exact default is 000's picture, with as many secondary rays"
else
	bad "mirror and glass: the exact default differs from 000 (exit $rc)"
fi

# --material gives an OpenSCAD model's materials optics; words it does
# not know are a usage error.
csg=$root/tests/openscad/color.csg
run --stats=json -q -W 64 -H 48 "$csg" -o "$T/m0.png"
m0=$(json_field secondary_rays)
run --stats=json -q -W 64 -H 48 --material 'reflection 0.3 0.3 0.3, fresnel ior 1.5' \
    "$csg" -o "$T/m1.png"
if [ "$rc" -eq 0 ] && [ "$m0" = 0 ] && [ "$(json_field reflection_rays)" -gt 0 ]; then
	ok "--material gives an OpenSCAD model mirrors (0 secondary rays without it)"
else
	bad "--material on an OpenSCAD model (exit $rc, $m0 secondary rays without)"
fi
run --material 'shiny 1' "$csg" -o "$T/m2.png"
if [ "$rc" -eq 2 ] && grep -q -- "--material needs" "$T/stderr" && ! [ -e "$T/m2.png" ]; then
	ok "--material with an unknown word exits 2 and writes nothing"
else
	bad "--material with an unknown word (exit $rc)"
fi

# ---- the man pages ---------------------------------------------------------

: >"$T/stderr"

# Every long option of src/cli/args.c's getopt_long table as 'Fl \-name' in
# vecino(1) (mdoc escapes each '-'), and every short one as 'Fl x'.
man1=$root/man/vecino.1
longs=$(sed -n 's/^[[:space:]]*{ *"\([a-z0-9-]*\)",.*/\1/p' "$root/src/cli/args.c")
shorts=$(sed -n 's/.*getopt_long([^"]*"\([^"]*\)".*/\1/p' "$root/src/cli/args.c" |
         tr -d ':' | fold -w 1)
missing=
for o in $longs; do
	esc=$(printf '%s' "$o" | sed 's/-/\\\\-/g')
	grep -Eq "Fl \\\\-$esc([^a-z0-9\\\\]|\$)" "$man1" || missing="$missing --$o"
done
for o in $shorts; do
	grep -Eq "Fl $o([^a-zA-Z0-9]|\$)" "$man1" || missing="$missing -$o"
done
if [ -z "$longs" ]; then
	bad "cannot read the option table of src/cli/args.c"
elif [ -z "$missing" ]; then
	ok "vecino(1) documents all $(count "$longs") long and" \
	   "$(count "$shorts") short options of src/cli/args.c"
else
	bad "vecino(1) does not document:$missing"
fi

if grep -q '^\.It Fl \\-stats' "$man1" && grep -q 'Cm json' "$man1"; then
	ok "vecino(1) documents --stats=json"
else
	bad "vecino(1) does not document --stats=json"
fi

# Every reserved word of the lexer on a macro line of vecino(5).
man5=$root/man/vecino.5
words=$(sed -n '/^static const char \*const reserved\[\]/,/^};/p' "$root/lang/lex.c" |
        grep -o '"[a-z_]*"' | tr -d '"')
missing=
for w in $words; do
	grep -Eq "^\..*(^|[^a-z_])$w([^a-z_]|\$)" "$man5" || missing="$missing $w"
done
if [ -z "$words" ]; then
	bad "cannot read the reserved words of lang/lex.c"
elif [ -z "$missing" ]; then
	ok "vecino(5) covers all $(count "$words") reserved words of the language"
else
	bad "vecino(5) does not mention:$missing"
fi

finish
