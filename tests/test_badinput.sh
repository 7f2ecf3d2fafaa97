#!/bin/sh
# test_badinput.sh - every class of bad input gets one clear message with
# its place, exit status 1 and no output: no new file, an existing output
# byte-identical, no temporary file left.  Then nothing is lost when the
# write fails (a full device, a file-size limit) or a signal interrupts
# the render (status 128 + the signal, no temporary file, no output).
#
# Usage, from the repository root:
#   VECINO=build/vecino sh tests/test_badinput.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_badinput
need_vecino=1
. "$(dirname "$0")/testlib.sh"

mkdir "$T/out" || exit 1
printf 'an earlier picture\n' >"$T/keep.orig"

# reject DESC WANT [ARGS...]: the scene in $T/in, read from standard input
# (name <stdin>), must fail with status 1, standard error exactly the one
# line WANT, nothing on standard output, no new output file and no
# temporary file; and an existing output must stay byte-identical.
# ARGS go before the scene argument.
reject() {
	reject_desc=$1
	reject_want=$2
	shift 2
	reject_run "$reject_desc" "$reject_want" - "$@"
}

# reject_file DESC WANT [ARGS...]: the same with the scene given as the
# file $T/in, so WANT starts with "$T/in:".
reject_file() {
	reject_desc=$1
	reject_want=$2
	shift 2
	reject_run "$reject_desc" "$reject_want" "$T/in" "$@"
}

reject_run() {
	rr_desc=$1
	rr_want=$2
	rr_scene=$3
	shift 3
	rm -f "$T/out/new.png"
	"$VECINO" "$@" "$rr_scene" -o "$T/out/new.png" <"$T/in" \
		>"$T/stdout" 2>"$T/stderr"
	rc=$?
	rr_got=$(cat "$T/stderr")
	rr_lines=$(wc -l <"$T/stderr")
	if [ "$rc" -ne 1 ]; then
		bad "$rr_desc: exit $rc, want 1"
	elif [ "$rr_got" != "$rr_want" ] || [ "$rr_lines" -ne 1 ]; then
		bad "$rr_desc: stderr is not the one line '$rr_want'"
	elif [ -s "$T/stdout" ]; then
		bad "$rr_desc: wrote to standard output"
	elif [ -e "$T/out/new.png" ] || ! no_temps "$T/out"; then
		bad "$rr_desc: left an output or temporary file: $(ls -A "$T/out")"
	else
		cp "$T/keep.orig" "$T/out/keep.png"
		"$VECINO" "$@" "$rr_scene" -o "$T/out/keep.png" <"$T/in" \
			>"$T/stdout" 2>"$T/stderr"
		rc=$?
		if [ "$rc" -eq 1 ] && cmp -s "$T/out/keep.png" "$T/keep.orig" &&
		   no_temps "$T/out"; then
			ok "$rr_desc: '$rr_want'"
		else
			bad "$rr_desc: with an existing output: exit $rc," \
			    "or the output changed, or temporary files remain"
		fi
		rm -f "$T/out/keep.png"
	fi
}

# text STRING: the scene is the printf(1) format STRING (\n, \ooo).
text() {
	# shellcheck disable=SC2059  # the escapes are the point
	printf "$1" >"$T/in"
}

# ---- syntax ----------------------------------------------------------------

text 'object sphere { radius 1 }\nfrobnicate 3\n'
reject "an unknown keyword" "<stdin>:2:1: unexpected 'frobnicate'"
text 'object sphere { radius 1 wobble 2 }'
reject "an unknown keyword in a block" \
	"<stdin>:1:26: unexpected 'wobble' in sphere"
text 'object union {\n  sphere { radius 1 }\n'
reject "a missing brace" \
	"<stdin>:3:1: '}' expected (to close '{' at line 1 col 14) near <eof>"
text 'solid a = union {\n  sphere {}\nobject a\n'
reject "a missing brace before the next statement" \
	"<stdin>:3:1: '}' expected (to close '{' at line 1 col 17) near 'object'"
text 'object sphere { radius 1 } }'
reject "an extra brace" "<stdin>:1:28: unexpected '}'"
text 'object sphere { radius 1.2.3 }'
reject "a bad number" "<stdin>:1:24: malformed number near '1.2.3'"
reject_file "a bad number, from a file" \
	"$T/in:1:24: malformed number near '1.2.3'"
