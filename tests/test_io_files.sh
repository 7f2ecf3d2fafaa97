#!/bin/sh
# test_io_files.sh - the vecino command where files and messages break:
# every failed write says its real reason, long names and standard output
# named as a file work, termination signals during the write leave no
# temporary file, text written to a standard output that cannot take it
# is an error, malformed option values are refused, and an existing
# output is replaced as vecino(1) says (its mode, owner and group kept, a
# read-only file refused, other hard links left with the old picture).
#
# Usage, from the repository root:  VECINO=build/vecino sh tests/test_io_files.sh
# Cases that need another user run it through setpriv(1) when run as
# root.  Prints one "ok", "FAIL" or "skip" line a case; exits 1 when any
# case failed.

tl_name=test_io_files
need_vecino=1
. "$(dirname "$0")/testlib.sh"

# A run of vecino ARGS with standard input from /dev/null: rc, $T/stdout,
# $T/stderr.
run() {
	"$VECINO" "$@" </dev/null >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

# expect DESC STATUS MESSAGE: the last run exited STATUS with MESSAGE as
# its whole standard error.
expect() {
	if [ "$rc" -eq "$2" ] && [ "$(cat "$T/stderr")" = "$3" ]; then
		ok "$1: exit $2, '$3'"
	else
		bad "$1: exit $rc, want $2 and '$3'"
	fi
}

# Another user's id for the cases that root would pass by: setpriv as
# nobody when running as root, nothing otherwise.
as_user=
if [ "$(id -u)" -eq 0 ]; then
	if command -v setpriv >/dev/null 2>&1; then
		as_user="setpriv --reuid=65534 --regid=65534 --clear-groups"
	else
		as_user=none
	fi
fi
chmod 755 "$T"   # so that the other user reaches the files below

mkdir "$T/out" || exit 1
printf 'image 64 48\nobject sphere {}\n' >"$T/s.scn"
s=$T/s.scn

# ---- item 8: the reason of every failed write ------------------------------

run "$s" -o "$T/nodir/x.png"
expect "a missing directory" 1 \
	"vecino: cannot write '$T/nodir/x.png': No such file or directory"

mkdir "$T/out/dir.png"
run "$s" -o "$T/out/dir.png"
expect "a directory as the output" 1 \
	"vecino: cannot write '$T/out/dir.png': Is a directory"
rmdir "$T/out/dir.png"

ln -s "$T/nowhere/x.png" "$T/out/dangling.png"
run "$s" -o "$T/out/dangling.png"
if [ "$rc" -eq 1 ] && [ -L "$T/out/dangling.png" ] && no_temps "$T/out"; then
	expect "a dangling symbolic link" 1 \
		"vecino: cannot write '$T/out/dangling.png': No such file or directory"
else
	bad "a dangling symbolic link: exit $rc, or the link was replaced"
fi
rm -f "$T/out/dangling.png"

long=$(printf '%0256d' 0)
run "$s" --format png -o "$T/out/$long"
expect "a 256-byte file name" 1 \
	"vecino: cannot write '$T/out/$long': File name too long"

if [ -c /dev/full ]; then
	ln -s /dev/full "$T/out/full.png"
	for fmt in png exr; do
		run "$s" --format $fmt -o "$T/out/full.png"
		expect "$fmt to /dev/full" 1 \
			"vecino: cannot write '$T/out/full.png': No space left on device"
	done
	rm -f "$T/out/full.png"
	"$VECINO" "$s" -o - </dev/null >/dev/full 2>"$T/stderr"
	rc=$?
	expect "standard output on /dev/full" 1 \
		"vecino: cannot write '<stdout>': No space left on device"
else
	skip "no /dev/full"
fi

if [ "$as_user" = none ]; then
	skip "root without setpriv: no unwritable directory to test"
else
	mkdir "$T/locked"
	chmod 555 "$T/locked"
	$as_user "$VECINO" "$s" -o "$T/locked/x.png" </dev/null \
		>"$T/stdout" 2>"$T/stderr"
	rc=$?
	expect "an unwritable directory" 1 \
		"vecino: cannot write '$T/locked/x.png': Permission denied"
fi

# A directory given as the scene is named, with the reason.
mkdir "$T/scenedir"
run "$T/scenedir" -o "$T/out/x.png"
expect "a directory as the scene" 1 \
	"vecino: cannot read '$T/scenedir': Is a directory"
"$VECINO" - -o "$T/out/x.png" <"$T/scenedir" >"$T/stdout" 2>"$T/stderr"
rc=$?
expect "a directory on standard input" 1 \
	"vecino: cannot read '<stdin>': Is a directory"

# ---- item 9: names of 246 to 255 bytes -------------------------------------

failed=
for n in 246 250 251 255; do
	name=$(printf '%0*d' $((n - 4)) 0).png
	run "$s" -o "$T/out/$name"
	if [ "$rc" -ne 0 ] || ! is_png "$T/out/$name" || ! no_temps "$T/out"; then
		failed="$failed $n"
	fi
	# and over an existing file of that name
	run "$s" -o "$T/out/$name"
	if [ "$rc" -ne 0 ] || ! is_png "$T/out/$name" || ! no_temps "$T/out"; then
		failed="$failed $n(again)"
	fi
	rm -f "$T/out/$name"
done
if [ -z "$failed" ]; then
	ok "output names of 246, 250, 251 and 255 bytes are written, new and over themselves"
else
	bad "output names that fail:$failed"
fi

# ---- item 10: standard output named as a file --------------------------------

printf 'earlier\n' >"$T/appended"
"$VECINO" "$s" --format png -o /dev/stdout </dev/null >>"$T/appended" \
	2>"$T/stderr"
rc=$?
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$T/appended")" = earlier ] &&
   [ "$(hexbytes "$T/appended" 8 8)" = 89504e470d0a1a0a ] &&
   no_temps "$T"; then
	ok "-o /dev/stdout >> file appends the PNG after what was there"
