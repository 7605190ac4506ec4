#!/usr/bin/env bash
# Verifier throughput: tags verified a second, from the files, without
# simulation, for the whole tag36h11 family (587 tags) in each format and
# in all three together. Target: at least 200 tags/s.
#
#   bash bench/verify_bench.sh [build-dir]
set -euo pipefail
build=${1:-build}
gen=$build/chromatag-gen verify=$build/chromatag-verify
out=$(mktemp -d "${TMPDIR:-/tmp}/chromatag-vbench.XXXXXX")
trap 'rm -rf -- "$out"' EXIT
"$gen" --ids all --size 3cm --out "$out" -q

now() { date +%s.%N; }
run() {  # run LABEL COPIES FILES...: median of three runs over files holding COPIES families
  local label=$1 copies=$2; shift 2
  local times=()
  for _ in 1 2 3; do
    local t0; t0=$(now)
    "$verify" "$@" > /dev/null
    times+=("$(awk -v a="$t0" -v b="$(now)" 'BEGIN { print b - a }')")
  done
  local median; median=$(printf '%s\n' "${times[@]}" | sort -g | sed -n 2p)
  local tags=$((587 * copies))
  awk -v l="$label" -v t="$median" -v n="$tags" 'BEGIN { printf "%-28s %6d tags  %6.2f s  %6.0f tags/s\n", l, n, t, n / t }'
}
echo "chromatag-verify throughput, $(nproc) cores, 150 dpi, no simulation (median of 3)"
run "PDF (30 pages)"   1 "$out"/*.pdf
run "SVG (30 files)"   1 "$out"/*.svg
run "PNG (30 files, 600 dpi)" 1 "$out"/*.png
run "all three formats" 3 "$out"/*.pdf "$out"/*.svg "$out"/*.png