text 'object sphere { radius 3x }'
reject "a number glued to a word" "<stdin>:1:24: malformed number near '3x'"
text 'object box { max 1 1 1e999 }'
reject "a number beyond a double" \
	"<stdin>:1:22: number out of range near '1e999'"

# ---- NaN and infinity in every kind of field --------------------------------

# Each template has its value at '@', on line 1; the place is computed
# from the template, the message is fixed by the value.
for tmpl in 'image @ 48' 'image 64 @' 'background 0 @ 0' 'ambient @' \
	'shadows on camera { eye 0 -5 0  target 0 0 0  fov @ }' \
	'camera { eye 0 -5 @  target 0 0 0 }' 'camera { eye 0 -5 0  target 0 0 0  up 0 @ 1 }' \
	'light { position 0 0 @ }' 'light { position 0 0 9  color 1 @ 1 }' \
	'material m { color @ 0 0 }' 'material m { ambient @ }' 'material m { diffuse @ }' \
	'object sphere { center 0 @ 0 }' 'object sphere { radius @ }' \
	'object cylinder { from 0 0 @ }' 'object cylinder { radius @ }' \
	'object cone { to @ 0 1 }' 'object cone { radius 1 @ }' \
	'object box { min @ 0 0 }' 'object box { max 1 1 @ }' \
	'object plane { normal 0 @ 1 }' 'object plane { offset @ }' \
	'object sphere { translate @ 0 0 }' 'object sphere { rotate 0 @ 0 }' \
	'object sphere { scale @ }' 'object sphere { scale 1 1 @ }' \
	'object sphere { color 1 @ 1 }' 'object sphere {} { translate 0 0 @ }'
do
	col=$(printf '%s\n' "$tmpl" | awk '{ print index($0, "@") }')
	for v in nan inf NaN INF infinity 1e400 -1e400 -inf; do
		printf '%s\nobject sphere {}\n' "$tmpl" | sed "1s/@/$v/" >"$T/in"
		case $v in
		-inf) want="<stdin>:1:$col: unexpected character '-'" ;;
		*e400) want="<stdin>:1:$col: number out of range near '$v'" ;;
		*) want="<stdin>:1:$col: number expected near '$v'" ;;
		esac
		reject "'$tmpl' with $v" "$want"
	done
done

# ---- values out of their domain -------------------------------------------

text 'object sphere { radius -1 }'
reject "a negative radius" "<stdin>:1:8: sphere: radius must be > 0"
text 'object sphere {\n  radius 0\n}'
reject "a zero radius" "<stdin>:1:8: sphere: radius must be > 0"
text 'object union { sphere {} cylinder { radius -0.5 } }'
reject "a negative cylinder radius" \
	"<stdin>:1:26: cylinder: radius must be > 0"
text 'object cone { radius 0 0 }'
reject "a cone with both radii 0" \
	"<stdin>:1:8: cone: radii must be >= 0 and not both 0"
text 'object cone { radius -1 1 }'
reject "a cone with a negative radius" \
	"<stdin>:1:8: cone: radii must be >= 0 and not both 0"
text 'object cylinder { from 1 2 3  to 1 2 3 }'
reject "a zero-length cylinder" \
	"<stdin>:1:8: cylinder: 'from' and 'to' are the same point"
text 'object cone { from 0 0 1  to 0 0 1  radius 1 0 }'
reject "a zero-length cone" \
	"<stdin>:1:8: cone: 'from' and 'to' are the same point"
text 'object box { min 0 0 0  max 1 0 1 }'
reject "a flat box" \
	"<stdin>:1:8: box: 'min' must be below 'max' on every axis"
text 'object plane { normal 0 0 0 }'
reject "a zero plane normal" "<stdin>:1:8: plane: normal must be non-zero"
text 'object sphere { scale 0 }'
reject "a zero scale" "<stdin>:1:17: scale: factors must be non-zero"
text 'object sphere {} { scale 1 0 1 }'
reject "a zero scale on one axis" \
	"<stdin>:1:20: scale: factors must be non-zero"
