#!/bin/sh
# test_frames.sh - many frames from one process (issue 11, item 5):
# --frames N --orbit DEG names the files from 0 by the output's %0Nd, turns
# the camera about the up axis through the target (frame 1 of four over
# 360 degrees is the picture from the eye turned by 90), --headlight turns
# the lights with it, and the misuses are usage errors that write nothing.
tl_name=test_frames
need_vecino=1
. "$(dirname "$0")/testlib.sh"

cat >"$T/cam.scn" <<'SCN'
camera { eye 0 -10 2  target 0 0 1  up 0 0 1  fov 40 }
light { position 0 -10 6 }
object sphere { center 2 0 1 radius 1 } { color 0.8 0.3 0.2 }
object box { min -3 -1 0 max -1 1 2 }
SCN
# the same scene seen from the eye, and lit from the light, turned by 90
# degrees counter-clockwise about z
sed -e 's/eye 0 -10 2/eye 10 0 2/' -e 's/position 0 -10 6/position 10 0 6/' \
	"$T/cam.scn" >"$T/cam90.scn"

run() {
	"$VECINO" -q -W 64 -H 48 "$@" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

mkdir "$T/f" "$T/h"
run --frames 4 --orbit 360 "$T/cam.scn" -o "$T/f/t_%02d.png"
if [ "$rc" -eq 0 ] && [ "$(ls "$T/f")" = "$(printf 't_00.png\nt_01.png\nt_02.png\nt_03.png')" ] &&
   is_png "$T/f/t_03.png" && no_temps "$T/f"; then
	ok "--frames 4 writes t_00.png to t_03.png"
else
	bad "--frames 4 --orbit 360 (exit $rc): $(ls "$T/f" | tr '\n' ' ')"
fi
run "$T/cam.scn" -o "$T/one.png"
if cmp -s "$T/one.png" "$T/f/t_00.png"; then
	ok "frame 0 is the picture of the scene's own camera"
else
	bad "frame 0 differs from a single render"
fi
run --eye 10,0,2 "$T/cam.scn" -o "$T/e90.png"
if cmp -s "$T/e90.png" "$T/f/t_01.png"; then
	ok "frame 1 of 4 over 360 degrees is the eye turned by 90 about up"
else
	bad "frame 1 is not the camera turned by 90 degrees"
fi
run --frames 4 --orbit 360 --headlight "$T/cam.scn" -o "$T/h/%d.png"
run "$T/cam90.scn" -o "$T/l90.png"
if cmp -s "$T/l90.png" "$T/h/1.png" && ! cmp -s "$T/h/1.png" "$T/f/t_01.png"; then
	ok "--headlight turns the lights with the camera"
else
	bad "--headlight: frame 1 is not lit from the turned light"
fi

for args in "--frames 3 -o $T/x.png" "--orbit 90 -o $T/x.png" \
            "--headlight -o $T/x.png" "--frames 2 -o $T/x%s.png" \
            "--frames 2 -o $T/x%d%d.png" "--frames 0 -o $T/x%d.png"; do
	# shellcheck disable=SC2086
	run $args "$T/cam.scn"
	if [ "$rc" -eq 2 ] && [ -z "$(ls "$T" | grep '^x')" ]; then
		ok "$(echo "$args" | sed "s|$T/||") exits 2, writes nothing"
	else
		bad "$args (exit $rc)"
	fi
done
run --frames 2 "$T/cam.scn" -o "$T/p%%%d.png"
if [ "$rc" -eq 0 ] && is_png "$T/p%0.png" && is_png "$T/p%1.png"; then
	ok "%% in a pattern is a percent sign"
else
	bad "-o 'p%%%d.png' (exit $rc)"
fi

finish
