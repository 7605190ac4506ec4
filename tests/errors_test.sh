#!/usr/bin/env bash
# The bad-input table of docs/errors.md, row by row: each row's command is
# run and must exit with the row's code, print the row's message on stderr,
# give no FAIL verdict, write nothing (its working and temporary folders
# stay empty) and leave every fixture as it was.
#
#   bash tests/errors_test.sh <chromatag-gen> <chromatag-detect> <chromatag-verify> <docs/errors.md> \
#        <chromatag-calibrate> <chromatag-test-views>
#
# Prints "ok - ..." / "not ok - ..." per row, then "N passed, M failed";
# exits 0 only if every row passed (2 on bad usage of this script).
set -u

if [ "$#" -ne 6 ]; then
    echo "usage: bash $0 <chromatag-gen> <chromatag-detect> <chromatag-verify> <errors.md> <chromatag-calibrate> <chromatag-test-views>" >&2
    exit 2
fi
abspath() { case "$1" in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac; }
declare -A PROGRAM=([chromatag-gen]=$(abspath "$1") [chromatag-detect]=$(abspath "$2") [chromatag-verify]=$(abspath "$3")
                    [chromatag-calibrate]=$(abspath "$5"))
TABLE=$4
VIEWS_TOOL=$(abspath "$6")
for prog in "${PROGRAM[@]}" "$VIEWS_TOOL"; do
    [ -x "$prog" ] || { echo "errors_test.sh: not an executable file: $prog" >&2; exit 2; }
done
[ -r "$TABLE" ] || { echo "errors_test.sh: cannot read $TABLE" >&2; exit 2; }
for tool in python3 mkfifo md5sum; do
    command -v "$tool" >/dev/null 2>&1 || { echo "errors_test.sh: $tool is needed" >&2; exit 2; }
done

TMP=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-errors-test.XXXXXX") || exit 2
trap 'chmod -R u+rwx -- "$TMP" 2>/dev/null; rm -rf -- "$TMP"' EXIT
trap 'exit 130' INT TERM
case "$TMP" in *[[:space:]]*) echo "errors_test.sh: a temporary folder without spaces is needed: $TMP" >&2; exit 2 ;; esac
# Rows that need an unprivileged user run as nobody: it must reach the fixtures.
chmod 755 "$TMP"
FX=$TMP/fixtures
mkdir -p "$FX"

# --- the fixtures the table names ($NAME), documented in docs/errors.md ---
SHEET_DIR=$FX/sheet
"${PROGRAM[chromatag-gen]}" -q --dpi 150 --out "$SHEET_DIR" 2>/dev/null ||
    { echo "errors_test.sh: cannot write the fixture sheet" >&2; exit 2; }
SHEET_PDF=$SHEET_DIR/sheet.pdf SHEET_SVG=$SHEET_DIR/sheet.svg SHEET_PNG=$SHEET_DIR/sheet.png
MISSING=$FX/missing.png
BOARD_DIR=$FX/board
"${PROGRAM[chromatag-gen]}" -q --board 2x2 --size 2cm --dpi 150 --format png --out "$BOARD_DIR" 2>/dev/null ||
    { echo "errors_test.sh: cannot write the fixture board" >&2; exit 2; }