text 'object sphere { scale 1e-200 }'
reject "a scale whose transform is singular in doubles" \
	"<stdin>:1:17: transform is singular (zero scale?)"
text 'object sphere { color 1 -1 1 }'
reject "a negative colour" "<stdin>:1:17: color: components must be >= 0"
text 'camera { eye 0 0 0  target 0 0 0 }\nobject sphere {}'
reject "a camera looking at itself" \
	"<stdin>:1:1: camera: eye and target are the same point"
text 'camera { eye 0 -5 0  target 0 0 0  fov 180 }\nobject sphere {}'
reject "a fov of 180" \
	"<stdin>:1:1: camera: fov must be between 0 and 180 degrees"
text 'image 64.5 48\nobject sphere {}'
reject "a fractional image size" \
	"<stdin>:1:1: image: width and height must be positive integers"
text 'image 0 48\nobject sphere {}'
reject "a zero image width" \
	"<stdin>:1:1: image: width and height must be positive integers"

# ---- names -------------------------------------------------------------------

text 'object foo'
reject "an undefined solid" "<stdin>:1:8: undefined solid 'foo'"
text 'object sphere { material steel }'
reject "an undefined material" "<stdin>:1:26: undefined material 'steel'"
text 'solid a = sphere {}\nsolid a = box {}\nobject a'
reject "a duplicate solid" \
	"<stdin>:2:7: duplicate solid 'a' (first defined at line 1)"
text 'material m {}\n\nmaterial m { color 1 0 0 }\nobject sphere {}'
reject "a duplicate material" \
	"<stdin>:3:10: duplicate material 'm' (first defined at line 1)"
text 'solid a = union { sphere {} a }\nobject a'
reject "a solid defined in terms of itself" \
	"<stdin>:1:29: undefined solid 'a'"
text 'solid a = difference { box {} b }\nsolid b = union { a }\nobject b'
reject "two solids defined in terms of each other" \
	"<stdin>:1:31: undefined solid 'b'"
text 'solid sphere = sphere {}'
reject "a keyword as a name" "<stdin>:1:7: name expected near 'sphere'"
text 'image 640 480\nobject sphere {}\nimage 64 48'
reject "a setting given twice" \
	"<stdin>:3:1: duplicate 'image' (first given at line 1)"

# ---- sizes -----------------------------------------------------------------

text 'image 100000 100000\nobject sphere {}'
reject "an image of 10^10 pixels" "<stdin>:1:1: image too large"
text 'image 32769 32768\nobject sphere {}'
reject "an image one row beyond 2^30 pixels" "<stdin>:1:1: image too large"
text 'object sphere {}'
reject "-W 100000 -H 100000" "vecino: image too large (limit 2^30 pixels)" \
	-W 100000 -H 100000
reject "-W 32769 on a 32768x32768 scene" \
	"vecino: image too large (limit 2^30 pixels)" -W 32769 -H 32768

# 41 lines that stand for 2^40 spheres: refused before compiling.
{
	echo 'solid a0 = sphere {}'
	i=1
	while [ $i -le 40 ]; do
		echo "solid a$i = union { a$((i - 1))  a$((i - 1)) { translate 1 0 0 } }"
		i=$((i + 1))
	done
	echo 'object a40'
} >"$T/in"
reject "2^40 primitives through shared solids" \
	"vecino: scene too large: more than 1048576 primitives once shared solids are expanded"

# A size within the limit whose framebuffer cannot be allocated: under a
# 1 GiB address-space limit a 16384x16384 image (4 GiB of RGBA) fails
# before any rendering.  Sanitizer builds need more address space than
# any such limit to start at all: then this is skipped.
if sh -c 'ulimit -v 1048576 && exec "$0" --version' "$VECINO" >/dev/null 2>&1
then
	text 'object sphere {}'
	# shellcheck disable=SC3045  # not POSIX, but the probe above ran it
	(ulimit -v 1048576 && exec "$VECINO" -W 16384 -H 16384 - \
		-o "$T/out/new.png" <"$T/in" >"$T/stdout" 2>"$T/stderr")
	rc=$?
	want="vecino: out of memory for a 16384x16384 image"
	if [ "$rc" -eq 1 ] && [ "$(cat "$T/stderr")" = "$want" ] &&
	   ! [ -e "$T/out/new.png" ] && no_temps "$T/out"; then
		ok "a framebuffer that cannot be allocated: '$want'"
	else
		bad "a framebuffer that cannot be allocated: exit $rc, want 1 and '$want'"
	fi