else
	bad "-o /dev/stdout >> file appends (exit $rc, starts $(hexbytes "$T/appended" 0 16))"
fi
if [ -e /proc/self/fd/1 ]; then
	printf 'earlier\n' >"$T/appended"
	"$VECINO" "$s" --format png -o /proc/self/fd/1 </dev/null \
		>>"$T/appended" 2>"$T/stderr"
	rc=$?
	if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$T/appended")" = earlier ] &&
	   [ "$(hexbytes "$T/appended" 8 8)" = 89504e470d0a1a0a ]; then
		ok "-o /proc/self/fd/1 >> file appends as well"
	else
		bad "-o /proc/self/fd/1 >> file appends (exit $rc)"
	fi
fi

# ---- item 11: termination signals during the write -------------------------

printf 'object sphere {}\n' >"$T/sphere.scn"

# start_until_temp OUT ARGS...: renders the sphere with ARGS to OUT in the
# background (bgpid), until the temporary file of the write exists in
# $T/out; 1 (the run waited for) when it never does.
start_until_temp() {
	sut_out=$1
	shift
	rm -f "$sut_out"
	"$VECINO" "$T/sphere.scn" "$@" -o "$sut_out" \
		</dev/null >"$T/stdout" 2>"$T/stderr" &
	bgpid=$!
	sut_n=0
	while no_temps "$T/out" && kill -0 "$bgpid" 2>/dev/null &&
	      [ $sut_n -lt 6000 ]; do
		sleep 0.01
		sut_n=$((sut_n + 1))
	done
	if no_temps "$T/out"; then
		wait "$bgpid"
		bgpid=
		return 1
	fi
	return 0
}

# interrupt_write SIG NUMBER FILE SIZE [--no-stream]: renders a picture of
# SIZE pixels a side to FILE in $T/out, and sends SIG as soon as the
# temporary file of the write exists; then no temporary file may stay, and
# the exit is 128 + NUMBER with a message.  With --no-stream the picture
# is written whole after its render, with the signals held: it must end
# whole and in place.  Otherwise it is written as it renders (streamed),
# its temporary file open from the start, and SIG stops the render:
# nothing stays.
interrupt_write() {
	iw_file=$T/out/$3
	case $3 in
	*.exr) iw_kind=OpenEXR iw_magic=762f3101 ;;
	*) iw_kind=PNG iw_magic=89504e47 ;;
	esac
	if [ "${5-}" = --no-stream ]; then
		iw_want="vecino: interrupted by SIG$1 after '$iw_file' was written"
		iw_what="the $iw_kind whole"
	else
		iw_want="vecino: interrupted by SIG$1; nothing written"
		iw_what="a streamed $iw_kind: nothing written"
	fi
	# shellcheck disable=SC2086  # ${5-} is no word or one
	if ! start_until_temp "$iw_file" -W "$4" -H "$4" ${5-}; then
		bad "SIG$1 during the write of $3: never saw the write begin"
		return
	fi
	kill -s "$1" "$bgpid"
	wait "$bgpid"
	rc=$?
	bgpid=
	if [ "${5-}" = --no-stream ]; then
		[ "$(hexbytes "$iw_file" 0 4)" = $iw_magic ]
	else
		! [ -e "$iw_file" ]
	fi
	iw_file_ok=$?
	if [ "$rc" -eq $((128 + $2)) ] && [ "$(cat "$T/stderr")" = "$iw_want" ] &&
	   no_temps "$T/out" && [ $iw_file_ok -eq 0 ]; then
		ok "SIG$1 during the write: $iw_what, no temporary file, exit $rc"
	else
		bad "SIG$1 during the write of $3: exit $rc, want $((128 + $2))" \
		    "and '$iw_want': $(ls -A "$T/out")"
	fi
	rm -f "$iw_file"
}
interrupt_write HUP 1 w.exr 2500 --no-stream
interrupt_write USR1 10 w.exr 2500 --no-stream
interrupt_write ALRM 14 w.exr 2500 --no-stream
interrupt_write USR2 12 s.png 8000
interrupt_write TERM 15 s.png 8000
interrupt_write TERM 15 s.exr 5000

