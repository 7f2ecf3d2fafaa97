#!/bin/sh
# test_embed.sh - the installed vecino as a program outside the tree sees
# it: the files of a staged `make install`, tests/embed/embed.c linked
# against the staged shared library and run, and the copy of embed.c that
# vecino(3) prints under EXAMPLES.
#
# Run by `make embed-test`, which stages the install, compiles EMBED with
# the flags of the staged vecino.pc and sets STAGE (the DESTDIR), BINDIR,
# LIBDIR, INCLUDEDIR, MANDIR, PKGCONFIGDIR, VERSION and SOVER.  Prints one
# "ok" or "FAIL" line a case; exits 1 when any case failed.

tl_name=test_embed
for v in STAGE BINDIR LIBDIR INCLUDEDIR MANDIR PKGCONFIGDIR VERSION SOVER \
         EMBED; do
	eval "val=\${$v:-}"
	if [ -z "$val" ]; then
		echo "test_embed.sh: $v is not set (run 'make embed-test')" >&2
		exit 1
	fi
done
. "$(dirname "$0")/testlib.sh"

# hexbytes FILE OFFSET COUNT: those bytes in lower-case hex, no blanks.
hexbytes() {
	od -An -tx1 -j"$2" -N"$3" "$1" 2>/dev/null | tr -d ' \n'
}

# mode FILE: its permission string, such as -rw-r--r--.
mode() {
	# shellcheck disable=SC2012  # ls -l is the portable way to a mode
	ls -ld "$1" 2>/dev/null | cut -c1-10
}

# ---- the installed files -----------------------------------------------

lib=$STAGE$LIBDIR
missing=
for f in "$BINDIR/vecino:-rwxr-xr-x" "$LIBDIR/libvecino.a:-rw-r--r--" \
         "$LIBDIR/libvecino.so.$VERSION:-rwxr-xr-x" \
         "$INCLUDEDIR/vecino.h:-rw-r--r--" \
         "$PKGCONFIGDIR/vecino.pc:-rw-r--r--" \
         "$MANDIR/man1/vecino.1:-rw-r--r--" \
         "$MANDIR/man3/vecino.3:-rw-r--r--" \
         "$MANDIR/man5/vecino.5:-rw-r--r--"; do
	path=${f%:*}
	want=${f##*:}
	got=$(mode "$STAGE$path")
	[ "$got" = "$want" ] || missing="$missing $path ($got, want $want)"
done
if [ -z "$missing" ]; then
	ok "install puts the binary, both libraries, the header, vecino.pc and" \
	   "three man pages in place, with modes 755/644"
else
	bad "installed files missing or of the wrong mode:$missing"
fi

links=
for l in "libvecino.so.$SOVER" libvecino.so; do
	if ! [ -L "$lib/$l" ] ||
	   [ "$(readlink "$lib/$l")" != "libvecino.so.$VERSION" ]; then
		links="$links $l"
	fi
done
if [ -z "$links" ]; then
	ok "libvecino.so.$SOVER and libvecino.so link to libvecino.so.$VERSION"
else
	bad "not links to libvecino.so.$VERSION:$links"
fi

if command -v readelf >/dev/null 2>&1; then
	soname=$(readelf -d "$lib/libvecino.so.$VERSION" |
	         sed -n 's/.*(SONAME).*\[\(.*\)\].*/\1/p')
	if [ "$soname" = "libvecino.so.$SOVER" ]; then
		ok "the shared library's soname is libvecino.so.$SOVER"
	else
		bad "the shared library's soname is '$soname'," \
		    "not libvecino.so.$SOVER"
	fi
else
	echo "skip - readelf is absent: soname not checked"
fi

pc=$STAGE$PKGCONFIGDIR/vecino.pc
# shellcheck disable=SC2016  # ${libdir} is pkg-config's, not the shell's
if grep -qx "Version: $VERSION" "$pc" && grep -qx 'Libs: -L${libdir} -lvecino' "$pc" &&
   grep -qx 'Cflags: -I${includedir}' "$pc"; then
	ok "vecino.pc: Version $VERSION, Libs -L\${libdir} -lvecino," \
	   "Cflags -I\${includedir}"
else
	bad "vecino.pc lacks its Version, Libs or Cflags line"
	sed 's/^/       | /' "$pc"
fi

# ---- the embedding program ------------------------------------------------

if command -v readelf >/dev/null 2>&1; then
	if readelf -d "$EMBED" | grep -q "(NEEDED).*\[libvecino\.so\.$SOVER\]"
	then
		ok "embed is linked dynamically against libvecino.so.$SOVER"
	else
		bad "embed does not need libvecino.so.$SOVER (a static link?)"
	fi
fi

if command -v ldd >/dev/null 2>&1; then
	where=$(LD_LIBRARY_PATH=$lib ldd "$EMBED" |
	        sed -n "s/^[[:space:]]*libvecino\.so\.$SOVER => \([^ ]*\).*/\1/p")
	if [ "$where" = "$lib/libvecino.so.$SOVER" ]; then
		ok "embed loads the staged libvecino.so.$SOVER"
	else
		bad "embed loads libvecino.so.$SOVER from '$where', not $lib"
	fi
fi

width=$(sed -n 's/^#define WIDTH  *\([0-9]*\)$/\1/p' "$root/tests/embed/embed.c")
height=$(sed -n 's/^#define HEIGHT  *\([0-9]*\)$/\1/p' "$root/tests/embed/embed.c")
LD_LIBRARY_PATH=$lib "$EMBED" "$T/embed.png" >"$T/stdout" 2>"$T/stderr"
rc=$?
sed 's/^/       > /' "$T/stdout" "$T/stderr"
if [ "$rc" -eq 0 ] && ! [ -s "$T/stderr" ] &&
   grep -q "^embed: wrote $T/embed.png, ${width}x$height, " "$T/stdout"; then
	ok "embed exits 0 and reports its picture"
else
	bad "embed exits 0 and reports its picture (exit $rc)"
fi

ihdr=$(printf '0000000d49484452%08x%08x' "$width" "$height")
if [ "$(hexbytes "$T/embed.png" 0 8)" = 89504e470d0a1a0a ] &&
   [ "$(hexbytes "$T/embed.png" 8 16)" = "$ihdr" ]; then
	ok "embed wrote a PNG (signature, IHDR ${width}x$height)," \
	   "$(wc -c <"$T/embed.png" | tr -d ' ') bytes"
else
	bad "embed wrote no ${width}x$height PNG (got" \
	    "$(hexbytes "$T/embed.png" 0 24))"
fi

# ---- vecino(3) prints the same program ------------------------------------

# The first literal display under EXAMPLES, with the mdoc escapes \e (a
# backslash) and \& (nothing) undone.
awk '/^\.Sh /{ ex = ($2 == "EXAMPLES") }
     ex && /^\.Bd -literal/ { on = 1; next }
     on && /^\.Ed/ { exit }
     on' "$root/man/vecino.3" | sed -e 's/\\&//g' -e 's/\\e/\\/g' >"$T/man.c"
if ! [ -s "$T/man.c" ]; then
	bad "vecino(3) has no literal display under EXAMPLES"
elif diff -u "$root/tests/embed/embed.c" "$T/man.c" >"$T/diff"; then
	ok "the program in vecino(3) EXAMPLES is tests/embed/embed.c" \
	   "($(wc -l <"$T/man.c" | tr -d ' ') lines)"
else
	bad "the program in vecino(3) EXAMPLES differs from tests/embed/embed.c"
	sed 's/^/       | /' "$T/diff"
fi

finish
