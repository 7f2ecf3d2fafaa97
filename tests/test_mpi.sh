#!/bin/sh
# test_mpi.sh - vecino-mpi (issue 15), run with `make test MPI=1`: under
# `mpirun --oversubscribe --allow-run-as-root -np 1, 2 and 4`, at one and
# two threads a rank, it writes the bytes `vecino` writes for the same
# options: a PNG, an EXR with every AOV, a streamed picture, a sequence,
# a scene from standard input, a picture to standard output, an OpenSCAD
# model; its --stats counters are vecino's; a scene that does not parse
# is reported once and writes nothing; a worker rank killed mid-render
# ends the job non-zero with no output file and no temporary file left.
#
# Needs VECINO (the single-process command) and VECINO_MPI.
tl_name=test_mpi
need_vecino=1
. "$(dirname "$0")/testlib.sh"

VECINO_MPI=${VECINO_MPI:-build/vecino-mpi}
case $VECINO_MPI in /*) ;; *) VECINO_MPI=$(pwd)/$VECINO_MPI ;; esac
if ! [ -x "$VECINO_MPI" ]; then
	echo "test_mpi.sh: no vecino-mpi at '$VECINO_MPI' (make MPI=1)" >&2
	exit 1
fi
if ! command -v mpirun >/dev/null 2>&1; then
	echo "test_mpi.sh: no mpirun (package openmpi-bin)" >&2
	exit 1
fi

# Shared memory between the ranks of this machine only; no network.
MPIRUN="mpirun --oversubscribe --allow-run-as-root --mca btl self,vader"

# mpi NP ARGS...: vecino-mpi on NP ranks; rc, $T/stdout, $T/stderr.
mpi() {
	mpi_np=$1
	shift
	$MPIRUN -np "$mpi_np" "$VECINO_MPI" -q "$@" >"$T/stdout" 2>"$T/stderr"
	rc=$?
}

# one ARGS...: vecino itself, into $T/ref*.
one() {
	"$VECINO" -q "$@" >"$T/ref.stdout" 2>"$T/ref.stderr"
	ref_rc=$?
}

scene=$root/scenes/bottle.scn
holes=$root/scenes/holes.scn

# ---- the same bytes -----------------------------------------------------

one -W 150 -H 110 --tile 16 "$scene" -o "$T/ref.png"
one -W 97 -H 61 --tile 16 --aov z,normal,id "$holes" -o "$T/ref.exr"
one -W 130 -H 90 --tile 32 --stream --shadows "$scene" -o "$T/ref-stream.png"
mkdir "$T/ref-frames"
one -W 64 -H 48 --tile 16 --frames 5 --orbit 90 --headlight "$scene" \
	-o "$T/ref-frames/f_%02d.png"
[ "$ref_rc" -eq 0 ] || bad "vecino itself failed (exit $ref_rc)"

for np in 1 2 4; do
	for th in 1 2; do
		at="-np $np, $th thread(s) a rank"
		mpi "$np" --threads "$th" -W 150 -H 110 --tile 16 "$scene" -o "$T/o.png"
		if [ "$rc" -eq 0 ] && cmp -s "$T/ref.png" "$T/o.png"; then
			ok "$at: the PNG is vecino's, byte for byte"
		else
			bad "$at: PNG (exit $rc)"
		fi
		mpi "$np" --threads "$th" -W 97 -H 61 --tile 16 --aov z,normal,id \
			"$holes" -o "$T/o.exr"
		if [ "$rc" -eq 0 ] && cmp -s "$T/ref.exr" "$T/o.exr"; then
			ok "$at: the EXR with depth, normal and id is vecino's"
		else
			bad "$at: EXR with AOVs (exit $rc)"
		fi
	done
	at="-np $np"
	mpi "$np" --threads 2 -W 130 -H 90 --tile 32 --stream --shadows "$scene" \
		-o "$T/o-stream.png"
	if [ "$rc" -eq 0 ] && cmp -s "$T/ref-stream.png" "$T/o-stream.png"; then
		ok "$at: a streamed picture, written band by band, is vecino's"
	else
		bad "$at: --stream (exit $rc)"
	fi
	rm -rf "$T/frames"
	mkdir "$T/frames"
	mpi "$np" --threads 1 -W 64 -H 48 --tile 16 --frames 5 --orbit 90 \
		--headlight "$scene" -o "$T/frames/f_%02d.png"
	if [ "$rc" -eq 0 ] && diff -r "$T/ref-frames" "$T/frames" >/dev/null; then
		ok "$at: the 5 frames of an orbit are vecino's"
	else
		bad "$at: --frames 5 (exit $rc): $(ls "$T/frames" | tr '\n' ' ')"
	fi
done

# standard input in, standard output out
$MPIRUN -np 2 "$VECINO_MPI" -q -W 150 -H 110 --tile 16 - -o - <"$scene" \
	>"$T/o-stdout.png" 2>"$T/stderr"
rc=$?
if [ "$rc" -eq 0 ] && cmp -s "$T/ref.png" "$T/o-stdout.png"; then
	ok "-np 2: the scene from standard input, the picture to standard output"
else
	bad "-np 2: stdin to stdout (exit $rc)"
fi

# an OpenSCAD model
cat >"$T/model.csg" <<'CSG'
difference() {
	cube(size = [2, 2, 2], center = true);
	sphere(r = 1.3, $fn = 0, $fa = 12, $fs = 2);
}
CSG
one -W 80 -H 60 "$T/model.csg" -o "$T/ref-scad.png"
mpi 3 -W 80 -H 60 "$T/model.csg" -o "$T/o-scad.png"
if [ "$ref_rc" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$T/ref-scad.png" "$T/o-scad.png"; then
	ok "-np 3: an OpenSCAD model is vecino's picture"
else
	bad "-np 3: OpenSCAD model (exit $rc, vecino $ref_rc)"
fi

# the counters: every field of --stats=json but the times and threads
counters() {
	sed -e 's/"seconds":[0-9.e+-]*//' -e 's/"write_seconds":[0-9.e+-]*//' \
	    -e 's/"threads":[0-9]*//' "$1"
}
"$VECINO" -q --stats=json --threads 2 -W 150 -H 110 --tile 16 --shadows \
	"$scene" -o "$T/s.png" 2>"$T/ref.json"