else
	echo "skip - cannot run vecino under ulimit -v (a sanitizer build?)"
fi

# ---- empty and binary input ------------------------------------------------

: >"$T/in"
reject "an empty scene" "<stdin>:1:1: scene has no objects"
text '# only a comment\n\n'
reject "a scene of comments" "<stdin>:3:1: scene has no objects"
text 'image 64 48\nlight { position 0 0 9 }\n'
reject "settings without objects" "<stdin>:3:1: scene has no objects"
text '\211PNG\r\n\032\n\000\000\000\rIHDR'
reject "binary garbage (a PNG header)" "<stdin>:1:1: unexpected character '\\x89'"
text 'object sphere {}\n\377\376\375'
reject "binary garbage after a scene" "<stdin>:2:1: unexpected character '\\xff'"
text 'object sphere {}\000'
reject "a NUL byte" "<stdin>:1:17: unexpected character '\\x00'"
reject_file "a NUL byte, from a file" "$T/in:1:17: unexpected character '\\x00'"
text '# a comment with a \000 in it\nobject sphere {}'
reject "a NUL byte in a comment" "<stdin>:1:20: unexpected character '\\x00'"
text 'object sphere { radius 1\033[0m }'
reject "a control character" "<stdin>:1:25: unexpected character '\\x1b'"

# ---- 100 MB of input -----------------------------------------------------

# 1,638,400 comment lines of 64 bytes (100 MiB), then a bad token.
line='# a hundred megabytes of comments, every line sixty-four bytes.'
yes "$line" | head -n 1638400 >"$T/in"
printf 'object sphere { radius @ }\n' >>"$T/in"
t0=$(date +%s)
reject_file "100 MiB of comments, then a bad character" \
	"$T/in:1638401:24: unexpected character '@'"
t1=$(date +%s)
if [ $((t1 - t0)) -le 60 ]; then
	ok "100 MiB of comments rejected (twice) in $((t1 - t0)) s (limit 60 s)"
else
	bad "100 MiB of comments took $((t1 - t0)) s, more than 60 s"
fi

# 100 MiB of blanks on one line, then a word that is no statement.
head -c 104857600 /dev/zero | tr '\000' ' ' >"$T/in"
printf 'oops' >>"$T/in"
t0=$(date +%s)
reject "100 MiB of spaces, then a bad word" \
	"<stdin>:1:104857601: unexpected 'oops'"
t1=$(date +%s)
if [ $((t1 - t0)) -le 60 ]; then
	ok "100 MiB of spaces rejected (twice) in $((t1 - t0)) s (limit 60 s)"
else
	bad "100 MiB of spaces took $((t1 - t0)) s, more than 60 s"
fi
rm -f "$T/in"

# ---- 100,000 nested braces ------------------------------------------------

awk 'BEGIN { printf "object "; for (i = 0; i < 100000; i++) printf "union { ";
             printf "sphere {}" }' >"$T/in"
reject "100,000 nested unions" \
	"<stdin>:1:160008: nesting too deep (limit 20000)"
awk 'BEGIN { for (i = 0; i < 100000; i++) printf "{" }' >"$T/in"
reject "100,000 opening braces" "<stdin>:1:1: unexpected '{'"
awk 'BEGIN { printf "object sphere "; for (i = 0; i < 100000; i++) printf "{" }' \
	>"$T/in"
reject "a sphere with 100,000 opening braces" \
	"<stdin>:1:16: '}' expected near '{'"
awk 'BEGIN { printf "object sphere {}"; for (i = 0; i < 100000; i++) printf "}" }' \
	>"$T/in"
reject "100,000 closing braces" "<stdin>:1:17: unexpected '}'"

# ---- nothing lost: failed writes ----------------------------------------------

printf 'image 64 48\nobject sphere {}\n' >"$T/small.scn"