# The same signals before the write: nothing written, at once.
"$VECINO" "$T/sphere.scn" -W 3000 -H 2250 --threads 1 -o "$T/out/r.png" \
	</dev/null >"$T/stdout" 2>"$T/stderr" &
bgpid=$!
sleep 0.3
kill -s HUP "$bgpid"
wait "$bgpid"
rc=$?
bgpid=
if [ "$rc" -eq 129 ] && ! [ -e "$T/out/r.png" ] && no_temps "$T/out" &&
   [ "$(cat "$T/stderr")" = "vecino: interrupted by SIGHUP; nothing written" ]
then
	ok "SIGHUP before the write: nothing written, exit 129"
else
	bad "SIGHUP before the write: exit $rc, want 129 and nothing written"
fi

# ---- item 12: text on a standard output that cannot take it ------------------

for args in "--version" "--help" "--info $s"; do
	# shellcheck disable=SC2086  # $args is a word list
	"$VECINO" $args </dev/null >/dev/full 2>"$T/stderr"
	rc=$?
	expect "$args > /dev/full" 1 \
		"vecino: cannot write to standard output: No space left on device"
	# shellcheck disable=SC2086
	"$VECINO" $args </dev/null >&- 2>"$T/stderr"
	rc=$?
	expect "$args with standard output closed" 1 \
		"vecino: cannot write to standard output: Bad file descriptor"
done

# ---- item 13: malformed option values --------------------------------------

# refused DESC WANT ARGS...: exit 2, WANT then the --help hint, no output.
refused() {
	rf_desc=$1
	rf_want=$2
	shift 2
	rm -f "$T/out/o.exr"
	run "$@" "$s" -o "$T/out/o.exr"
	rf_hint="Try 'vecino --help' for more information."
	if [ "$rc" -eq 2 ] && [ "$(sed -n 1p "$T/stderr")" = "$rf_want" ] &&
	   [ "$(sed -n 2p "$T/stderr")" = "$rf_hint" ] && ! [ -e "$T/out/o.exr" ]
	then
		ok "$rf_desc refused: '$rf_want'"
	else
		bad "$rf_desc: exit $rc, want 2 and '$rf_want'"
	fi
}
refused "--aov ''" "vecino: bad AOV list '' (z, normal, id)" --aov ''
refused "--aov ," "vecino: bad AOV list ',' (z, normal, id)" --aov ,
refused "--aov z,,id" "vecino: bad AOV list 'z,,id' (z, normal, id)" --aov z,,id
refused "--aov z," "vecino: bad AOV list 'z,' (z, normal, id)" --aov z,
for v in 1,,2,3 ,1,2,3 1,2,3, 1,2 ' 1,2,3' '1, 2,3' '1,2,3 ' 0x1,2,3 \
         1,2,0x1p3 inf,0,0 1,2,nan 1e,2,3 .,2,3 1,2,3,4; do
	refused "--eye '$v'" "vecino: bad --eye '$v' (X,Y,Z)" --eye "$v"
