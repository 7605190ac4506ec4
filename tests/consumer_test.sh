#!/usr/bin/env bash
# The install as a user meets it: `cmake --install` into a fresh prefix,
# then a small project (tests/consumer/) built against it twice, with
# find_package and with pkg-config, run on the example sheet; the installed
# programs find their data under the prefix, also once the prefix is moved.
#
#   bash tests/consumer_test.sh <build folder> <example sheet PNG>
#
# Prints "ok - ..." / "not ok - ..." a check, then "N passed, M failed";
# exits 0 only if every check passed (2 on bad usage).
set -u
if [ "$#" -ne 2 ] || [ ! -f "$1/CMakeCache.txt" ] || [ ! -f "$2" ]; then
    echo "usage: bash $0 <build folder> <example sheet PNG>" >&2
    exit 2
fi
BUILD=$(cd "$1" && pwd)
SHEET=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
SRC=$(cd "$(dirname "$0")/.." && pwd)
TMP=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-consumer.XXXXXX") || exit 2
trap 'rm -rf -- "$TMP"' EXIT
PASSED=0
FAILED=0
check() {  # check NAME COMMAND...: passes when the command succeeds
    local name=$1; shift
    if "$@" >"$TMP/check.out" 2>&1; then PASSED=$((PASSED + 1)); echo "ok - $name"
    else FAILED=$((FAILED + 1)); echo "not ok - $name"; sed 's/^/    /' "$TMP/check.out" | head -20; fi
}
# The ids the consumer printed must be those of the example sheet: 12 and 40, each with its code B.
ids_are_12_40() { [ "$(grep -v '^chromatag ' "$1")" = "$(printf '12 12\n40 40')" ]; }

P=$TMP/prefix
VERSION=$("$BUILD/chromatag-gen" --version | awk '{print $2}')
check "cmake --install into a fresh prefix" cmake --install "$BUILD" --prefix "$P"
LIBDIR=$(dirname "$(find "$P" -name 'libchromatag.so*' -o -name 'libchromatag.a' | head -1)")
for f in bin/chromatag-gen bin/chromatag-detect bin/chromatag-verify include/chromatag/detect.hpp include/chromatag/version.hpp \
         share/chromatag/families/tag36h11.json share/chromatag/profiles/swop.json; do
    check "installs $f" test -f "$P/$f"
done
check "installs ChromaTagConfig.cmake and its version file" \
    sh -c 'test -f "$1/cmake/ChromaTag/ChromaTagConfig.cmake" && test -f "$1/cmake/ChromaTag/ChromaTagConfigVersion.cmake"' _ "$LIBDIR"
check "installs chromatag.pc" test -f "$LIBDIR/pkgconfig/chromatag.pc"
if [ -f "$LIBDIR/libchromatag.so" ]; then
    check "the shared library's SONAME carries the version" \
        sh -c 'objdump -p "$1/libchromatag.so" | grep -q "SONAME *libchromatag.so.$2"' _ "$LIBDIR" "${VERSION%.*}"
fi

# A static libchromatag needs what it links privately (pkg-config --static).
PC_STATIC=""
[ -f "$LIBDIR/libchromatag.so" ] || PC_STATIC=--static

# find_package
check "the consumer configures with find_package(ChromaTag)" \
    cmake -S "$SRC/tests/consumer" -B "$TMP/by-cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P"
check "the consumer builds against the install (find_package)" cmake --build "$TMP/by-cmake"
"$TMP/by-cmake/detect_sheet" "$SHEET" >"$TMP/by-cmake.out" 2>&1
check "find_package consumer prints ids 12 and 40 with their codes B" ids_are_12_40 "$TMP/by-cmake.out"
if [ -z "$PC_STATIC" ]; then
    check "find_package consumer links the installed library" \
        sh -c 'ldd "$1" | grep -q "$2/libchromatag"' _ "$TMP/by-cmake/detect_sheet" "$LIBDIR"
fi

