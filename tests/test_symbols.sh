#!/bin/sh
# test_symbols.sh - checks the exports of the shared library against the
# public header: every exported symbol starts with vc_, every function
# declared in include/vecino.h is exported, and nothing else is (internals
# stay hidden).
#
# Usage, from anywhere:  sh tests/test_symbols.sh build/libvecino.so
# Exits 1, listing the offenders, when a check fails.

set -u
LC_ALL=C
export LC_ALL

lib=${1:-}
root=$(cd "$(dirname "$0")/.." && pwd) || exit 1
header=$root/include/vecino.h

if [ -z "$lib" ] || ! [ -f "$lib" ]; then
	echo "test_symbols.sh: no shared library '$lib' (usage: $0 libvecino.so)" >&2
	exit 1
fi
if ! command -v nm >/dev/null 2>&1; then
	echo "test_symbols.sh: nm is missing (package binutils)" >&2
	exit 1
fi

T=$(mktemp -d "${TMPDIR:-/tmp}/vecino-sym.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT PIPE TERM

# Exported names, without symbol versions.  Older linkers also export the
# symbols they define themselves (_init, _edata...); those are not ours.
if ! nm -D --defined-only "$lib" >"$T/nm" 2>"$T/nm.err"; then
	echo "FAIL - nm -D --defined-only $lib:" >&2
	cat "$T/nm.err" >&2
	exit 1
fi
awk 'NF >= 2 { sub(/@.*/, "", $NF); print $NF }' "$T/nm" |
	grep -v -x -e _init -e _fini -e _edata -e _end -e __bss_start |
	sort -u >"$T/exported"

# Functions declared in the header: names followed by '(' outside comments.
awk '
{
	line = $0; out = ""
	while (line != "") {
		if (incomment) {
			i = index(line, "*/")
			if (i == 0) line = ""
			else { line = substr(line, i + 2); incomment = 0 }
		} else {
			i = index(line, "/*")
			if (i == 0) { out = out line; line = "" }
			else {
				out = out substr(line, 1, i - 1) " "
				line = substr(line, i + 2); incomment = 1
			}
		}
	}
	print out
}' "$header" | grep -o 'vc_[a-z_0-9]*(' | tr -d '(' | sort -u >"$T/declared"

nfail=0

offenders=$(grep -v '^vc_' "$T/exported")
if [ -z "$offenders" ]; then
	echo "ok   - all $(wc -l <"$T/exported" | tr -d ' ') exported symbols start with vc_"
else
	echo "FAIL - exported symbols without the vc_ prefix:"
	echo "$offenders" | sed 's/^/       /'
	nfail=$((nfail + 1))
fi

if ! [ -s "$T/declared" ]; then
	echo "FAIL - no function declarations found in $header"
	nfail=$((nfail + 1))
else
	missing=$(comm -23 "$T/declared" "$T/exported")
	if [ -z "$missing" ]; then
		echo "ok   - all $(wc -l <"$T/declared" | tr -d ' ') functions of include/vecino.h are exported"
	else
		echo "FAIL - declared in include/vecino.h but not exported:"
		echo "$missing" | sed 's/^/       /'
		nfail=$((nfail + 1))
	fi

	extra=$(grep '^vc_' "$T/exported" | comm -13 "$T/declared" -)
	if [ -z "$extra" ]; then
		echo "ok   - every exported vc_ symbol is declared in include/vecino.h"
	else
		echo "FAIL - exported but not declared in include/vecino.h (internals must be hidden):"
		echo "$extra" | sed 's/^/       /'
		nfail=$((nfail + 1))
	fi
fi

[ "$nfail" -eq 0 ]