mpi 4 --stats=json --threads 1 -W 150 -H 110 --tile 16 --shadows "$scene" \
	-o "$T/s4.png"
if [ "$rc" -eq 0 ] && [ -s "$T/ref.json" ] &&
   [ "$(counters "$T/ref.json")" = "$(counters "$T/stderr")" ]; then
	ok "-np 4: the --stats counters are vecino's"
else
	bad "-np 4: --stats=json differs: $(counters "$T/stderr" | head -c 300)"
fi

# ---- faults --------------------------------------------------------------

printf 'object sphere { radius 1 }\nobject box { min 0 0 0 max }\n' >"$T/bad.scn"
mpi 4 "$T/bad.scn" -o "$T/bad.png"
n=$(grep -c 'bad.scn:2:' "$T/stderr")
if [ "$rc" -ne 0 ] && [ "$n" -eq 1 ] && ! [ -e "$T/bad.png" ]; then
	ok "-np 4: a parse error is reported once ($(grep 'bad.scn:2:' "$T/stderr")), exit $rc, nothing written"
else
	bad "-np 4: parse error (exit $rc, reported $n times)"
fi

mpi 2 "$T/absent.scn" -o "$T/absent.png"
n=$(grep -c "cannot open" "$T/stderr")
if [ "$rc" -ne 0 ] && [ "$n" -eq 1 ] && ! [ -e "$T/absent.png" ]; then
	ok "-np 2: a missing scene is reported once, exit $rc"
else
	bad "-np 2: missing scene (exit $rc, reported $n times)"
fi

mpi 2 -W 40 -H 30 "$scene" -o "$T/no/such/dir/x.png"
n=$(grep -c "cannot write" "$T/stderr")
if [ "$rc" -ne 0 ] && [ "$n" -eq 1 ]; then
	ok "-np 2: an output that cannot be written is reported once, exit $rc"
else
	bad "-np 2: unwritable output (exit $rc, reported $n times)"
fi

mpi 2 --bogus "$scene"
n=$(grep -c "unrecognized\|unknown" "$T/stderr")
if [ "$rc" -eq 2 ] && [ "$n" -eq 1 ]; then
	ok "-np 2: a usage error is reported once, exit 2"
else
	bad "-np 2: usage error (exit $rc, reported $n times)"
fi

# A worker rank killed during a render of seconds: the job ends non-zero,
# and neither the picture nor a temporary file is left.
heavy_scene "$T/heavy.scn"
mkdir "$T/kill"
$MPIRUN -np 3 "$VECINO_MPI" -q --threads 1 --schedule 000 --stream \
	-W 1200 -H 900 --tile 16 "$T/heavy.scn" -o "$T/kill/out.png" \
	>"$T/stdout" 2>"$T/stderr" &
bgpid=$!
victim=
for _ in $(seq 1 100); do
	for p in $(pgrep -f "$VECINO_MPI" 2>/dev/null); do
		if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null |
		   grep -qx 'OMPI_COMM_WORLD_RANK=1'; then
			victim=$p
		fi
	done
	# killed once the render runs: the streamed writer's file exists
	if [ -n "$victim" ] && [ -n "$(ls -A "$T/kill")" ]; then
		break
	fi
	sleep 0.1
done
if [ -n "$victim" ]; then
	kill -KILL "$victim"
	wait "$bgpid"
	rc=$?
	bgpid=
	if [ "$rc" -ne 0 ] && [ -z "$(ls -A "$T/kill")" ]; then
		ok "a worker rank killed mid-render: exit $rc, no picture, no temporary file"
	else
		bad "worker killed: exit $rc, left: $(ls -A "$T/kill" | tr '\n' ' ')"
	fi
else
	kill "$bgpid" 2>/dev/null
	wait "$bgpid"
	bgpid=
	bad "could not find rank 1 of the job to kill"
fi

finish