if [ -c /dev/full ]; then
	# Through a link, so that an output path naming a device is tested
	# without ever naming /dev itself: the device must be written into,
	# not replaced by a renamed temporary file.
	ln -s /dev/full "$T/out/full.png"
	for fmt in png exr; do
		"$VECINO" "$T/small.scn" --format $fmt -o "$T/out/full.png" \
			</dev/null >"$T/stdout" 2>"$T/stderr"
		rc=$?
		want="vecino: cannot write '$T/out/full.png': No space left on device"
		if [ "$rc" -eq 1 ] && [ "$(cat "$T/stderr")" = "$want" ] &&
		   [ -L "$T/out/full.png" ] && [ -c /dev/full ] &&
		   no_temps "$T/out" && ! ls /dev/full.tmp* >/dev/null 2>&1; then
			ok "$fmt output to /dev/full: exit 1, '$want', the device intact"
		else
			bad "$fmt output to /dev/full: exit $rc, want 1 and '$want'"
		fi
	done
	rm -f "$T/out/full.png"
	for fmt in png exr; do
		"$VECINO" "$T/small.scn" --format $fmt -o - </dev/null \
			>/dev/full 2>"$T/stderr"
		rc=$?
		want="vecino: cannot write '<stdout>': No space left on device"
		if [ "$rc" -eq 1 ] && [ "$(cat "$T/stderr")" = "$want" ]; then
			ok "$fmt output on a standard output that is /dev/full: '$want'"
		else
			bad "$fmt output on a standard output that is /dev/full: exit $rc"
		fi
	done
else
	echo "skip - no /dev/full"
fi

# A FIFO is written into as well: renaming over it would replace it.
if mkfifo "$T/out/fifo.png" 2>/dev/null; then
	cat "$T/out/fifo.png" >"$T/fromfifo" &
	bgpid=$!
	"$VECINO" "$T/small.scn" -o "$T/out/fifo.png" </dev/null \
		>"$T/stdout" 2>"$T/stderr"
	rc=$?
	wait "$bgpid"
	bgpid=
	if [ "$rc" -eq 0 ] && [ -p "$T/out/fifo.png" ] &&
	   [ "$(od -An -tx1 -N4 "$T/fromfifo" | tr -d ' \n')" = 89504e47 ] &&
	   no_temps "$T/out"; then
		ok "a FIFO output gets the PNG and stays a FIFO"
	else
		bad "a FIFO output gets the PNG and stays a FIFO (exit $rc)"
	fi
	rm -f "$T/out/fifo.png"
fi

# A write cut short by the file-size limit (EFBIG, SIGXFSZ ignored): the
# temporary file goes, the existing output stays.
cp "$T/keep.orig" "$T/out/keep.png"
(trap '' XFSZ && ulimit -f 1 && exec "$VECINO" "$T/small.scn" -W 256 -H 256 \
	--format exr -o "$T/out/keep.png" </dev/null >"$T/stdout" 2>"$T/stderr")
rc=$?
want="vecino: cannot write '$T/out/keep.png': File too large"
if [ "$rc" -eq 1 ] && [ "$(cat "$T/stderr")" = "$want" ] &&
   cmp -s "$T/out/keep.png" "$T/keep.orig" && no_temps "$T/out"; then
	ok "a write over the file-size limit: '$want', the old output intact"
else
	bad "a write over the file-size limit: exit $rc, want 1 and '$want'," \
	    "the old output intact, no temporary file: $(ls -A "$T/out")"
fi
rm -f "$T/out/keep.png"

# ---- nothing lost: interrupted renders --------------------------------------

# A render of many seconds: the heavy scene at 3000x2250 on one thread,
# in small tiles so that it stops soon after a signal.
heavy_scene "$T/heavy.scn"
heavy="$T/heavy.scn -W 3000 -H 2250 --threads 1 --tile 16"

