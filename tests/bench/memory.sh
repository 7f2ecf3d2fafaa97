#!/bin/sh
# memory.sh - memory bounded by the tile row (issue 11, item 3): peak RSS
# (GNU time's "Maximum resident set size") of a streamed render to PNG
# and to OpenEXR, against the bytes the whole picture's float RGBA would
# take.
#
# usage: VECINO=build/vecino sh tests/bench/memory.sh [outdir] [side] [scene]
# Prints a markdown table; writes outdir/memory.md (default tests/bench;
# side 32768, scene scenes/paper/ansi.scn).
set -eu
VECINO=${VECINO:-build/vecino}
out=${1:-tests/bench}
side=${2:-32768}
scene=${3:-scenes/paper/ansi.scn}
T=$(mktemp -d "${TMPDIR:-/tmp}/vecino-memory.XXXXXX")
trap 'rm -rf "$T"' EXIT

rows=
for fmt in png exr; do
	/usr/bin/time -v "$VECINO" -q --stream -W "$side" -H "$side" "$scene" \
		-o "$T/big.$fmt" 2>"$T/time"
	rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$T/time")
	wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$T/time")
	bytes=$(wc -c <"$T/big.$fmt")
	rm -f "$T/big.$fmt"
	rows="$rows$(printf '| %s | %.1f | %s | %s |' "$fmt" "$(echo "$rss / 1024" | bc -l)" "$wall" "$bytes")
"
done
{
	echo "Streamed ${side}x${side} renders of $(basename "$scene") ($(date -u +%Y-%m-%d), $(nproc) cores, uptime $(uptime | sed 's/.*average: //')); the whole float RGBA would be $(echo "$side * $side * 16 / 1048576" | bc) MiB"
	echo
	echo "| format | peak RSS MiB | wall | file bytes |"
	echo "|---|---|---|---|"
	printf '%s' "$rows"
} | tee "$out/memory.md"