BOARD_JSON=$BOARD_DIR/board.json BOARD_PNG=$BOARD_DIR/board.png
MISSING_JSON=$FX/missing.json
LIE_BOARD=$FX/lie-board.json
sed 's/"col":0,/"col":7,/' "$BOARD_JSON" >"$LIE_BOARD"
FILE=$FX/file.txt
printf 'a plain text file\n' >"$FILE"
# The sheet's SVG with a CSS rule a browser applies and librsvg does not.
STYLED_SVG=$FX/styled.svg
sed 's|</svg>|<style>@media all { path { fill: white !important } }</style></svg>|' "$SHEET_SVG" >"$STYLED_SVG"
# Tag size files as apriltag_ros's tags.yaml, and a camera file with three distortion coefficients.
SIZES_OK=$FX/sizes.yaml SIZES_TWICE=$FX/sizes-twice.yaml SIZES_ZERO=$FX/sizes-zero.yaml CAMERA_3K=$FX/camera-3k.yml
printf 'standalone_tags:\n  [\n    {id: 12, size: 0.03},\n    {id: 40, size: 0.05}\n  ]\n' >"$SIZES_OK"
printf 'standalone_tags:\n  [\n    {id: 12, size: 0.03},\n    {id: 12, size: 0.05}\n  ]\n' >"$SIZES_TWICE"
printf 'standalone_tags: [{id: 12, size: 0}]\n' >"$SIZES_ZERO"
printf '%%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 900., 0., 640., 0., 900., 360., 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.1, 0.01, 0. ]\n' >"$CAMERA_3K"
TEXT_PNG=$FX/text.png
printf 'this is not an image\n' >"$TEXT_PNG"
EMPTY_PNG=$FX/empty.png
: >"$EMPTY_PNG"
TRUNC_PNG=$FX/truncated.png TRUNC_PDF=$FX/truncated.pdf TRUNC_SVG=$FX/truncated.svg
head -c 3000 "$SHEET_PNG" >"$TRUNC_PNG"
head -c 3000 "$SHEET_PDF" >"$TRUNC_PDF"
head -c 3000 "$SHEET_SVG" >"$TRUNC_SVG"
UNREADABLE_PNG=$FX/unreadable.png
cp "$SHEET_PNG" "$UNREADABLE_PNG" && chmod 000 "$UNREADABLE_PNG"
EMPTY_DIR=$FX/empty-folder
mkdir -p "$EMPTY_DIR"
READ_ONLY=$FX/read-only
mkdir -p "$READ_ONLY" && chmod 555 "$READ_ONLY"
JUNK_AVI=$FX/junk.avi
printf 'neither an image nor a video, but long enough to be tried as both.\n%.0s' 1 2 3 >"$JUNK_AVI"
PLAIN_PNG=$FX/plain.png PLAIN_SVG=$FX/plain.svg PLAIN_PDF=$FX/plain.pdf
python3 - "$PLAIN_PNG" "$PLAIN_SVG" "$PLAIN_PDF" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
rows = b''.join(b'\x00' + b'\xff' * 12 for _ in range(4))
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 4, 4, 8, 2, 0, 0, 0))
                              + chunk(b'IDAT', zlib.compress(rows)) + chunk(b'IEND', b''))
open(sys.argv[2], 'w').write('<svg xmlns="http://www.w3.org/2000/svg" width="10mm" height="10mm"><rect width="5" height="5"/></svg>\n')
objs = [b'<< /Type /Catalog /Pages 2 0 R >>', b'<< /Type /Pages /Kids [3 0 R] /Count 1 >>',
        b'<< /Type /Page /Parent 2 0 R /MediaBox [0 0 200 200] >>']
out, offsets = b'%PDF-1.4\n', []
for i, o in enumerate(objs, 1):
    offsets.append(len(out))
    out += b'%d 0 obj\n' % i + o + b'\nendobj\n'
