#!/bin/sh
# test_lang_stack.sh - the command on deeply nested input under a small
# stack (ulimit -s): the scene language and OpenSCAD's CSG export nested
# to their limit of 20,000 levels read with `--info`, and beyond it fail
# with the limit's message and place, status 1.  Never a signal.
#
# Usage, from the repository root:
#   VECINO=build/vecino sh tests/test_lang_stack.sh
# Prints one "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_lang_stack
need_vecino=1
. "$(dirname "$0")/testlib.sh"

# nest FILE HEAD OPEN N MID CLOSE: HEAD, N times OPEN, MID, N times CLOSE
# and a newline, into FILE.
nest() {
	awk -v h="$2" -v o="$3" -v n="$4" -v m="$5" -v c="$6" 'BEGIN {
		s = h; for (i = 0; i < n; i++) s = s o; s = s m
		for (i = 0; i < n; i++) s = s c; print s }' >"$1"
}

# run STACK_KIB WANT_STATUS WANT_ERROR DESC FILE: vecino --info FILE with
# the stack limited to STACK_KIB; its status must be the one wanted, and
# its standard error one line ending in WANT_ERROR (empty: no message).
run() {
	(ulimit -s "$1" && exec "$VECINO" --info "$5") >"$T/stdout" 2>"$T/stderr"
	got=$?
	lines=$(wc -l <"$T/stderr")
	last=$(tail -n 1 "$T/stderr")
	if [ -z "$3" ]; then
		case_ok=$([ "$lines" -eq 0 ] && echo 1)
	else
		case_ok=$([ "$lines" -eq 1 ] && [ "${last%"$3"}" != "$last" ] && echo 1)
	fi
	if [ "$got" -eq "$2" ] && [ -n "$case_ok" ]; then
		ok "$4 (stack ${1} KiB): status $got"
	else
		bad "$4 (stack ${1} KiB): status $got, expected $2"
	fi
}

# the issue's case, and the limit itself
nest "$T/u.scn" 'object ' 'union { ' 9999 'sphere {}' ' }'
nest "$T/limit.scn" 'object ' 'union { ' 19999 'sphere {}' ' }'
nest "$T/over.scn" 'object ' 'union { ' 20000 'sphere {}' ' }'
nest "$T/limit.csg" '' 'group(){' 19999 'cube(1);' '}'
nest "$T/over.csg" '' 'group(){' 20000 'cube(1);' '}'
nest "$T/vec.csg" 'cube(' '[' 20001 '1' ']' ');'
for kib in 256 1024 8192; do
	run "$kib" 0 '' "9999 nested unions" "$T/u.scn"
	run "$kib" 0 '' "20000 nested solids" "$T/limit.scn"
	run "$kib" 1 "$T/over.scn:1:160008: nesting too deep (limit 20000)" \
	    "20001 nested solids" "$T/over.scn"
	run "$kib" 0 '' "20000 nested OpenSCAD calls" "$T/limit.csg"
	run "$kib" 1 "$T/over.csg:1:160001: nesting too deep (limit 20000)" \
	    "20001 nested OpenSCAD calls" "$T/over.csg"
	run "$kib" 1 "$T/vec.csg:1:20006: nesting too deep (limit 20000)" \
	    "20001 nested OpenSCAD vectors" "$T/vec.csg"
done

finish
