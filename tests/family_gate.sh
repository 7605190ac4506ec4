#!/usr/bin/env bash
# The CI gate: every id of tag36h11 in all three formats, for the srgb and
# the swop profile (srgb also through the default simulation), and every id
# of every other family libapriltag ships: the small ones in all three
# formats, the large ones in SVG at 1 cm (a page's render is most of the
# time, so small tags keep 160 000 of them to a few minutes). Each run is verified as a
# set against its own manifest (chromatag-verify --set): a missing or
# doubled page fails it. The counts printed are counted from the verifier's
# report, and must be the family's size in every format.
#
#   bash tests/family_gate.sh <chromatag-gen> <chromatag-verify> [RUN...]
#   bash tests/family_gate.sh --covers RUN...
#
# Without RUNs every run, one after another; with RUNs (names below) those.
# CTest runs each run as a test of its own, family_gate.RUN, so that -j
# runs them side by side and beside the other tests; family_gate.covers
# checks with --covers, which exits 0 only if the RUNs given are every run,
# each once, that those tests leave none out.
set -euo pipefail

# Every run by name (run_named says what each generates and verifies).
runs=(tag36h11-srgb tag36h11-swop tag16h5 tag25h9 tagCircle21h7
      tag36h10 tagStandard41h12 tagCustom48h12 tagStandard52h13 tagCircle49h12)

if [ "${1:-}" = --covers ]; then
  shift
  want=$(printf '%s\n' "${runs[@]}" | LC_ALL=C sort)
  given=$(printf '%s\n' "$@" | LC_ALL=C sort)
  if [ "$given" = "$want" ]; then echo "every run, each once: ${runs[*]}"; exit 0; fi
  echo "not every run, each once:"
  diff <(echo "$want") <(echo "$given") | sed -n 's/^< /    missing: /p; s/^> /    unknown or twice: /p'
  exit 1
fi
if [ $# -lt 2 ]; then
  echo "usage: bash $0 <chromatag-gen> <chromatag-verify> [RUN...] | --covers RUN..." >&2
  exit 2
fi
gen=$1 verify=$2
shift 2
[ $# -gt 0 ] || set -- "${runs[@]}"
for name in "$@"; do
  case " ${runs[*]} " in *" $name "*) ;; *) echo "family_gate.sh: no run named '$name' (runs: ${runs[*]})" >&2; exit 2 ;; esac
done
root=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-gate.XXXXXX")
trap 'rm -rf -- "$root"' EXIT

# Codes in each family libapriltag ships (its tagXXX.c), what `--ids all` prints.
declare -A codes=(
  [tag16h5]=30 [tag25h9]=35 [tag36h10]=2320 [tag36h11]=587 [tagCircle21h7]=38
  [tagCircle49h12]=65535 [tagCustom48h12]=42211 [tagStandard41h12]=2115 [tagStandard52h13]=48714
)

failed=0
# run NAME FAMILY FORMATS "GEN OPTIONS" "VERIFY OPTIONS"
run() {
  local name=$1 family=$2 formats=$3 gen_opts=$4 verify_opts=$5
  local out="$root/$name" start made done rc
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$gen" --ids all --family "$family" --format ${formats//,/ --format } --out "$out" --manifest "$root/$name.json" -q $gen_opts
  made=$(date +%s.%N)
  set +e
  # shellcheck disable=SC2086
  "$verify" --json --set "$root/$name.json" $verify_opts "$out"/* > "$root/$name.report.json"
  rc=$?
  set -e
  done=$(date +%s.%N)
  python3 - "$root/$name.report.json" "${codes[$family]}" "$formats" "$rc" "$name" \
    "$(awk -v a="$start" -v b="$made" 'BEGIN { printf "%.1f", b - a }')" \
    "$(awk -v a="$made" -v b="$done" 'BEGIN { printf "%.1f", b - a }')" <<'EOF' || failed=1
import json, sys
path, want, formats, rc, name, gen_s, verify_s = sys.argv[1:]
want, rc, formats = int(want), int(rc), formats.split(",")
report = json.load(open(path))
proved = {f: set() for f in formats}
problems = [p for p in report["set"]["problems"]]
for f in report["files"]:
    if not f["readable"]:
        problems.append(f["file"] + ": " + f["error"])
        continue
    for t in f["tags"]:
        if t["ok"]:
            proved[f["kind"]].add((t["a"], t["b"]))
        else:
            problems += t["problems"]
    problems += f["problems"]
counts = " ".join(f"{f} {len(proved[f])}" for f in formats)
ok = rc == 0 and report["set"]["ok"] and all(len(proved[f]) == want for f in formats)
print(f"{'PASS' if ok else 'FAIL'} {name}: {want} ids, proved {counts}; generated in {gen_s} s, verified in {verify_s} s (exit {rc})")
for p in problems[:20]:
    print("    " + p)
sys.exit(0 if ok else 1)
EOF
}

# run_named NAME: the run of that name.
run_named() {
  case $1 in
    tag36h11-srgb) run "$1" tag36h11 pdf,svg,png "--size 3cm" "--simulate default" ;;
    tag36h11-swop) run "$1" tag36h11 pdf,svg,png "--size 3cm --profile swop" "" ;;
    tag16h5 | tag25h9 | tagCircle21h7) run "$1" "$1" pdf,svg,png "--size 2cm" "" ;;
    *) run "$1" "$1" svg "--size 1cm" "" ;;
  esac
}

for name in "$@"; do run_named "$name"; done
exit $failed
