# shellcheck shell=sh
# testlib.sh - what the shell tests share, sourced by each of them after it
# sets `tl_name` (its own name, for messages) and, when it runs vecino,
# `need_vecino=1`.  Gives $root (the repository), $VECINO (absolute),
# $T (a temporary directory, removed on exit), ok / bad / skip for one
# line a case, and finish, which prints the count and sets the status.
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
trap 'rm -rf "$T"' EXIT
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