# interrupt SIG STATUS DESC [existing]: starts the heavy render, sends SIG
# after a second, and wants exit STATUS, one message, no output and no
# temporary file (an existing output, when asked, byte-identical).
interrupt() {
	int_sig=$1
	int_want_rc=$2
	int_desc=$3
	rm -f "$T/out/sig.png"
	if [ $# -gt 3 ]; then
		cp "$T/keep.orig" "$T/out/sig.png"
	fi
	# A background job of a script starts with SIGINT ignored, which
	# vecino respects; env --default-signal (GNU) undoes that.
	# shellcheck disable=SC2086  # $heavy is a word list
	$start "$VECINO" $heavy -o "$T/out/sig.png" </dev/null \
		>"$T/stdout" 2>"$T/stderr" &
	bgpid=$!
	sleep 1
	kill -s "$int_sig" "$bgpid"
	wait "$bgpid"
	rc=$?
	bgpid=
	int_want="vecino: interrupted by SIG$int_sig; nothing written"
	if [ "$rc" -ne "$int_want_rc" ]; then
		bad "$int_desc: exit $rc, want $int_want_rc"
	elif [ "$(cat "$T/stderr")" != "$int_want" ]; then
		bad "$int_desc: stderr is not '$int_want'"
	elif ! no_temps "$T/out"; then
		bad "$int_desc: left a temporary file: $(ls -A "$T/out")"
	elif [ $# -gt 3 ] && ! cmp -s "$T/out/sig.png" "$T/keep.orig"; then
		bad "$int_desc: the existing output changed"
	elif [ $# -eq 3 ] && [ -e "$T/out/sig.png" ]; then
		bad "$int_desc: left an output file"
	else
		ok "$int_desc: exit $int_want_rc, '$int_want', no temporary file"
	fi
	rm -f "$T/out/sig.png"
}

if env --default-signal=INT true 2>/dev/null; then
	start="env --default-signal=INT"
	interrupt INT 130 "SIGINT during a render"
	interrupt INT 130 "SIGINT during a render over an existing output" keep
else
	start=
	echo "skip - no env --default-signal: SIGINT stays ignored in a background job"
fi
start=
interrupt TERM 143 "SIGTERM during a render"
interrupt TERM 143 "SIGTERM during a render over an existing output" keep

# A signal while the scene is still being compiled ends vecino at once,
# with the same message: 32,768 distinct cones that all overlap, from a
# 17-line scene, take minutes to compile (cones are compared with every
# envelope they touch; coincident copies, which the merge now finds at
# once, no longer keep it busy).
{
	echo 'solid a0 = cone { from 0 0 0  to 0 0 1  radius 1 0.2 }'
	i=1
	while [ $i -le 15 ]; do
		dx=$(awk "BEGIN { printf \"%.6f\", 0.0001 * 2 ^ ($i - 1) }")
		echo "solid a$i = union { a$((i - 1))  a$((i - 1)) { translate $dx 0 0 } }"
		i=$((i + 1))
	done
	echo 'object a15'
} >"$T/slow.scn"
"$VECINO" "$T/slow.scn" -o "$T/out/slow.png" </dev/null >"$T/stdout" \
	2>"$T/stderr" &
bgpid=$!
sleep 1
t0=$(date +%s)
kill -s TERM "$bgpid"
wait "$bgpid"
rc=$?
t1=$(date +%s)
bgpid=
want="vecino: interrupted by SIGTERM; nothing written"
if [ "$rc" -eq 143 ] && [ "$(cat "$T/stderr")" = "$want" ] &&
   [ $((t1 - t0)) -le 5 ] && ! [ -e "$T/out/slow.png" ] && no_temps "$T/out"
then
	ok "SIGTERM while compiling: exit 143 at once, '$want'"
else
	bad "SIGTERM while compiling: exit $rc after $((t1 - t0)) s, want 143 at once"
fi

# SIGINT ignored at start (a background job of a script) stays ignored:
# the render goes on to its picture.
"$VECINO" "$T/heavy.scn" -W 2000 -H 1500 -o "$T/out/ign.png" </dev/null \
	>"$T/stdout" 2>"$T/stderr" &
bgpid=$!
sleep 1
kill -s INT "$bgpid" 2>/dev/null
wait "$bgpid"
rc=$?
bgpid=
if [ "$rc" -eq 0 ] && [ -s "$T/out/ign.png" ] && ! [ -s "$T/stderr" ]; then
	ok "an ignored SIGINT stays ignored: the render completes"
else
	bad "an ignored SIGINT stays ignored: the render completes (exit $rc)"
fi

finish
