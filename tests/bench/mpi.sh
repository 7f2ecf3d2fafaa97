#!/bin/sh
# mpi.sh - vecino-mpi's scaling (issue 15): three jobs on 1, 2 and 4 ranks
# of one thread, each run logged (VECINO_MPI_LOG), then the model
# (mpi_model.py) validated against them and its predictions for 16, 64 and
# 256 ranks.  Writes OUT/mpi.md and keeps the logs in $MPI_LOGS (default
# OUT/mpi-logs/).
#
# Usage: VECINO_MPI=build/vecino-mpi sh tests/bench/mpi.sh OUT
#   (make bench-mpi MPI=1 runs it; minutes on 2 cores).  The jobs: a
#   1920x1080 frame and 100 frames of 320x180 on 1, 2 and 4 ranks, and a
#   7680x4320 frame on 1; the model predicts 100 frames of 1920x1080 from
#   the 1920x1080 frame's tiles.
set -eu
out=${1:-tests/bench}
root=$(cd "$(dirname "$0")/../.." && pwd)
mpi=${VECINO_MPI:-build/vecino-mpi}
logs=${MPI_LOGS:-$out/mpi-logs}
mkdir -p "$logs"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vecino-mpi-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# the turntable's model (turntable.sh): 100 x 100 cylinders on a plate,
# 0.2 s of compile, every tile with work in it; MPI_SCENE for another
scene=${MPI_SCENE:-$tmp/model.scn}
[ -n "${MPI_SCENE:-}" ] || awk 'BEGIN {
	print "light { position 80 -120 90 }"
	print "object box { min -2 -2 -1  max 101 101 0 } { color 0.6 0.6 0.65 }"
	for (i = 0; i < 100; i++)
		for (j = 0; j < 100; j++)
			printf "object cylinder { from %d %d 0  to %d %d %.2f  radius 0.3 }\n",
			       i, j, i, j, 1 + (i * 7 + j * 13) % 10 / 4
}' >"$scene"
MPIRUN="mpirun --oversubscribe --allow-run-as-root --mca btl self,vader"

# run NAME NP ARGS...: one logged run; its wall time from mpirun's start
run() {
	name=$1 np=$2
	shift 2
	t0=$(date +%s.%N)
	VECINO_MPI_LOG=$logs/$name-np$np.log $MPIRUN -np "$np" "$mpi" -q \
		--threads 1 "$@" "$scene"
	t1=$(date +%s.%N)
	echo "$name np=$np mpirun wall $(echo "$t1 - $t0" | bc) s" >>"$logs/wall.txt"
}

: >"$logs/wall.txt"
vecino=${VECINO:-$(dirname "$mpi")/vecino}
# one process, the alternative on one machine: 1 and 2 threads
for th in 1 2; do
	t0=$(date +%s.%N)
	"$vecino" -q --threads "$th" -W 1920 -H 1080 "$scene" -o "$tmp/v.png"
	t1=$(date +%s.%N)
	echo "1080p vecino --threads $th wall $(echo "$t1 - $t0" | bc) s" >>"$logs/wall.txt"
done
for np in 1 2 4; do
	run 1080p "$np" -W 1920 -H 1080 -o "$tmp/a.png"
	run seq100 "$np" -W 320 -H 180 --frames 100 --orbit 360 -o "$tmp/s_%03d.png"
	# the exact renderer on every pixel: tiles that cost more
	run 1080p-exact "$np" --schedule 000 -W 1920 -H 1080 -o "$tmp/e.png"
done
run 8k 1 -W 7680 -H 4320 -o "$tmp/b.png"

py=$root/tests/bench/mpi_model.py
{
	echo "# vecino-mpi: measured and modelled ($(date -u +%Y-%m-%d), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
	echo
	echo "Scene: ${MPI_SCENE:-the turntable's 10,000 cylinders}, one thread a rank."
	echo "Measured: from MPI_Init to the end of rank 0; with mpirun's own start, and one vecino process:"
	echo
	sed 's/^/    /' "$logs/wall.txt"
	for job in 1080p 1080p-exact seq100; do
		echo
		echo "## $job: validation on this machine"
		echo
		python3 "$py" validate "$logs/$job-np1.log" "$logs/$job-np1.log" \
			"$logs/$job-np2.log" "$logs/$job-np4.log"
	done
	for net in 10g 100g; do
		echo
		echo "## predictions, network $net"
		for job in 1080p 1080p-exact 8k; do
			echo
			python3 "$py" predict "$logs/$job-np1.log" --net "$net"
		done
		echo
		python3 "$py" predict "$logs/1080p-np1.log" --net "$net" --frames 100
	done
} >"$out/mpi.md"
cat "$out/mpi.md"