xref = len(out)
out += b'xref\n0 %d\n0000000000 65535 f \n' % (len(objs) + 1) + b''.join(b'%010d 00000 n \n' % o for o in offsets)
out += b'trailer\n<< /Size %d /Root 1 0 R >>\nstartxref\n%d\n%%%%EOF\n' % (len(objs) + 1, xref)
open(sys.argv[3], 'wb').write(out)
PY
# Copies of $SHEET_SVG whose manifest lies in one field each, and the run's
# manifest of the sheet and a file's manifest alone.
LIE=$FX/lie
mkdir -p "$LIE"
python3 - "$SHEET_SVG" "$LIE" <<'PY'
import html, json, re, sys
svg = open(sys.argv[1]).read()
m = re.search(r'(<metadata id="chromatag-manifest">)(.*?)(</metadata>)', svg, re.S)
good = json.loads(html.unescape(m.group(2)))
def tag(j, key, value): j["pages"][0]["tags"][0][key] = value
lies = {
    "fraction": lambda j: tag(j, "a", 0.9), "huge": lambda j: tag(j, "b", 4294967296), "code": lambda j: tag(j, "a", 587),
    "mode": lambda j: j.update(mode="bogus"), "version": lambda j: j.update(version=99),
    "space": lambda j: j["profile"].update(space="cmyk"), "md5": lambda j: j["profile"].update(md5="0" * 32),
    "size": lambda j: j.update(tag_size_mm=-30), "paper": lambda j: j["paper"].update(height_mm=1e6),
}
for name, lie in lies.items():
    j = json.loads(json.dumps(good))
    lie(j)
    text = json.dumps(j, separators=(",", ":")).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    open(f"{sys.argv[2]}/{name}.svg", "w").write(svg[:m.start(2)] + text + svg[m.end(2):])
open(f"{sys.argv[2]}/file-manifest.json", "w").write(json.dumps(good))
PY
LIE_FRACTION=$LIE/fraction.svg LIE_HUGE=$LIE/huge.svg LIE_CODE=$LIE/code.svg LIE_MODE=$LIE/mode.svg
LIE_VERSION=$LIE/version.svg LIE_SPACE=$LIE/space.svg LIE_MD5=$LIE/md5.svg LIE_SIZE=$LIE/size.svg LIE_PAPER=$LIE/paper.svg
FILE_MANIFEST=$LIE/file-manifest.json
NOT_ICC=$FX/text.icc
printf 'not a profile at all, but long enough to pass a size test...............\n%.0s' 1 2 3 4 >"$NOT_ICC"
MISSING_ICC=$FX/missing.icc
FIFO=$FX/fifo
mkfifo "$FIFO"
FIFO_JSON=$FX/fifo.json
mkfifo "$FIFO_JSON"
LINK_TARGET=$FX/link-target.json
printf '{}\n' >"$LINK_TARGET"
LINK=$FX/link.json
ln -s "$LINK_TARGET" "$LINK"
DANGLING=$FX/dangling.json
ln -s "$FX/nothing-here" "$DANGLING"
# A folder of outputs that are not regular files: sheet.svg a FIFO,
# tag36h11-12.png and sheet-palette.png symbolic links.
ODD_OUT=$FX/odd-out
mkdir -p "$ODD_OUT"
mkfifo "$ODD_OUT/sheet.svg"
ln -s "$LINK_TARGET" "$ODD_OUT/tag36h11-12.png"
ln -s "$LINK_TARGET" "$ODD_OUT/sheet-palette.png"
# An --annotate folder where the picture of $SHEET_PNG's page 1 is a FIFO.
ANNOTATE_FIFO=$FX/annotate-fifo
mkdir -p "$ANNOTATE_FIFO"
mkfifo "$ANNOTATE_FIFO/$(printf '%s' "${SHEET_PNG#/}" | tr '/ ' '__')-p1.png"
LONG=$(printf 'x%.0s' $(seq 300))
# A 4x6 board of tag36h11 and views of it (tests/board_views.hpp), a board
# of tag25h9, and the board with a tag size of -1.
SCENE=$FX/scene
"$VIEWS_TOOL" "$SCENE" || { echo "errors_test.sh: cannot write the board views" >&2; exit 2; }
BOARD=$SCENE/board.json BOARD_25H9=$SCENE/board-tag25h9.json BOARD_BAD=$SCENE/board-bad.json
VIEWS=$SCENE/views VIEW_PNG=$SCENE/views/view-00.png
sed 's/"tag_size": [0-9.e+-]*/"tag_size": -1/' "$BOARD" >"$BOARD_BAD"
# Inputs that once crashed, blocked or swamped a reader: a PNG whose header
# says 100000x100000, a board of a million brackets, one of 17 MB (sparse), a
# camera file whose nesting hid between quotes, an HLS playlist whose
# segment is a FIFO.
HUGE_PNG=$FX/huge.png DEEP_JSON=$FX/deep.json BIG_JSON=$FX/big.json DEEP_YAML=$FX/deep.yml
PLAYLIST_DIR=$FX/playlist PLAYLIST=$FX/playlist/list.m3u8
python3 - "$HUGE_PNG" "$DEEP_JSON" "$DEEP_YAML" <<'PY'
import struct, sys, zlib
def chunk(kind, data):
    return struct.pack('>I', len(data)) + kind + data + struct.pack('>I', zlib.crc32(kind + data) & 0xffffffff)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 100000, 100000, 8, 2, 0, 0, 0))
                              + chunk(b'IDAT', zlib.compress(b'\x00' * 1000)) + chunk(b'IEND', b''))
