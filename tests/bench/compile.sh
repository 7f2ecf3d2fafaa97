#!/bin/sh
# compile.sh - compile growth: parse + compile wall time (`vecino --info`,
# no render) of generated scenes of n = 10^3 ... 10^6 primitives in each
# family, for an old and a new vecino in one run, with the time per
# primitive.  Families: spheres on a cubic grid, spheres in a row along x,
# y and z, cylinders on a square grid (caps sharing two planes),
# identical spheres, concentric spheres, and a box doubled n times by
# unions of itself with a unit translation along x, y, z in turn (2^k
# primitives up to the 2^20 limit, most of them coincident copies).
#
# usage: sh tests/bench/compile.sh [-o OLD_VECINO | -r REV [-t TREE]]
#                                   NEW_VECINO [outdir]
# -o names the old binary; -r builds it from commit REV in a git worktree
# at TREE (default build/compile-old), made when missing.  Writes
# outdir/compile.md and outdir/compile.csv.  An old run is skipped (and
# said so) when the runs below it in n predict more than COMPILE_BUDGET
# seconds (default 60) at their own growth (n^1.5 after the first);
# every run is cut at COMPILE_TIMEOUT seconds (default 120).  Where GNU
# time is installed (/usr/bin/time) each run's minor page faults and peak
# resident set are given too: first-touch faults are much of a large
# compile's system time on a virtual machine.
set -eu

old=
rev=
tree=build/compile-old
while [ $# -gt 1 ]; do
	case $1 in
	-o) old=$2; shift 2 ;;
	-r) rev=$2; shift 2 ;;
	-t) tree=$2; shift 2 ;;
	*) break ;;
	esac
done
if [ -n "$rev" ]; then
	[ -d "$tree" ] || git worktree add --detach "$tree" "$rev" >/dev/null
	make -s -C "$tree" BUILD=build/bench-old build/bench-old/vecino >/dev/null
	old=$tree/build/bench-old/vecino
fi
new=$1
out=${2:-tests/bench}
budget=${COMPILE_BUDGET:-60}
limit=${COMPILE_TIMEOUT:-120}
sizes=${COMPILE_SIZES:-"1000 10000 100000 1000000"}
families=${COMPILE_FAMILIES:-"grid rowx rowy rowz cylinders identical concentric doubling"}
tmp=$(mktemp -d)
mkdir -p "$out"
trap 'rm -rf "$tmp"' EXIT HUP INT TERM

# scene FAMILY N: a scene of about N primitives on standard output
scene() {
	if [ "$1" = doubling ]; then
		awk -v n="$2" 'BEGIN {
			print "solid s0 = box { min 0 0 0 max 1 1 1 }"
			k = 0; m = 1
			while (2 * m <= n) {
				t = k % 3 == 0 ? "1 0 0" : k % 3 == 1 ? "0 1 0" : "0 0 1"
				printf "solid s%d = union { s%d s%d { translate %s } }\n", k + 1, k, k, t
				k++; m *= 2
			}
			printf "object s%d\n", k
		}'
		return
	fi
	awk -v n="$2" -v fam="$1" 'BEGIN {
		k = int(exp(log(n) / 3) + 0.5); if (k * k * k < n) k++
		q = int(sqrt(n) + 0.5); if (q * q < n) q++
		print "object union {"
		for (i = 0; i < n; i++) {
			if (fam == "grid")
				printf "sphere { center %d %d %d radius 1 }\n", 3 * (i % k), 3 * (int(i / k) % k), 3 * int(i / (k * k))
			else if (fam == "rowx")
				printf "sphere { center %d 0 0 radius 1 }\n", 3 * i
			else if (fam == "rowy")
				printf "sphere { center 0 %d 0 radius 1 }\n", 3 * i
			else if (fam == "rowz")
				printf "sphere { center 0 0 %d radius 1 }\n", 3 * i
			else if (fam == "cylinders")
				printf "cylinder { from %d %d 0 to %d %d 2 radius 0.4 }\n", i % q, int(i / q), i % q, int(i / q)
			else if (fam == "identical")
				print "sphere { center 0 0 0 radius 1 }"
			else if (fam == "concentric")
				printf "sphere { center 0 0 0 radius %.9g }\n", 1 + i / 1000
		}
		print "}"
	}'
}

