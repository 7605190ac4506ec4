#!/usr/bin/env bash
# End-to-end test of the chromatag-gen, chromatag-detect, chromatag-verify and
# chromatag-calibrate command lines; chromatag-test-views writes a board and
# views of it by a known camera (tests/board_views.hpp).
#
#   bash tests/cli_test.sh <chromatag-gen> <chromatag-detect> <chromatag-verify> <chromatag-calibrate> <chromatag-test-views>
#
# Prints one "ok - ..." / "not ok - ..." line per check, then "N passed, M failed".
# Exits 0 only if every check passed (1 if any failed, 2 on bad usage of this script).
set -u

if [ "$#" -ne 5 ]; then
    echo "usage: bash $0 <chromatag-gen> <chromatag-detect> <chromatag-verify> <chromatag-calibrate> <chromatag-test-views>" >&2
    exit 2
fi

# Absolute paths, so that nothing depends on the working directory.
abspath() { case "$1" in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac; }
GEN=$(abspath "$1")
DET=$(abspath "$2")
VER=$(abspath "$3")
CAL=$(abspath "$4")
VIEWS_TOOL=$(abspath "$5")
for prog in "$GEN" "$DET" "$VER" "$CAL" "$VIEWS_TOOL"; do
    if [ ! -x "$prog" ]; then
        echo "cli_test.sh: not an executable file: $prog" >&2
        exit 2
    fi
done
if ! command -v python3 >/dev/null 2>&1; then
    echo "cli_test.sh: python3 is needed to check the JSON output" >&2
    exit 2
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-cli-test.XXXXXX") || { echo "cli_test.sh: mktemp -d failed" >&2; exit 2; }
trap 'rm -rf -- "$TMP"' EXIT
trap 'exit 130' INT TERM

DPI=150
PASSED=0
FAILED=0

pass() { PASSED=$((PASSED + 1)); echo "ok - $1"; }
fail() {
    FAILED=$((FAILED + 1))
    echo "not ok - $1"
    shift
    # Diagnostics, indented as TAP comments.
    local line
    for line in "$@"; do printf '#   %s\n' "$line"; done
}

# check DESCRIPTION COMMAND...: passes if COMMAND succeeds.
check() {
    local desc=$1
    shift
    if "$@"; then pass "$desc"; else fail "$desc" "last command: ${LAST_CMD:-}" "exit code: ${RC:-}" \
        "stdout: $(head -c 400 "$TMP/stdout" 2>/dev/null | tr '\n' '|')" \
        "stderr: $(head -c 400 "$TMP/stderr" 2>/dev/null | tr '\n' '|')"; fi
}

# run PROGRAM ARGS...: runs with a time limit, stdout -> $TMP/stdout, stderr -> $TMP/stderr, exit code -> $RC.
if command -v timeout >/dev/null 2>&1; then LIMIT=(timeout 60); else LIMIT=(); fi
run() {
    LAST_CMD="$*"
    "${LIMIT[@]}" "$@" >"$TMP/stdout" 2>"$TMP/stderr" </dev/null
    RC=$?
}

