#!/bin/sh
# turntable.sh - many frames from one process (issue 11, item 5): a
# 36-frame turntable of a 10,000-cylinder model, rendered by one
# `vecino --frames 36 --orbit 360`, against one compile (`vecino --info`)
# plus 36 renders and writes (the frames' own --stats), and against 36
# processes of one frame each (what it costs without the reuse).
#
# usage: VECINO=build/vecino sh tests/bench/turntable.sh [outdir] [WxH]
# Prints a markdown table; writes outdir/turntable.md (default
# tests/bench).
set -eu
VECINO=${VECINO:-build/vecino}
out=${1:-tests/bench}
size=${2:-640x480}
w=${size%x*}
h=${size#*x}
T=$(mktemp -d "${TMPDIR:-/tmp}/vecino-turntable.XXXXXX")
trap 'rm -rf "$T"' EXIT

# 100 x 100 upright cylinders on a plate, lit from one side
awk 'BEGIN {
	print "light { position 80 -120 90 }"
	print "object box { min -2 -2 -1  max 101 101 0 } { color 0.6 0.6 0.65 }"
	for (i = 0; i < 100; i++)
		for (j = 0; j < 100; j++)
			printf "object cylinder { from %d %d 0  to %d %d %.2f  radius 0.3 }\n",
			       i, j, i, j, 1 + (i * 7 + j * 13) % 10 / 4
}' >"$T/model.scn"

now() { date +%s.%N; }
secs() { echo "$2 - $1" | bc -l; }

t0=$(now)
"$VECINO" --info "$T/model.scn" >/dev/null
t1=$(now)
compile=$(secs "$t0" "$t1")

t0=$(now)
"$VECINO" -q -W "$w" -H "$h" --stats=json --frames 36 --orbit 360 \
	"$T/model.scn" -o "$T/t_%02d.png" 2>"$T/stats"
t1=$(now)
turntable=$(secs "$t0" "$t1")
frames=$(sed -n 's/.*"seconds":\([0-9.]*\),"write_seconds":\([0-9.]*\).*/\1 \2/p' "$T/stats" |
	awk '{ r += $1; wr += $2 } END { printf "%.4f %.4f", r, wr }')
render=${frames% *}
write=${frames#* }

t0=$(now)
i=0
while [ $i -lt 36 ]; do
	"$VECINO" -q -W "$w" -H "$h" "$T/model.scn" -o "$T/one.png"
	i=$((i + 1))
done
t1=$(now)
apart=$(secs "$t0" "$t1")

{
	echo "36-frame turntable of 10,000 cylinders at ${w}x${h} ($(date -u +%Y-%m-%d), $(nproc) cores, uptime $(uptime | sed 's/.*average: //'))"
	echo
	echo "| one compile (--info) s | 36 renders s | 36 writes s | compile + renders + writes s | --frames 36 s | 36 processes s |"
	echo "|---|---|---|---|---|---|"
	printf '| %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n' "$compile" "$render" "$write" \
		"$(echo "$compile + $render + $write" | bc -l)" "$turntable" "$apart"
} | tee "$out/turntable.md"