# pkg-config
export PKG_CONFIG_PATH=$LIBDIR/pkgconfig
check "pkg-config --modversion chromatag is the programs' version" test "$(pkg-config --modversion chromatag)" = "$VERSION"
check "the consumer builds with pkg-config" sh -c \
    'c++ -std=c++20 -O1 "$1" -o "$2" $(pkg-config $3 --cflags --libs chromatag) -Wl,-rpath,"$(pkg-config --variable=libdir chromatag)"' \
    _ "$SRC/tests/consumer/detect_sheet.cpp" "$TMP/by-pc" "$PC_STATIC"
"$TMP/by-pc" "$SHEET" >"$TMP/by-pc.out" 2>&1
check "pkg-config consumer prints ids 12 and 40 with their codes B" ids_are_12_40 "$TMP/by-pc.out"
check "the consumer reports the programs' version" grep -qx "chromatag $VERSION" "$TMP/by-pc.out"

# The library finds its data under the prefix: an unknown family names the
# installed folder it searched.
# (A program linking the static library finds it from where the program
# is, not the library: it is told with CHROMATAG_DATA, from the .pc file.)
data_env=()
[ -z "$PC_STATIC" ] || data_env=(CHROMATAG_DATA="$(pkg-config --variable=datadir chromatag)")
env "${data_env[@]}" "$TMP/by-pc" "$SHEET" nosuchfamily >"$TMP/unknown.out" 2>&1
rc=$?
check "the consumer's unknown family is an error (exit 2)" test "$rc" = 2
check "an unknown family names the installed families folder" grep -qF "$P/share/chromatag/families" "$TMP/unknown.out"

# The Python module, when built, where Debian's python3 finds it under the
# prefix: it reads the sheet as the C++ consumer does, with the install's data.
PYDIR=$P/lib/python3/dist-packages
if grep -q '^CHROMATAG_PYTHON:BOOL=ON' "$BUILD/CMakeCache.txt"; then
    check "installs the Python module into lib/python3/dist-packages" sh -c 'ls "$1"/chromatag*.so' _ "$PYDIR"
    check "the installed Python module reads ids 12 and 40 from the sheet, version $VERSION" \
        env PYTHONPATH="$PYDIR" /usr/bin/python3 -c '
import sys, chromatag
assert chromatag.__version__ == sys.argv[2], chromatag.__version__
name, frame = next(chromatag.frames(sys.argv[1]))
ids = sorted((d.a.id, d.b.id) for d in chromatag.Detector().detect(frame))
assert ids == [(12, 12), (40, 40)], ids
' "$SHEET" "$VERSION"
    check "the installed Python module names the installed families folder for an unknown family" \
        env PYTHONPATH="$PYDIR" /usr/bin/python3 -c '
import sys, chromatag
try:
    chromatag.Detector("nosuchfamily")
except ValueError as e:
    assert sys.argv[1] in str(e), str(e)
else:
    sys.exit("no error")
' "$P/share/chromatag/families"
fi

# The programs, moved with their prefix, use its data, not the source tree's.
M=$TMP/moved
mv "$P" "$M"
check "the moved programs run" "$M/bin/chromatag-gen" --ids 12,40 --size 3cm --format png --out "$TMP/sheet" --manifest "$TMP/run.json"
check "the moved verifier passes what the moved generator wrote" "$M/bin/chromatag-verify" --set "$TMP/run.json" "$TMP/sheet/sheet.png"
rm "$M/share/chromatag/families/tag16h5.json"
"$M/bin/chromatag-gen" --family tag16h5 --ids 1 --out "$TMP/none" >"$TMP/gone.out" 2>&1
rc=$?
check "a family removed from the moved prefix is unknown there: exit 2" test "$rc" = 2
check "and the message names the moved prefix's families folder" grep -qF "$M/share/chromatag/families" "$TMP/gone.out"
check "and nothing was written" test ! -e "$TMP/none"
check "CHROMATAG_DATA points the programs at another data folder" \
    env CHROMATAG_DATA="$SRC" "$M/bin/chromatag-gen" --family tag16h5 --ids 1 --format svg --out "$TMP/other"

echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