# primitives FAMILY N: how many the scene has (doubling: the power of two
# nearest N)
primitives() {
	if [ "$1" = doubling ]; then
		awk -v n="$2" 'BEGIN { m = 1; while (2 * m <= n) m *= 2;
		                       print (n / m > 2 * m / n) ? 2 * m : m }'
	else
		echo "$2"
	fi
}

# run VECINO SCENE: wall seconds of parse + compile, or "-" past the limit;
# the run's minor faults and peak KB in $tmp/mem ("" without GNU time)
gtime=
[ -x /usr/bin/time ] && /usr/bin/time -f %R true > /dev/null 2>&1 &&
	gtime=/usr/bin/time
run() {
	: > "$tmp/mem"
	t0=$(date +%s.%N)
	if timeout "$limit" ${gtime:+$gtime -o "$tmp/mem" -f "%R %M"} \
	       "$1" --info "$2" > "$tmp/info" 2>&1; then
		t1=$(date +%s.%N)
		echo "$t0 $t1" | awk '{ printf "%.3f", $2 - $1 }'
	else
		: > "$tmp/mem"
		echo "-"
	fi
}

# mem: "faults,peak_kb" of the last run, or "," without them
mem() {
	awk 'NF == 2 && $1 ~ /^[0-9]+$/ { f = $1; m = $2 }
	     END { printf "%s,%s", f, m }' "$tmp/mem"
}

csv="$out/compile.csv"
md="$out/compile.md"
echo "family,n,old_s,new_s,old_us_per_prim,new_us_per_prim,old_faults,old_peak_kb,new_faults,new_peak_kb" > "$csv"
{
	echo "# Compile growth: parse + compile wall time (vecino --info)"
	echo
	echo "$(date -u +%Y-%m-%d), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)."
	echo "Old: ${old:-(none)}; new: $new.  µs/prim is the time per primitive;"
	echo "'skip' is an old run predicted past ${budget} s, '-' one cut at ${limit} s;"
	echo "faults are minor page faults, peak the largest resident set (GNU time)."
	echo
	echo "| family | n | old s | new s | old µs/prim | new µs/prim | old/new | old faults | new faults | old peak MB | new peak MB |"
	echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
} > "$md"
for f in $families; do
	prev_old=
	prev_n=
	grow=1.5
	for n in $sizes; do
		p=$(primitives "$f" "$n")
		scene "$f" "$p" > "$tmp/s.scn"
		to=skip
		om=,
		if [ -n "$old" ]; then
			# the growth so far from the run below predicts this one
			go=$(awk -v t="${prev_old:-0}" -v a="${prev_n:-1}" -v b="$p" \
			         -v e="$grow" -v lim="$budget" \
			     'BEGIN { print (t == "-" || t == "skip" || t * (b / a) ^ e > lim) ? 0 : 1 }')
			if [ "$go" = 1 ]; then
				to=$(run "$old" "$tmp/s.scn")
				om=$(mem)
			fi
			# the exponent of that growth, between 1 and 2
			grow=$(awk -v t0="${prev_old:-}" -v t1="$to" -v a="${prev_n:-1}" -v b="$p" \
			     'BEGIN { e = 1.5; if (t0 + 0 > 0.05 && t1 + 0 > 0) e = log(t1 / t0) / log(b / a);
			              print (e < 1 ? 1 : (e > 2 ? 2 : e)) }')
		fi
		tn=$(run "$new" "$tmp/s.scn")
		nm=$(mem)
		echo "$f,$p,$to,$tn,$om,$nm" | awk -F, -v OFS=, '{
			po = ($3 + 0 > 0 || $3 == "0.000") ? sprintf("%.3f", 1e6 * $3 / $2) : ""
			pn = ($4 + 0 > 0 || $4 == "0.000") ? sprintf("%.3f", 1e6 * $4 / $2) : ""
			print $1, $2, $3, $4, po, pn, $5, $6, $7, $8 }' >> "$csv"
		tail -n 1 "$csv" | awk -F, '{
			r = ($3 + 0 > 0 && $4 + 0 > 0) ? sprintf("%.1f", $3 / $4) : ""
			om = $8 != "" ? sprintf("%.0f", $8 / 1024) : ""
			nm = $10 != "" ? sprintf("%.0f", $10 / 1024) : ""
			printf "| %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
			       $1, $2, $3, $4, $5, $6, r, $7, $9, om, nm }' >> "$md"
		prev_old=$to
		prev_n=$p
	done
done
echo "wrote $md and $csv"
