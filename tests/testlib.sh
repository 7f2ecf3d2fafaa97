# shellcheck shell=sh
# testlib.sh - what the shell tests share, sourced by each of them after it
# sets `tl_name` (its own name, for messages) and, when it runs vecino,
# `need_vecino=1`.  Gives $root (the repository), $VECINO (absolute),
# $T (a temporary directory, removed on exit, when a background job whose
# pid is in $bgpid is killed too), ok / bad / skip for one line a case,
# finish, which prints the count and sets the status, the file checks
# hexbytes, is_png and no_temps, and heavy_scene.
set -u
LC_ALL=C
export LC_ALL

root=$(cd "$(dirname "$0")/.." && pwd) || exit 1

if [ "${need_vecino:-0}" = 1 ]; then
	VECINO=${VECINO:-build/vecino}
	case $VECINO in
	*/*) case $VECINO in /*) ;; *) VECINO=$(pwd)/$VECINO ;; esac ;;
	esac
	if ! [ -x "$VECINO" ] && ! command -v "$VECINO" >/dev/null 2>&1; then
		echo "$tl_name.sh: no vecino at '$VECINO' (set VECINO)" >&2
		exit 1
	fi
fi

T=$(mktemp -d "${TMPDIR:-/tmp}/vecino-$tl_name.XXXXXX") || exit 1
bgpid=
trap 'if [ -n "$bgpid" ]; then kill "$bgpid" 2>/dev/null; fi; rm -rf "$T"' EXIT
trap 'exit 1' HUP INT PIPE TERM

npass=0
nfail=0

ok() {
	npass=$((npass + 1))
	printf 'ok   - %s\n' "$*"
}

# A failed case: its line, then the stderr of the last run, indented.
bad() {
	nfail=$((nfail + 1))
	printf 'FAIL - %s\n' "$*"
	if [ -s "$T/stderr" ]; then
		head -c 2000 "$T/stderr" | sed 's/^/       | /'
	fi
}

skip() {
	printf 'skip - %s\n' "$*"
}

finish() {
	echo "$tl_name.sh: $npass passed, $nfail failed"
	[ "$nfail" -eq 0 ]
}

# hexbytes FILE OFFSET COUNT: those bytes in lower-case hex, no blanks.
hexbytes() {
	od -An -tx1 -j"$2" -N"$3" "$1" 2>/dev/null | tr -d ' \n'
}

# is_png FILE: whether FILE is a regular file that starts as a PNG does.
is_png() {
	[ -f "$1" ] && [ "$(hexbytes "$1" 0 8)" = 89504e470d0a1a0a ]
}

# Whether DIR holds a leftover temporary file of the writers.
no_temps() {
	for no_temps_f in "$1"/*.tmp* "$1"/.*.tmp*; do
		[ -e "$no_temps_f" ] && return 1
	done
	return 0
}

# heavy_scene FILE: writes a scene that takes seconds to render at a few
# million pixels: a sphere drilled by 60 thin cylinders, with shadows.
heavy_scene() {
	{
		echo 'shadows'
		echo 'light { position 10 -10 12 }'
		echo 'light { position -10 -5 8 }'
		echo 'object plane { normal 0 0 1  offset -3 }'
		echo 'object difference {'
		echo '  sphere { radius 3 }'
		awk 'BEGIN { for (i = 0; i < 60; i++)
		     printf "  cylinder { from -5 0 %.2f  to 5 0.%d 0  radius 0.04 }\n",
		            -2.8 + i * 0.1, i }'
		echo '}'
	} >"$1"
}