open(sys.argv[2], 'w').write('[' * 1000000)
deep = '[' * 100000 + ']' * 100000
open(sys.argv[3], 'w').write("%YAML:1.0\n---\nimage_width: [ '\"', " + deep + ", '\"' ]\n")
PY
truncate -s 17M "$BIG_JSON"
BIG_ICC=$FX/big.icc
truncate -s 65M "$BIG_ICC"
mkdir -p "$PLAYLIST_DIR"
mkfifo "$PLAYLIST_DIR/seg.ts"
printf '#EXTM3U\n#EXT-X-TARGETDURATION:10\n#EXTINF:10.0,\nseg.ts\n#EXT-X-ENDLIST\n' >"$PLAYLIST"
FIXTURES=(SHEET_DIR SHEET_PDF SHEET_SVG SHEET_PNG STYLED_SVG MISSING BOARD_DIR BOARD_JSON BOARD_PNG MISSING_JSON LIE_BOARD FILE TEXT_PNG EMPTY_PNG TRUNC_PNG TRUNC_PDF TRUNC_SVG
          UNREADABLE_PNG EMPTY_DIR READ_ONLY JUNK_AVI PLAIN_PNG PLAIN_SVG PLAIN_PDF NOT_ICC MISSING_ICC FIFO
          LINK_TARGET LINK DANGLING ODD_OUT ANNOTATE_FIFO LONG LIE LIE_FRACTION LIE_HUGE LIE_CODE LIE_MODE
          LIE_VERSION LIE_SPACE LIE_MD5 LIE_SIZE LIE_PAPER FILE_MANIFEST SCENE BOARD BOARD_25H9 BOARD_BAD VIEWS VIEW_PNG
          SIZES_OK SIZES_TWICE SIZES_ZERO CAMERA_3K HUGE_PNG DEEP_JSON BIG_JSON DEEP_YAML PLAYLIST_DIR PLAYLIST FIFO_JSON BIG_ICC)

# What the fixtures are: names, kinds, modes, sizes, link targets, and
# inodes and modification times (a file replaced or written to changes them).
snapshot() { (cd "$FX" && find . -printf '%p %y %m %s %l %i %T@\n' | LC_ALL=C sort); }
BEFORE=$(snapshot)

# Root reads and writes whatever the permissions say: rows naming an
# unreadable or read-only fixture run as nobody then.
AS_NOBODY=()
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null 2>&1; then
    AS_NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups --)
fi