rc_is() { [ "$RC" -eq "$1" ]; }
rc_nonzero() { [ "$RC" -ne 0 ]; }
stdout_has() { grep -Eq -- "$1" "$TMP/stdout"; }
# The number after the word $1 on stdout is within the fraction $3 of $2.
stdout_near() {
    local got
    got=$(grep -Eo -- "(^|[^a-z_])$1 -?[0-9.]+" "$TMP/stdout" | head -1 | grep -Eo -- '-?[0-9.]+$') || return 1
    awk -v g="$got" -v w="$2" -v f="$3" 'BEGIN { d = g / w - 1; exit !(d <= f && d >= -f) }'
}
stderr_has() { grep -Eq -- "$1" "$TMP/stderr"; }
stderr_has_fixed() { grep -Fq -- "$1" "$TMP/stderr"; }
# A folder that is absent, or empty (hidden files included).
absent_or_empty() { [ ! -e "$1" ] || { [ -d "$1" ] && [ -z "$(ls -A -- "$1")" ]; }; }
# The exact sorted list of names (hidden included) in folder $1 equals the remaining arguments.
exactly_files() {
    local dir=$1
    shift
    [ -d "$dir" ] || return 1
    [ "$(ls -A -- "$dir" | LC_ALL=C sort)" = "$(printf '%s\n' "$@" | LC_ALL=C sort)" ]
}
starts_with_bytes() { [ -f "$1" ] && [ "$(head -c "${#2}" -- "$1")" = "$2" ]; }
png_signature() { [ -f "$1" ] && [ "$(head -c 8 -- "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
file_has() { [ -f "$1" ] && grep -Fq -- "$2" "$1"; }
same_files() {
    local a=$1 b=$2 f
    for f in sheet.pdf sheet.svg sheet.png; do cmp -s -- "$a/$f" "$b/$f" || return 1; done
}
# Escape a string for use in an extended regex.
re_escape() { printf '%s' "$1" | sed 's/[][\.*^$+?(){}|/]/\\&/g'; }

# --- --version and --help -----------------------------------------------------
for pair in "chromatag-gen:$GEN" "chromatag-detect:$DET" "chromatag-calibrate:$CAL"; do
    name=${pair%%:*}
    prog=${pair#*:}
    run "$prog" --version
    check "$name --version exits 0" rc_is 0
    check "$name --version prints the program name and a version number" \
        stdout_has "^$name v?[0-9]+\.[0-9]+(\.[0-9]+)?"
    run "$prog" --help
    check "$name --help exits 0" rc_is 0
    check "$name --help contains \"Examples\"" stdout_has "Examples"
done

# --- chromatag-gen with defaults ----------------------------------------------
OUT1="$TMP/out1"
run "$GEN" --dpi "$DPI" --out "$OUT1"
check "gen with defaults exits 0" rc_is 0
check "gen with defaults writes exactly sheet.pdf, sheet.svg, sheet.png" \
    exactly_files "$OUT1" sheet.pdf sheet.svg sheet.png
check "sheet.pdf starts with %PDF" starts_with_bytes "$OUT1/sheet.pdf" "%PDF"
check "sheet.png has the PNG signature" png_signature "$OUT1/sheet.png"
check "sheet.svg contains <svg" file_has "$OUT1/sheet.svg" "<svg"
check "sheet.svg contains chromatag-manifest" file_has "$OUT1/sheet.svg" "chromatag-manifest"

# --- reproducibility -------------------------------------------------------------
OUT2="$TMP/out2"
# Let the wall clock move on by at least a second, so that output depending on the
# time of day (e.g. a creation timestamp) is caught every time, not only sometimes.
sleep 1.1
run "$GEN" --dpi "$DPI" --out "$OUT2" --force
check "gen --force into a second folder exits 0" rc_is 0
check "second folder also holds exactly sheet.pdf, sheet.svg, sheet.png" \
    exactly_files "$OUT2" sheet.pdf sheet.svg sheet.png
for f in sheet.pdf sheet.svg sheet.png; do
    if diff_msg=$(cmp -- "$OUT1/$f" "$OUT2/$f" 2>&1); then pass "two runs give byte-identical $f"
    else fail "two runs give byte-identical $f" "cmp: $diff_msg"; fi
done

# --- refusing to overwrite ---------------------------------------------------------
SNAP="$TMP/snapshot"
mkdir -p -- "$SNAP" && cp -p -- "$OUT1"/sheet.pdf "$OUT1"/sheet.svg "$OUT1"/sheet.png "$SNAP"/ 2>/dev/null
run "$GEN" --dpi "$DPI" --out "$OUT1"
check "gen into an existing sheet without --force exits 4" rc_is 4
check "gen without --force names the existing file on stderr" \
    stderr_has "$(re_escape "$OUT1")/sheet\.(pdf|svg|png)"
check "gen without --force leaves the existing files byte-identical" same_files "$SNAP" "$OUT1"
check "gen without --force adds no file to the folder" exactly_files "$OUT1" sheet.pdf sheet.svg sheet.png

# --- bad arguments -------------------------------------------------------------
# bad_case DESCRIPTION EXPECTED_RC STDERR_REGEX ARGS...
# Runs gen into a fresh folder; checks the exit code, that stderr names the bad thing,
# and that no file was written.
n=0
bad_case() {
    local desc=$1 want=$2 re=$3
    shift 3
    n=$((n + 1))
    local dir="$TMP/bad$n"
    run "$GEN" --dpi "$DPI" --out "$dir" "$@"
    check "gen $desc: exit code $want" rc_is "$want"
    check "gen $desc: stderr names the problem" stderr_has "$re"
    check "gen $desc: writes no file" absent_or_empty "$dir"
}
bad_case "--family nope"      2 "nope"                       --family nope
bad_case "--ids 12,abc"       2 "abc"                        --ids 12,abc
bad_case "--ids 5-3"          2 "5-3"                        --ids 5-3
bad_case "--ids 1:"           2 "'1:'|\"1:\"|1:[^0-9]|1:$"   --ids 1:
bad_case "--ids ''"           2 "[Ee]mpty|[Nn]o (tag )?ids?" --ids ''
bad_case "--ids 587"          2 "587"                        --ids 587
check "gen --ids 587: message mentions the valid range 0-586" stderr_has_fixed "0-586"
bad_case "--size 0cm"         2 "0cm"                        --size 0cm
bad_case "--size -3cm"        2 "-3cm"                       --size -3cm
bad_case "--size 3"           2 "'3'|\"3\"|[Uu]nit"          --size 3
bad_case "--size 3furlongs"   2 "furlongs"                   --size 3furlongs
bad_case "--size abc"         2 "abc"                        --size abc
bad_case "--size 40cm"        2 "40 ?cm|400 ?mm"             --size 40cm
check "gen --size 40cm: message says the tag does not fit" stderr_has "fit|too (large|big)"
bad_case "--size 0.3mm"       2 "two dots"                   --size 0.3mm
bad_case "--paper A7"         2 "A7"                         --paper A7
bad_case "--orientation up"   2 "up"                         --orientation up
bad_case "--profile nope"     2 "nope"                       --profile nope
bad_case "--profile missing"  2 "$TMP/none.icc"              --profile "$TMP/none.icc"
printf 'not a profile at all, but long enough to pass a size test...............\n%.0s' $(seq 4) >"$TMP/text.icc"
bad_case "--profile text.icc" 2 "not an ICC profile"         --profile "$TMP/text.icc"
bad_case "--profile gray"     2 "cannot print ChromaTags"    --profile gray
bad_case "--ink-limit 0%"     2 "0%"                         --profile swop --ink-limit 0%
bad_case "--ink-limit 500%"   2 "500%"                       --profile swop --ink-limit 500%
bad_case "--ink-limit lots"   2 "lots"                       --profile swop --ink-limit lots
bad_case "--name a/b"         2 "a/b"                        --name a/b
bad_case "--ids 12,12"         2 "id 12 is listed twice; pass --allow-copies" --ids 12,12
bad_case "--ids all,all"       2 "id 0 is listed twice \(in 'all' and in 'all'\)" --ids all,all
bad_case "--ids 0-5,3"         2 "id 3 is listed twice \(in '0-5' and in '3'\)" --ids 0-5,3
bad_case "--ids 5:9,1,5:9"     2 "tag 5:9 is listed twice"    --ids 5:9,1,5:9
bad_case "--ids 12,12:12"      2 "id 12 is listed twice"      --ids 12,12:12
bad_case "--ids 12,12 --allow-copies --per-tag" 4 "tag36h11-12" --ids 12,12 --allow-copies --per-tag
bad_case "--manifest onto the PDF" 4 "two outputs"             --force --manifest "$TMP/bad$((n + 1))/./sheet.pdf"
bad_case "--palette --name ../x" 2 "../x"                     --palette --name ../x
bad_case "--dpi nan"          2 "dpi|DPI"                    --dpi nan
bad_case "--size 1e308cm"     2 "1e308cm"                    --size 1e308cm

# Unwritable output folder.
run "$GEN" --dpi "$DPI" --out /proc/chromatag-test
check "gen --out /proc/chromatag-test: exit code 4" rc_is 4
check "gen --out /proc/chromatag-test: stderr names the folder" stderr_has_fixed "/proc/chromatag-test"
check "gen --out /proc/chromatag-test: writes no file" absent_or_empty /proc/chromatag-test

# --- print options -----------------------------------------------------------------
PT="$TMP/pertag"
run "$GEN" --dpi "$DPI" --out "$PT" --ids 12,5:9 --per-tag --profile swop --manifest "$TMP/manifest.json"
check "gen --per-tag exits 0" rc_is 0
check "gen --per-tag writes one file of each format per tag, named by family and ids" \
    exactly_files "$PT" tag36h11-12.pdf tag36h11-12.svg tag36h11-12.png tag36h11-5_9.pdf tag36h11-5_9.svg tag36h11-5_9.png
check "gen --manifest writes JSON naming both tags and the profile" python3 -c '
import json, sys
m = json.load(open(sys.argv[1]))
tags = sorted((t["a"], t["b"]) for p in m["pages"] for t in p["tags"])
sys.exit(0 if tags == [(5, 9), (12, 12)] and m["profile"]["name"] == "swop" else 1)
' "$TMP/manifest.json"

# Copies on request: printed as listed, the manifest listing each, and verified.
CP="$TMP/copies"
run "$GEN" --dpi "$DPI" --out "$CP" --ids 12,5:9,12,9:5 --allow-copies --manifest "$TMP/copies.json"
check "gen --allow-copies exits 0" rc_is 0
check "gen --allow-copies: the manifest lists each tag as printed, in order" python3 -c '
import json, sys
m = json.load(open(sys.argv[1]))
tags = [(t["a"], t["b"]) for p in m["pages"] for t in p["tags"]]
sys.exit(0 if tags == [(12, 12), (5, 9), (12, 12), (9, 5)] else 1)
' "$TMP/copies.json"
run "$VER" "$CP/sheet.png" "$CP/sheet.svg"
check "verify: a sheet with copies passes, every copy found" \
    eval 'rc_is 0 && [ "$(grep -c "^PASS .*4/4 tags pass" "$TMP/stdout")" -eq 2 ]'

run "$GEN" --palette --profile swop --out "$TMP/pal" --json
check "gen --palette --json exits 0" rc_is 0
check "gen --palette --json reports four swatches with CMYK values and the chart" python3 -c '
import json, os, sys
r = json.load(sys.stdin)
ok = len(r["swatches"]) == 4 and all(len(s["device"]) == 4 and "gamut_distance" in s for s in r["swatches"])
sys.exit(0 if ok and min(r["contrast_a"], r["contrast_b"]) > 72.9 and os.path.getsize(r["chart"]) > 1000 else 1)
' <"$TMP/stdout"

# An interrupted run leaves nothing behind, not even temporary files.
INT="$TMP/interrupted"
# Four copies of the family at 1200 dpi: several seconds of work on any
# machine. Each signal is sent once a file is staged in the output folder's
# staging folder (the program handles signals by then; a background job
# starts with SIGINT ignored until it does): what is tested is that staged
# files go. SIGHUP (the terminal gone) and SIGQUIT clean up as SIGINT does
# (and leave no core file: this script's own limit).
staging() { [ -n "$(ls -A "$1"/.chromatag-staging-*/ 2>/dev/null | grep -v chromatag.lock)" ]; }
wait_staging() { for _ in $(seq 600); do staging "$1" && return 0; sleep 0.05; done; return 1; }
ulimit -c 0
for sig in INT HUP QUIT; do
    "$GEN" --ids all,all,all,all --allow-copies --dpi 1200 --format png --out "$INT" -q >/dev/null 2>"$TMP/stderr" &
    pid=$!
    wait_staging "$INT" && staged=yes || staged=no
    kill -"$sig" "$pid" 2>/dev/null
    wait "$pid"
    RC=$?
    LAST_CMD="chromatag-gen --ids all x4 --dpi 1200, SIG$sig"
    check "gen on SIG$sig: was signalled with a file staged" test "$staged" = yes
    check "gen on SIG$sig: exits 128 + SIG$sig" rc_is $((128 + $(kill -l "$sig")))
    check "gen on SIG$sig: says it was interrupted" stderr_has "interrupted"
    check "gen on SIG$sig: leaves no file" absent_or_empty "$INT"
done
# Killed outright, it leaves one staging folder (and no file in place); the
# next run into that folder removes it.
KILLED="$TMP/killed"
"$GEN" --ids all --dpi 1200 --format png --out "$KILLED" -q >/dev/null 2>&1 &
pid=$!
wait_staging "$KILLED" && staged=yes || staged=no
kill -KILL "$pid" 2>/dev/null
wait "$pid"
RC=$?
LAST_CMD="chromatag-gen --ids all --dpi 1200, killed while staging"
check "gen killed: was killed with a file staged" test "$staged" = yes
check "gen killed: exits 137" rc_is 137
check "gen killed: leaves one hidden staging folder, nothing else" eval '[ "$(ls -A "$KILLED" | grep -c "^\.chromatag-staging-......$")" -eq 1 ] && [ "$(ls -A "$KILLED" | wc -l)" -eq 1 ]'
run "$GEN" --ids 12 --format svg --out "$KILLED" -q
check "gen after a killed run exits 0" rc_is 0
check "gen after a killed run removes its staging folder" exactly_files "$KILLED" sheet.svg

# --- chromatag-detect on the generated sheet ---------------------------------------
SHEET="$OUT1/sheet.png"
run "$DET" "$SHEET"
check "detect sheet.png exits 0" rc_is 0
check "detect sheet.png finds 12:12" stdout_has "(^|[[:space:]])12:12([[:space:]]|$)"
check "detect sheet.png finds 40:40" stdout_has "(^|[[:space:]])40:40([[:space:]]|$)"

run "$DET" --json "$SHEET"
check "detect --json exits 0" rc_is 0
check "detect --json prints valid JSON" \
    python3 -c 'import json,sys; json.load(sys.stdin)' <"$TMP/stdout" 2>/dev/null
check "detect --json holds 2 detections, a.id/b.id 12/12 and 40/40" python3 -c '
import json, sys
report = json.load(sys.stdin)
if isinstance(report, dict):
    report = [report]
dets = [d for image in report for d in image["detections"]]
pairs = sorted((d["a"]["id"], (d.get("b") or {}).get("id")) for d in dets)
sys.exit(0 if pairs == [(12, 12), (40, 40)] else 1)
' <"$TMP/stdout" 2>/dev/null

# The paper's channel and libapriltag's search and corners, on request: same tags.
run "$DET" --channel lab_a --whole-frame --libapriltag-corners --min-diff 5 "$SHEET"
check "detect --channel lab_a --whole-frame --libapriltag-corners exits 0" rc_is 0
check "detect --channel lab_a finds 12:12 and 40:40" \
    sh -c 'grep -Eq "(^|[[:space:]])12:12([[:space:]]|$)" "$1" && grep -Eq "(^|[[:space:]])40:40([[:space:]]|$)" "$1"' _ "$TMP/stdout"
run "$DET" --channel b_star "$SHEET"
check "detect --channel b_star exits 2" rc_is 2
check "detect --channel b_star names the option" stderr_has "--channel"
run "$DET" --min-diff 300 "$SHEET"
check "detect --min-diff 300 exits 2" rc_is 2

run "$DET" --far --pairs-only --region-diff 40 "$SHEET"
check "detect --far --pairs-only --region-diff 40 exits 0" rc_is 0
check "detect --far finds 12:12 and 40:40" \
    sh -c 'grep -Eq "(^|[[:space:]])12:12([[:space:]]|$)" "$1" && grep -Eq "(^|[[:space:]])40:40([[:space:]]|$)" "$1"' _ "$TMP/stdout"
run "$DET" --channel opponent+lightness --json "$SHEET"
check "detect --channel opponent+lightness reports 12:12 and 40:40 once each" python3 -c '
import json, sys
dets = json.load(sys.stdin)[0]["detections"]
pairs = sorted((d["a"]["id"], (d.get("b") or {}).get("id")) for d in dets)
sys.exit(0 if pairs == [(12, 12), (40, 40)] else 1)
' <"$TMP/stdout" 2>/dev/null
run "$DET" --no-retry-undecoded --json "$SHEET"
check "detect --no-retry-undecoded reports 12:12 and 40:40 once each" python3 -c '
import json, sys
dets = json.load(sys.stdin)[0]["detections"]
pairs = sorted((d["a"]["id"], (d.get("b") or {}).get("id")) for d in dets)
sys.exit(0 if pairs == [(12, 12), (40, 40)] else 1)
' <"$TMP/stdout" 2>/dev/null
run "$DET" --no-search-code-b --json "$SHEET"
check "detect --no-search-code-b reports 12:12 and 40:40 once each, none of them by code B's search" python3 -c '
import json, sys
report = json.load(sys.stdin)[0]
pairs = sorted((d["a"]["id"], (d.get("b") or {}).get("id")) for d in report["detections"])
sys.exit(0 if pairs == [(12, 12), (40, 40)] and report["stats"]["found_by_code_b"] == 0 else 1)
' <"$TMP/stdout" 2>/dev/null
run "$DET" --json "$SHEET"
check "detect --json reports each pass run, the primary first, its tags counted" python3 -c '
import json, sys
report = json.load(sys.stdin)[0]
stats, dets = report["stats"], report["detections"]
passes = stats["passes"]
ok = passes and passes[0]["pass"] == "primary" and passes[0]["regions"] == stats["regions"] > 0
ok = ok and sum(p["found"] for p in passes) == len(dets) == 2
ok = ok and all(set(p) == {"pass", "channel", "regions", "searched", "averaged", "undecoded", "found"} for p in passes)
ok = ok and {"regions", "searched", "averaged", "retried"} <= set(stats)
sys.exit(0 if ok else 1)
' <"$TMP/stdout" 2>/dev/null
run "$DET" --help
for flag in --no-retry-lightness --no-retry-full-resolution --no-retry-grown --no-search-code-b --no-code-b-full-resolution \
            --no-retry-undecoded --quad-sigma --decode-sharpening --upsample --no-refine-edges --no-average-noisy --pairs-only; do
  check "detect --help lists $flag" stdout_has "[[:space:]]$flag([[:space:]]|$)"
done
check "detect --help says a switch on by default is on" stdout_has "--no-retry-lightness .*on by default"
run "$DET" --retry-lightness --no-retry-lightness "$SHEET"
check "detect --retry-lightness --no-retry-lightness exits 2" rc_is 2
check "detect --retry-lightness --no-retry-lightness says not both" stderr_has "give --retry-lightness or --no-retry-lightness, not both"
run "$DET" --whole-frame --search-regions "$SHEET"
check "detect --whole-frame --search-regions exits 2" rc_is 2
run "$DET" --decimate nan "$SHEET"
check "detect --decimate nan names the flag and the value" stderr_has "--decimate must be a number from 1 to 8 \(got nan\)"
run "$DET" --far --decimate 2 "$SHEET"
check "detect --far --decimate 2 exits 2" rc_is 2
check "detect --far --decimate 2 says why" stderr_has "--far"
run "$DET" --region-diff 256 "$SHEET"
check "detect --region-diff 256 exits 2" rc_is 2
check "detect --region-diff 256 names the option" stderr_has "--region-diff"

# --- chromatag-detect on bad inputs -----------------------------------------------
MISSING="$TMP/no-such-image.png"
run "$DET" "$MISSING"
check "detect on a missing file exits 3" rc_is 3
check "detect on a missing file names it on stderr" stderr_has_fixed "$MISSING"

NOTIMG="$TMP/x.png"
printf 'this is not an image\n' >"$NOTIMG"
run "$DET" "$NOTIMG"
check "detect on a text file named x.png exits 3" rc_is 3
check "detect on a text file named x.png names it on stderr" stderr_has_fixed "$NOTIMG"

run "$DET" "$SHEET" "$NOTIMG"
check "detect on a good and a bad file exits 3" rc_is 3
check "detect on a good and a bad file still reports 12:12 and 40:40" \
    eval 'stdout_has "(^|[[:space:]])12:12([[:space:]]|$)" && stdout_has "(^|[[:space:]])40:40([[:space:]]|$)"'
check "detect on a good and a bad file names the bad one on stderr" stderr_has_fixed "$NOTIMG"

EMPTYIMG="$TMP/empty.png"
: >"$EMPTYIMG"
TRUNCIMG="$TMP/truncated.png"
head -c 3000 "$SHEET" >"$TRUNCIMG"
run "$DET" "$EMPTYIMG" "$TRUNCIMG" "$SHEET"
check "detect on an empty and a truncated PNG exits 3" rc_is 3
check "detect on an empty PNG says it is empty" stderr_has_fixed "$EMPTYIMG: empty file"
check "detect on a truncated PNG names it" stderr_has_fixed "$TRUNCIMG"
check "detect after an empty and a truncated PNG still reports the good one" \
    eval 'stdout_has "(^|[[:space:]])12:12([[:space:]]|$)" && stdout_has "(^|[[:space:]])40:40([[:space:]]|$)"'

run "$DET" --size 3cm --fx 2000 --fy 2000 --cx 1240 --cy 1754 --json "$SHEET"
check "detect --size with intrinsics reports a pose for each tag" python3 -c '
import json, sys
d = json.load(sys.stdin)[0]["detections"]
sys.exit(0 if len(d) == 2 and all(len(x["pose"]["t_m"]) == 3 and x["pose"]["t_m"][2] > 0 for x in d) else 1)
' <"$TMP/stdout"
cp "$TMP/stdout" "$TMP/pose.json"
# Sizes by id: tag 12 listed at twice its size is seen twice as far; 40 keeps --size's.
printf 'standalone_tags:\n  [\n    {id: 12, size: 0.06}\n  ]\n' >"$TMP/tags.yaml"
run "$DET" --size 3cm --tag-sizes "$TMP/tags.yaml" --fx 2000 --fy 2000 --cx 1240 --cy 1754 --json "$SHEET"
check "detect --tag-sizes poses each listed tag at its own size" python3 -c '
import json, sys
before, d = json.load(open(sys.argv[1]))[0]["detections"], json.load(sys.stdin)[0]["detections"]
z = lambda ds, i: [x["pose"]["t_m"][2] for x in ds if x["a"]["id"] == i][0]
both = all(x["pose"]["alternative"] is None or x["pose"]["alternative"]["error"] >= x["pose"]["error"] for x in d)
sys.exit(0 if abs(z(d, 12) / z(before, 12) - 2) < 1e-6 and abs(z(d, 40) - z(before, 40)) < 1e-12 and both else 1)
' "$TMP/pose.json" <"$TMP/stdout"
run "$DET" --size 3cm "$SHEET"
check "detect --size without intrinsics exits 2" rc_is 2
check "detect --size without intrinsics says what is missing" stderr_has "fx"
run "$DET" --size 3cm --fx 1000 --fy -5 --cx 1 --cy 1 "$SHEET"
check "detect with a negative focal length exits 2" rc_is 2
# Values libapriltag's pose code aborts on: refused, never a crash.
for bad in "--cx inf" "--fx 1e-300" "--cx 1e300" "--fx inf"; do
    # shellcheck disable=SC2086
    run "$DET" --size 3cm --fx 900 --fy 900 --cx 640 --cy 360 $bad "$SHEET"
    check "detect with intrinsics $bad exits 2" rc_is 2
done
run "$DET" --decimate nan "$SHEET"
check "detect --decimate nan exits 2" rc_is 2
run "$DET" --size 1e-300mm --fx 900 --fy 900 --cx 640 --cy 360 "$SHEET"
check "detect with a tag size of 1e-300 mm exits 2" rc_is 2
check "detect with a tag size of 1e-300 mm says the range" stderr_has_fixed "0.1 mm to 100 m"
run "$DET" "$TMP"
check "detect on a folder without images exits 3" rc_is 3
mkdir -p "$TMP/frames" && cp "$SHEET" "$TMP/frames/f1.png" && cp "$SHEET" "$TMP/frames/f2.png"
run "$DET" "$TMP/frames"
check "detect on a folder reports every frame and the frame rate" \
    eval '[ "$(grep -c "40:40" "$TMP/stdout")" -eq 2 ] && stdout_has "2 frames, [0-9.]+ frames/s \(detection time only; tracked, the whole frame every 8\)"'
# A sequence is tracked by default: the first frame searched whole, the
# next confirmed, with what --no-track finds searching each frame whole.
for f in 3 4; do cp "$SHEET" "$TMP/frames/f$f.png"; done
run "$DET" --json --whole-every 3 "$TMP/frames"
cp "$TMP/stdout" "$TMP/tracked.json"
run "$DET" --json --no-track "$TMP/frames"
check "detect --no-track on a folder exits 0" rc_is 0
check "detect tracks a sequence (whole every 3rd frame) and finds what --no-track finds" python3 -c '
import json, sys
t, w = (json.load(open(p))[0]["frames"] for p in sys.argv[1:])
def ids(f): return [(d["a"]["id"], d["b"]["id"]) for d in f["detections"]]
def near(f, g): return all(abs(u - v) <= 0.02 for d, e in zip(f["detections"], g["detections"]) for c, k in zip(d["corners"], e["corners"]) for u, v in zip(c, k))
ok = [f["search"] for f in t] == ["whole", "tracked", "tracked", "whole"] and all("search" not in f for f in w)
sys.exit(0 if ok and [ids(f) for f in t] == [ids(f) for f in w] and len(ids(t[1])) > 0 and all(near(f, g) for f, g in zip(t, w)) else 1)
' "$TMP/tracked.json" "$TMP/stdout"
run "$DET" --no-track --whole-every 3 "$TMP/frames"
check "detect --no-track --whole-every exits 2" rc_is 2
check "detect --no-track --whole-every says they exclude each other" stderr_has_fixed "--no-track excludes --whole-every"
run "$DET" --whole-every 0 "$TMP/frames"
check "detect --whole-every 0 exits 2" rc_is 2
check "detect --whole-every 0 names the range" stderr_has_fixed "--whole-every: Value 0 not in range 1 to 1000"

run "$DET" --mode april "$SHEET"
check "detect --mode april on the ChromaTag sheet exits 0" rc_is 0

# --- chromatag-verify ------------------------------------------------------------
run "$VER" --version
check "verify --version exits 0" rc_is 0
# A manifest naming a family too long for a file name: unreadable (3), not a crash.
LONGFAM=$(printf 'x%.0s' $(seq 300))
sed "s/\"family\":\"tag36h11\"/\"family\":\"$LONGFAM\"/" "$OUT1/sheet.svg" > "$TMP/longfamily.svg"
run "$GEN" -q --out ''
check "gen --out '' exits 2" rc_is 2
check "gen --out '' says the folder is empty" stderr_has_fixed "no output folder given"
run "$GEN" -q --out "$TMP/longname" --name "$(printf 'n%.0s' $(seq 300))"
check "gen with a 300-character --name exits 2" rc_is 2
check "gen with a 300-character --name writes nothing" test ! -e "$TMP/longname"
run "$VER" --seed -1 "$OUT1/sheet.png"
check "verify --seed -1 exits 2" rc_is 2
run "$VER" --simulate '' "$OUT1/sheet.png"
check "verify --simulate '' exits 2" rc_is 2
run "$VER" "$TMP/longfamily.svg"
check "verify of a manifest with a 300-character family exits 3" rc_is 3
check "verify of a manifest with a 300-character family says it is unknown" stderr_has_fixed "unknown family"
run "$VER" --help
check "verify --help has examples" stdout_has "Examples"
run "$VER" "$OUT1/sheet.pdf" "$OUT1/sheet.svg" "$OUT1/sheet.png"
check "verify on the default sheet exits 0" rc_is 0
check "verify reports every file as PASS" eval '[ "$(grep -c "^PASS" "$TMP/stdout")" -eq 3 ]'
run "$VER" --json --simulate clean "$OUT1/sheet.pdf"
check "verify --json --simulate clean exits 0" rc_is 0
check "verify --json lists both tags, found, with the simulation" python3 -c '
import json, sys
r = json.load(sys.stdin)[0]
ok = r["ok"] and sorted((t["a"], t["b"]) for t in r["tags"]) == [(12, 12), (40, 40)]
sys.exit(0 if ok and all(s["decoded"] for t in r["tags"] for s in t["simulations"]) else 1)
' <"$TMP/stdout"
# Broken inputs (the mutation suite in test_verify.cpp covers broken sheets).
head -c 3000 "$OUT1/sheet.pdf" >"$TMP/truncated.pdf"
run "$VER" "$TMP/truncated.pdf" "$OUT1/sheet.svg"
check "verify: an unreadable input exits 3" rc_is 3
check "verify: names the truncated file" stderr_has_fixed "$TMP/truncated.pdf"
check "verify: still verifies and reports the other file" stdout_has "^PASS .*sheet.svg"
# A manifest with bytes that are not UTF-8: unreadable, and --json still valid JSON.
python3 - "$OUT1/sheet.svg" "$TMP/bad-utf8.svg" <<'PY'
import sys
b = open(sys.argv[1], 'rb').read()
open(sys.argv[2], 'wb').write(b.replace(b'"family":"tag36h11"', b'"family":"tag\xff36h11"', 1))
PY
run "$VER" --json "$TMP/bad-utf8.svg"
check "verify --json: a manifest that is not UTF-8 exits 3" rc_is 3
check "verify --json: a manifest that is not UTF-8 still gives valid JSON, unreadable" python3 -c '
import json, sys
r = json.load(sys.stdin)
sys.exit(0 if len(r) == 1 and r[0]["readable"] is False and "UTF-8" in r[0]["error"] else 1)
' <"$TMP/stdout" 2>/dev/null
# A profile whose path is not UTF-8: the manifest replaces the bad byte.
ICC_SRC=$(ls /usr/share/color/icc/ghostscript/esrgb.icc 2>/dev/null || true)
if [ -n "$ICC_SRC" ]; then
    BADICC="$TMP/$(printf 'p\377').icc"
    cp "$ICC_SRC" "$BADICC"
    run "$GEN" --ids 12 --size 3cm --format svg --profile "$BADICC" --out "$TMP/badicc" -q
    check "gen --profile at a path that is not UTF-8 exits 0" rc_is 0
    run "$VER" "$TMP/badicc/sheet.svg"
    check "verify: that sheet passes" stdout_has "^PASS "
    # An output onto the run's own profile is refused, --force or not, however the path is spelt.
    ICC_COPY="$TMP/my.icc"
    cp "$ICC_SRC" "$ICC_COPY"
    ln -s "$ICC_COPY" "$TMP/my-link.icc"
    for onto in "$ICC_COPY" "$TMP/./my.icc" "$TMP/my-link.icc"; do
        run "$GEN" --ids 12 --format svg --profile "$ICC_COPY" --out "$TMP/onto-icc" --manifest "$onto" --force -q
        check "gen --manifest onto its own --profile ($onto) exits 4" rc_is 4
        check "gen --manifest onto its own --profile says so" stderr_has_fixed "$onto is one of the run's inputs ($ICC_COPY): it is never written over"
    done
    check "gen --manifest onto its own --profile leaves the profile as it was" cmp -s "$ICC_SRC" "$ICC_COPY"
    check "gen --manifest onto its own --profile writes no sheet" absent_or_empty "$TMP/onto-icc"
else
    fail "no ghostscript esrgb.icc (package libgs-common) for the non-UTF-8 profile path check"
fi
run "$VER" "$NOTIMG"
check "verify: a file without a manifest exits 3" rc_is 3
check "verify: says it has no manifest" stderr_has "not a PNG|no ChromaTag manifest"
run "$VER" --simulate nosuch "$OUT1/sheet.svg"
check "verify: an unknown preset exits 3 (could not be used)" rc_is 3
check "verify: names the preset" stderr_has "nosuch"
run "$VER" --dpi 5000 "$OUT1/sheet.svg"
check "verify: a DPI out of range exits 3 (could not be used)" rc_is 3
check "verify: names the DPI" stderr_has "5000"
run "$VER" --mode april 2>/dev/null
check "verify: an unknown option exits 2" rc_is 2
# A whole run, checked as a set against its own manifest.
SET="$TMP/set"
run "$GEN" --ids 0-59 --size 3cm --dpi "$DPI" --out "$SET" --manifest "$TMP/set.json" -q
check "gen --manifest for a run of three pages exits 0" rc_is 0
run "$VER" --set "$TMP/set.json" "$SET"/*
check "verify --set on the whole run exits 0" rc_is 0
check "verify --set says SET PASS" stdout_has "^SET PASS .*3 pages, 60 tags, in pdf, svg, png"
rm "$SET/sheet-p2.svg"
run "$VER" --set "$TMP/set.json" "$SET"/*
check "verify --set with a page deleted exits 1" rc_is 1
check "verify --set names the missing page" stdout_has "page 2 of 3 is missing in svg \\(tags 20-39\\)"
run "$VER" --json --set "$TMP/set.json" "$SET"/* "$SET/sheet-p1.png"
check "verify --set --json: a page given twice fails the set, in JSON" python3 -c '
import json, sys
r = json.load(sys.stdin)
p = r["set"]["problems"]
sys.exit(0 if not r["set"]["ok"] and "page 1 of 3 is in 2 png files" in p and len(r["files"]) == 7 else 1)
' <"$TMP/stdout"
run "$VER" --set "$SET/sheet-p1.png" "$SET/sheet-p1.png"
check "verify --set with a file that is not a run's manifest exits 3" rc_is 3
check "verify --set names it" stderr_has_fixed "--set: $SET/sheet-p1.png"
# A manifest field that lies is named (exit 3), not read as 0.
sed 's/"a":12,/"a":0.9,/' "$OUT1/sheet.svg" > "$TMP/fraction.svg"
run "$VER" "$TMP/fraction.svg"
check "verify of a manifest id 0.9 exits 3" rc_is 3
check "verify of a manifest id 0.9 names the field" stderr_has_fixed "manifest field pages[0].tags[0].a is 0.9, not a whole number"
# A terminated verifier takes its Ghostscripts with it.
BIG="$TMP/big"
"$GEN" --ids all,all --allow-copies --format pdf --out "$BIG" -q
mkdir -p "$TMP/vtmp"
TMPDIR="$TMP/vtmp" "$VER" --dpi 600 "$BIG/sheet.pdf" >/dev/null 2>&1 &
vpid=$!
# Signalled once a Ghostscript of its own runs (its temporary folder names it), not after a guess of how long that takes.
gs_seen=no
for _ in $(seq 600); do pgrep -f "$TMP/vtmp/" >/dev/null && { gs_seen=yes; break; }; sleep 0.05; done
kill -TERM "$vpid" 2>/dev/null
wait "$vpid"
RC=$?
LAST_CMD="chromatag-verify --dpi 600 on 1174 tags, terminated"
check "verify terminated: was signalled while its Ghostscript ran" test "$gs_seen" = yes
check "verify terminated: exits 143" rc_is 143
for _ in $(seq 200); do pgrep -f "$TMP/vtmp/" >/dev/null || break; sleep 0.05; done
# Its own temporary folder names its Ghostscripts (others may be running).
check "verify terminated: leaves no Ghostscript running" eval '! pgrep -f "$TMP/vtmp/" >/dev/null'
check "verify terminated: leaves no temporary folder" absent_or_empty "$TMP/vtmp"
# Killed outright (no cleanup possible): its Ghostscripts die with it, and
# the next run removes the folder it left.
mkdir -p "$TMP/vkill"
TMPDIR="$TMP/vkill" "$VER" --dpi 600 "$BIG/sheet.pdf" >/dev/null 2>&1 &
vpid=$!
gs_seen=no
for _ in $(seq 600); do pgrep -f "$TMP/vkill/" >/dev/null && { gs_seen=yes; break; }; sleep 0.05; done
kill -KILL "$vpid" 2>/dev/null
wait "$vpid" 2>/dev/null
RC=$?
LAST_CMD="chromatag-verify --dpi 600 on 1174 tags, killed"
check "verify killed: was killed while its Ghostscript ran" test "$gs_seen" = yes
check "verify killed: exits 137" rc_is 137
# The kernel ends them at once; a loaded machine may take a moment to show it.
for _ in $(seq 200); do pgrep -f "$TMP/vkill/" >/dev/null || break; sleep 0.05; done
survivors=$(pgrep -f "$TMP/vkill/" | tr '\n' ' ')
check "verify killed: leaves no Ghostscript running" test -z "$survivors"
for p in $survivors; do kill -KILL "$p" 2>/dev/null; done
check "verify killed: its temporary folder is left" eval '[ "$(ls -A "$TMP/vkill" | wc -l)" -eq 1 ]'
run env TMPDIR="$TMP/vkill" "$VER" "$OUT1/sheet.pdf"
check "verify after a killed run exits 0" rc_is 0
check "verify after a killed run removes the folder it left" absent_or_empty "$TMP/vkill"

# Verify an AprilTag sheet the same way.
APR="$TMP/april"
run "$GEN" --dpi "$DPI" --out "$APR" --mode april
check "gen --mode april exits 0" rc_is 0
run "$VER" "$APR/sheet.pdf" "$APR/sheet.svg" "$APR/sheet.png"
check "verify on the AprilTag sheet exits 0" rc_is 0
bad_case "--mode april --ids 1:2" 2 "1:2"                    --mode april --ids 1:2

# --- boards ----------------------------------------------------------------------
BD="$TMP/board"
run "$GEN" --board 3x2 --size 25mm --spacing 0.3 --first-id 7 --dpi "$DPI" --out "$BD"
check "gen --board exits 0" rc_is 0
check "gen --board writes the board's files and its description" \
    exactly_files "$BD" board.pdf board.svg board.png board.json board.yml
check "gen --board: the description holds 3x2 tags 7-12 row by row, corners at the pitch, in metres" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["format"] == "chromatag-board" and d["family"] == "tag36h11", d
assert (d["cols"], d["rows"], d["tag_size"], d["spacing"]) == (3, 2, 0.025, 0.3), d
assert [(t["a"], t["b"], t["col"], t["row"]) for t in d["tags"]] == [(7 + i, 7 + i, i % 3, i // 3) for i in range(6)]
p = 0.025 * 1.3
for t in d["tags"]:
    x, y = t["col"] * p, t["row"] * p
    want = [[x, y + 0.025, 0], [x + 0.025, y + 0.025, 0], [x + 0.025, y, 0], [x, y, 0]]
    assert all(abs(a - b) < 1e-9 for c, w in zip(t["corners"], want) for a, b in zip(c, w)), t
' "$BD/board.json"
check "gen --board: the manifest of each file states the board" python3 -c '
import html, json, re, sys
svg = open(sys.argv[1]).read()
m = json.loads(html.unescape(re.search(r"<metadata id=\"chromatag-manifest\">(.*?)</metadata>", svg, re.S).group(1)))
b = m["board"]
assert (b["cols"], b["rows"], b["spacing"]) == (3, 2, 0.3), b
t = m["pages"][0]["tags"]
assert len(t) == 6 and abs(t[1]["centre_mm"][0] - t[0]["centre_mm"][0] - 32.5) < 1e-9, t
assert abs(t[0]["centre_mm"][0] - 12.5 - b["origin_mm"][0]) < 1e-9, (t[0], b)
' "$BD/board.svg"
run "$VER" "$BD"/board.*
check "verify on the board's files and both descriptions exits 0" rc_is 0
check "verify reports both descriptions as matching the three files" \
    eval '[ "$(grep -c "^BOARD PASS .*match board.pdf, board.png, board.svg" "$TMP/stdout")" -eq 2 ]'
BD2="$TMP/board2"
run "$GEN" --board 3x2 --size 25mm --spacing 0.3 --first-id 7 --dpi "$DPI" --out "$BD2"
check "gen --board twice: the same bytes" eval 'for f in board.pdf board.svg board.png board.json board.yml; do cmp -s "$BD/$f" "$BD2/$f" || exit 1; done'
sed 's/\[0.0325,0.025,0.0\]/[0.0326,0.025,0.0]/' "$BD/board.json" >"$TMP/moved.json"
python3 - "$BD/board.json" "$TMP/shifted.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for t in d["tags"]:
    if t["a"] == 8:
        for c in t["corners"]: c[0] += 0.0005  # half a millimetre to the right
json.dump(d, open(sys.argv[2], "w"))
PY
run "$VER" --board "$TMP/shifted.json" "$BD/board.pdf"
check "verify with a description whose tag 8 moved 0.5 mm: exit 1" rc_is 1
check "verify names the moved tag and its corner error" stdout_has "tag 8 has a corner 0\.500 mm from the description's"
run "$VER" --board "$BD/board.json" "$OUT1/sheet.pdf"
check "verify a description against a sheet: exit 1, no board file carries its tags" rc_is 1
check "verify a description against a sheet names what is missing" stdout_has "no board file among the inputs carries its tag36h11 tags 7-12"
run "$VER" --json --board "$BD/board.yml" "$BD/board.png"
check "verify --json with a board: boards and files reported" python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert [b["ok"] for b in j["boards"]] == [True] and j["boards"][0]["tags"] == 6, j["boards"]
assert [f["ok"] for f in j["files"]] == [True]
' "$TMP/stdout"
run "$GEN" --board 3x2 --size 25mm --mode april --dpi "$DPI" --out "$TMP/board-april"
check "gen --board --mode april: an AprilTag board exits 0" rc_is 0
run "$VER" "$TMP/board-april"/board.*
check "verify on the AprilTag board and its descriptions exits 0" rc_is 0

# --- boards: chromatag-calibrate, chromatag-detect --board -------------------------
# Fourteen views of a 4x6 board by a camera of fx 820, fy 824, cx 486.5, cy 355.25.
SCENE=$TMP/scene
run "$VIEWS_TOOL" "$SCENE"
check "the board views are written" test -f "$SCENE/views/view-13.png"
run "$CAL" --board "$SCENE/board.json" "$SCENE/views" -o "$SCENE/camera.yml"
check "calibrate exits 0" rc_is 0
check "calibrate prints the RMS error and the intrinsics, fx and fy within 0.2%" \
    eval 'stdout_has "calibrated on 14 of 14 frames \(960x720\): RMS reprojection error 0\.[0-2][0-9]* px" && stdout_has "fx [0-9.]+  fy [0-9.]+" && stdout_near fx 820 0.002 && stdout_near fy 824 0.002'
check "calibrate says it wrote the camera file" stdout_has "wrote .*camera.yml"
check "the camera file is OpenCV's calibration YAML" \
    eval 'starts_with_bytes "$SCENE/camera.yml" "%YAML:1.0" && file_has "$SCENE/camera.yml" "camera_matrix: !!opencv-matrix" && file_has "$SCENE/camera.yml" "nr_of_frames: 14" && ! file_has "$SCENE/camera.yml" calibration_time'
run "$CAL" --board "$SCENE/board.yml" "$SCENE/views" -o "$SCENE/camera-2.yml"
check "calibrate from the YAML board gives the same bytes" cmp -s "$SCENE/camera.yml" "$SCENE/camera-2.yml"
cp "$SCENE/camera.yml" "$SCENE/camera.before"
run "$CAL" --board "$SCENE/board.json" "$SCENE/views" -o "$SCENE/camera.yml"
check "calibrate onto an existing file exits 4" rc_is 4
check "calibrate onto an existing file names --force" stderr_has_fixed "(use --force to replace it)"
check "calibrate onto an existing file leaves it" cmp -s "$SCENE/camera.yml" "$SCENE/camera.before"
run "$CAL" --board "$SCENE/board.json" "$SCENE/views" -o "$SCENE/camera.yml" --force --timestamp --fix-k3 --zero-tangent
check "calibrate --force --timestamp --fix-k3 --zero-tangent exits 0" rc_is 0
check "calibrate --timestamp writes calibration_time" file_has "$SCENE/camera.yml" "calibration_time:"
check "calibrate --fix-k3 --zero-tangent writes its flags" file_has "$SCENE/camera.yml" "flags: $((128 + 8))"
cp "$SCENE/camera.before" "$SCENE/camera.yml"
run "$CAL" --board "$SCENE/board.json" --json --min-tags 24 --min-frames 3 "$SCENE/views"
check "calibrate --json exits 0" rc_is 0
check "calibrate --json reports the camera, every frame, and no file" python3 -c '
import json, sys
r = json.load(sys.stdin)
ok = abs(r["fx"] / 820 - 1) < 0.005 and abs(r["fy"] / 824 - 1) < 0.005 and abs(r["cx"] / 486.5 - 1) < 0.005
ok = ok and abs(r["cy"] / 355.25 - 1) < 0.005 and r["rms_px"] <= 0.3 and len(r["distortion"]) == 5
ok = ok and len(r["frames"]) == 14 and r["frames_used"] + r["frames_skipped"] == 14 and r["output"] is None
ok = ok and all(f["used"] == (f["tags"] >= 24) for f in r["frames"]) and r["image_width"] == 960
sys.exit(0 if ok else 1)
' <"$TMP/stdout"
check "calibrate without -o writes nothing" exactly_files "$SCENE" board.json board.yml board-tag25h9.json views views.avi camera.yml camera-2.yml camera.before
run "$CAL" --board "$SCENE/board.json" "$SCENE/views.avi"
check "calibrate from a Motion JPEG video of the views exits 0" rc_is 0
check "calibrate from the video uses its 14 frames and recovers fx within 0.5%" \
    eval 'stdout_has "calibrated on 14 of 14 frames \(960x720\)" && stdout_near fx 820 0.005'

run "$DET" --board "$SCENE/board.json" --camera "$SCENE/camera.yml" "$SCENE/views/view-05.png"
check "detect --board --camera exits 0" rc_is 0
check "detect --board --camera reports the board's tags and pose" \
    eval 'stdout_has "board 4x6: 24 of its 24 tags" && stdout_has "board pose t \(.*\) m, 0\.4[0-9]+ m away, .*RMS reprojection error 0\.[0-9]+ px over 24 tags"'
run "$DET" --board "$SCENE/board.json" --camera "$SCENE/camera.yml" --json "$SCENE/views/view-05.png"
check "detect --board --json has the board's pose" python3 -c '
import json, sys
b = json.load(sys.stdin)[0]["board"]
p = b["pose"]
ok = len(b["tags"]) == 24 and b["board_tags"] == 24 and b["not_on_board"] == 0 and p["tags"] == 24
ok = ok and abs(p["distance_m"] - 0.45) < 0.01 and p["rms_px"] < 0.3 and len(p["R"]) == 3 and len(p["rvec"]) == 3
sys.exit(0 if ok else 1)
' <"$TMP/stdout"
run "$DET" --board "$SCENE/board.json" "$SCENE/views/view-00.png"
check "detect --board without a camera exits 0" rc_is 0
check "detect --board without a camera says the pose needs intrinsics" stdout_has "board pose needs the camera's intrinsics"
run "$DET" --board "$SCENE/board.json" --json "$SCENE/views/view-00.png"
check "detect --board --json without a camera: pose null, and why" python3 -c '
import json, sys
b = json.load(sys.stdin)[0]["board"]
sys.exit(0 if b["pose"] is None and "intrinsics" in b["no_pose"] and len(b["tags"]) == 24 else 1)
' <"$TMP/stdout"
run "$DET" --board "$SCENE/board.json" --fx 820 --fy 824 --cx 486.5 --cy 355.25 "$SCENE/views/view-00.png"
check "detect --board --fx --fy --cx --cy reports a pose" stdout_has "board pose t .* 0\.4[0-9]+ m away"
run "$DET" --board "$SCENE/board.json" "$SHEET"
check "detect --board on the sheet finds tag 12 of the board and counts tag 40 as not on it" stdout_has "board 4x6: 1 of its 24 tags; other detections: 1 not on the board"
run "$DET" --board "$SCENE/board.json" --camera "$SCENE/camera.yml" --fx 820 --fy 824 --cx 486.5 --cy 355.25 "$SHEET"
check "detect --camera with --fx exits 2" rc_is 2
run "$DET" --board "$SCENE/board-tag25h9.json" "$SHEET"
check "detect --board of another family exits 2" rc_is 2
check "detect --board of another family says so" stderr_has_fixed "the board is of family tag25h9, not tag36h11"
check "detect --board of another family prints nothing" test ! -s "$TMP/stdout"

# --- summary ---------------------------------------------------------------------
echo "$PASSED passed, $FAILED failed"
[ "$FAILED" -eq 0 ]
