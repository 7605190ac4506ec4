#!/usr/bin/env bash
# The CI gate: the whole tag36h11 family (587 tags) in all three formats,
# every tag verified from each file and through the default simulation.
#
#   bash tests/family_gate.sh <chromatag-gen> <chromatag-verify>
set -euo pipefail
gen=$1 verify=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-gate.XXXXXX")
trap 'rm -rf -- "$out"' EXIT

start=$(date +%s.%N)
"$gen" --ids all --family tag36h11 --size 3cm --out "$out" -q
made=$(date +%s.%N)
set +e
"$verify" --simulate default "$out"/*.pdf "$out"/*.svg "$out"/*.png > "$out/report.txt"
rc=$?
set -e
done=$(date +%s.%N)

files=$(ls "$out" | grep -c -E '\.(pdf|svg|png)$')
passed=$(grep -c '^PASS' "$out/report.txt" || true)
failed=$((files - passed))
grep -v '^PASS' "$out/report.txt" | grep -v 'simulated' | head -40 || true
grep 'simulated' "$out/report.txt" | sort | uniq -c | sort -rn | head -4 || true
awk -v s="$start" -v m="$made" -v d="$done" -v f="$files" -v rc="$rc" \
  'BEGIN { printf "generated 587 tags in %.1f s; verified %d files in %.1f s (exit %d)\n", m - s, f, d - m, rc }'
echo "$passed passed, $failed failed"
[ "$rc" -eq 0 ] && [ "$failed" -eq 0 ]