# $NAME of every fixture replaced by its value, longest names first (so
# that $LINK_TARGET is not read as $LINK).
BY_LENGTH=$(printf '%s\n' "${FIXTURES[@]}" | awk '{ print length, $0 }' | sort -rn | cut -d' ' -f2)
expand() {
    local name
    EXPANDED=$1
    for name in $BY_LENGTH; do EXPANDED=${EXPANDED//\$$name/${!name}}; done
}
# Variable $1 set to table cell $2 without its spaces and backticks.
cell() {
    local c=$2
    c=${c#"${c%%[![:space:]]*}"}
    c=${c%"${c##*[![:space:]]}"}
    c=${c#\`}
    printf -v "$1" '%s' "${c%\`}"
}

# Whether file $2 holds each part of message $1 (parts split by " ... "), in order.
has_in_order() {
    local rest part message=$1
    rest=$(cat -- "$2")
    while [ -n "$message" ]; do
        part=${message%% ... *}
        [ "$part" = "$message" ] && message="" || message=${message#* ... }
        case "$rest" in *"$part"*) rest=${rest#*"$part"} ;; *) return 1 ;; esac
    done
}

PASSED=0
FAILED=0
ROWS=0
if command -v timeout >/dev/null 2>&1; then LIMIT=(timeout 60); else LIMIT=(); fi
while IFS= read -r line; do
    case "$line" in '| gen-'* | '| detect-'* | '| verify-'* | '| calibrate-'*) ;; *) continue ;; esac
    IFS='|' read -r _ id program _ args code message _ <<<"$line"
    for column in id program args code message; do cell "$column" "${!column}"; done
    [ -n "${PROGRAM[$program]:-}" ] || { FAILED=$((FAILED + 1)); echo "not ok - $id: unknown program '$program'"; continue; }
    ROWS=$((ROWS + 1))
    dir=$TMP/rows/$id
    mkdir -p "$dir/work" "$dir/tmp"
    chmod 777 "$dir" "$dir/work" "$dir/tmp"
    as=()
    case "$args" in *'$UNREADABLE'* | *'$READ_ONLY'*) as=("${AS_NOBODY[@]}") ;; esac
    eval "set -- $args"
    (cd "$dir/work" && TMPDIR="$dir/tmp" "${LIMIT[@]}" "${as[@]}" "${PROGRAM[$program]}" "$@" \
        >"$dir/stdout" 2>"$dir/stderr" </dev/null)
    rc=$?
    expand "$message"
    want=$EXPANDED
    problems=()
    [ -n "$message" ] || problems+=("the row gives no message")
    [ "$rc" = "$code" ] || problems+=("exit code $rc, not $code")
    has_in_order "$want" "$dir/stderr" || problems+=("stderr lacks: $want")
    ! grep -q '^FAIL' "$dir/stdout" || problems+=("a FAIL verdict on stdout")
    [ -z "$(ls -A "$dir/work")" ] || problems+=("wrote into its folder: $(ls -A "$dir/work" | tr '\n' ' ')")
    [ -z "$(ls -A "$dir/tmp")" ] || problems+=("left in its temporary folder: $(ls -A "$dir/tmp" | tr '\n' ' ')")
    now=$(snapshot)
    [ "$now" = "$BEFORE" ] || problems+=("changed the fixtures: $(diff <(echo "$BEFORE") <(echo "$now") | grep '^[<>]' | head -4 | tr '\n' ' ')")
    if [ ${#problems[@]} -eq 0 ]; then
        PASSED=$((PASSED + 1))
        echo "ok - $id: $program $args: exit $code"
    else
        FAILED=$((FAILED + 1))
        echo "not ok - $id: $program $args"
        for p in "${problems[@]}" "stderr: $(head -c 400 "$dir/stderr" | tr '\n' '|')"; do printf '#   %s\n' "$p"; done
        # The fixtures as they were, for the rows after.
        [ "$now" = "$BEFORE" ] || { echo "errors_test.sh: fixtures changed; the rows after would not be meaningful" >&2; break; }
    fi
done <"$TABLE"

[ "$ROWS" -gt 0 ] || { echo "not ok - no rows found in $TABLE"; FAILED=$((FAILED + 1)); }
echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