done
refused "--up 0,0,0x1" "vecino: bad --up '0,0,0x1' (X,Y,Z)" --up 0,0,0x1
refused "--fov ' 30'" "vecino: bad --fov ' 30' (degrees in (0, 180))" --fov ' 30'
refused "--fov 0x1e" "vecino: bad --fov '0x1e' (degrees in (0, 180))" --fov 0x1e
for v in ' 64' '64 ' +64 0x40 64.0 ''; do
	refused "-W '$v'" "vecino: bad width '$v'" -W "$v"
done
refused "--threads ' 2'" "vecino: bad thread count ' 2'" --threads ' 2'
refused "--tile 0x10" "vecino: bad tile size '0x10'" --tile 0x10
run --format png -o '' "$s"
if [ "$rc" -eq 2 ] && grep -q "^vecino: empty output file name" "$T/stderr"; then
	ok "--format png -o '' refused: $(sed -n 1p "$T/stderr")"
else
	bad "--format png -o '': exit $rc, want 2 and 'empty output file name'"
fi
# What the man page allows still goes.
run --eye .5,-1.,+2e-3 --fov 1e1 -W 064 "$s" -o "$T/out/fine.png"
if [ "$rc" -eq 0 ] && is_png "$T/out/fine.png"; then
	ok "--eye .5,-1.,+2e-3 --fov 1e1 -W 064: accepted"
else
	bad "--eye .5,-1.,+2e-3 --fov 1e1 -W 064: exit $rc"
fi
rm -f "$T/out/fine.png"

# ---- item 15: replacing an existing output ---------------------------------

# The mode of the file replaced is kept.
printf 'old\n' >"$T/out/mode.png"
chmod 640 "$T/out/mode.png"
run "$s" -o "$T/out/mode.png"
mode=$(stat -c %a "$T/out/mode.png")
if [ "$rc" -eq 0 ] && is_png "$T/out/mode.png" && [ "$mode" = 640 ]; then
	ok "replacing a file of mode 640 keeps mode 640"
else
	bad "replacing a file of mode 640: exit $rc, mode $mode"
fi

# A symbolic link's target is replaced with its mode; the link stays.
printf 'old\n' >"$T/out/target.png"
chmod 604 "$T/out/target.png"
ln -s target.png "$T/out/link.png"
run "$s" -o "$T/out/link.png"
if [ "$rc" -eq 0 ] && [ -L "$T/out/link.png" ] && is_png "$T/out/target.png" &&
   [ "$(stat -c %a "$T/out/target.png")" = 604 ]; then
	ok "through a symbolic link: the target replaced with its mode, the link kept"
else
	bad "through a symbolic link: exit $rc"
fi

# Other hard links keep the old picture: the new one is a new file.
printf 'old\n' >"$T/out/hard.png"
ln "$T/out/hard.png" "$T/out/hard2.png"
run "$s" -o "$T/out/hard.png"
if [ "$rc" -eq 0 ] && is_png "$T/out/hard.png" &&
   [ "$(cat "$T/out/hard2.png")" = old ]; then
	ok "another hard link keeps the old picture, as vecino(1) says"
else
	bad "another hard link keeps the old picture (exit $rc)"
fi

if [ "$as_user" = none ]; then
	skip "root without setpriv: read-only and owner cases"
else
	# A file the user may not write is refused, as cp refuses it, and
	# stays as it was.
	mkdir "$T/open"
	chmod 777 "$T/open"
	printf 'old\n' >"$T/open/ro.png"
	chmod 444 "$T/open/ro.png"
	$as_user "$VECINO" "$s" -o "$T/open/ro.png" </dev/null \
		>"$T/stdout" 2>"$T/stderr"
	rc=$?
	if [ "$(cat "$T/open/ro.png")" = old ] && no_temps "$T/open"; then
		expect "a read-only output" 1 \
			"vecino: cannot write '$T/open/ro.png': Permission denied"
	else
		bad "a read-only output was replaced (exit $rc)"
	fi
	if [ "$(id -u)" -eq 0 ]; then
		# root may set the owner: the file stays its owner's.
		printf 'old\n' >"$T/open/owned.png"
		chown 65534:65534 "$T/open/owned.png"
		chmod 664 "$T/open/owned.png"
		run "$s" -o "$T/open/owned.png"
		got=$(stat -c '%u:%g %a' "$T/open/owned.png")
		if [ "$rc" -eq 0 ] && is_png "$T/open/owned.png" &&
		   [ "$got" = "65534:65534 664" ]; then
			ok "root replacing another user's file keeps its owner, group and mode"
		else
			bad "root replacing another user's file: exit $rc, got $got"
		fi
	fi
fi

finish
