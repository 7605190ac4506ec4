#!/usr/bin/env bash
# Runs the libFuzzer targets (tests/fuzz/, docs/fuzzing.md) for a while each.
#
#   bash scripts/fuzz.sh [options] [SECONDS] [TARGET...]
#
#   SECONDS      how long each target runs (default 60)
#   TARGET       spec units manifest board camera png svg pdf family profile icc detect
#                (default: all of them)
#   --jobs N     targets run side by side (default 1; one core each)
#   --merge      afterwards, add to the seed corpus (tests/fuzz/corpus/)
#                only the inputs that reach code it does not yet reach
#                (libFuzzer's -merge=1), and say how many
#   --work DIR   scratch folder (default $CHROMATAG_FUZZ_WORK, else
#                /tmp/chromatag-fuzz): each target's new inputs, logs and
#                crashes go there, never into the repository
#
# Builds build-asan (clang, ASan + UBSan, the fuzz targets) if need be.
# Prints a line a target: executions, libFuzzer's coverage (cov: edges,
# ft: features), corpus size, this run's crashes; exits 1 if any target
# crashed (or leaked, ran out of memory or timed out) in this run, the
# inputs in DIR/crashes/TARGET/ (where earlier runs' findings stay).
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(spec units manifest board camera png svg pdf family profile icc detect)
seconds=60
jobs=1
merge=0
work=${CHROMATAG_FUZZ_WORK:-/tmp/chromatag-fuzz}
targets=()
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) [ $# -ge 2 ] || usage; jobs=$2; shift 2 ;;
    --merge) merge=1; shift ;;
    --work) [ $# -ge 2 ] || usage; work=$2; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage ;;
    *)
      if [[ $1 =~ ^[0-9]+$ ]] && [ ${#targets[@]} -eq 0 ]; then seconds=$1
      elif [[ " ${all_targets[*]} " == *" $1 "* ]]; then targets+=("$1")
      else echo "fuzz.sh: unknown target '$1' (known: ${all_targets[*]})" >&2; exit 2
      fi
      shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: --jobs takes a whole number from 1" >&2; exit 2; }
[ "$seconds" -ge 1 ] || { echo "fuzz.sh: SECONDS must be at least 1" >&2; exit 2; }

build=build-asan
if [ ! -f $build/CMakeCache.txt ]; then
  cmake -S . -B $build -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCHROMATAG_SANITIZE=ON -DCHROMATAG_BENCH=OFF -DCHROMATAG_WERROR=ON >/dev/null
fi
cmake --build $build --target "${targets[@]/#/fuzz_}"

repo=$PWD
export LSAN_OPTIONS="suppressions=$repo/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1"

# One target: its own corpus folder (written) ahead of the seeds (read),
# crashes saved under their own folder.
run_one() {
  local t=$1 dict=() status=0
  mkdir -p "$work/corpus/$t" "$work/crashes/$t" "$work/logs"
  touch "$work/logs/$t.start"  # the findings of earlier runs stay, and are not counted again
  [ -f "tests/fuzz/dict/$t.dict" ] && dict=(-dict="$repo/tests/fuzz/dict/$t.dict")
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/crashes/$t/" "${dict[@]}" "$work/corpus/$t" "$repo/tests/fuzz/corpus/$t" \
    >"$work/logs/$t.log" 2>&1 || status=$?
  echo "$status" >"$work/logs/$t.status"
}

# The figures of a finished target's log.
report_one() {
  local t=$1 log=$work/logs/$1.log status execs cov ft corpus crashes
  status=$(cat "$work/logs/$t.status")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  corpus=$(find "$work/corpus/$t" -type f | wc -l)
  crashes=$(find "$work/crashes/$t" -type f -newer "$work/logs/$t.start" | wc -l)
  printf '%-9s %10s %7s %7s %7s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$corpus" "$crashes" \
    "$([ "$status" -eq 0 ] || echo "exit $status, see $log")"
  [ "$status" -eq 0 ] && [ "$crashes" -eq 0 ]
}

echo "fuzz.sh: ${targets[*]}, ${seconds} s each, $jobs at a time, work in $work"
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ $running -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
done
wait

printf '%-9s %10s %7s %7s %7s %8s\n' target execs cov ft corpus crashes
failed=0
for t in "${targets[@]}"; do report_one "$t" || failed=1; done

if [ $merge -eq 1 ]; then
  for t in "${targets[@]}"; do
    before=$(find "tests/fuzz/corpus/$t" -type f | wc -l)
    "$build/tests/fuzz/fuzz_$t" -merge=1 -timeout=10 "tests/fuzz/corpus/$t" "$work/corpus/$t" \
      >"$work/logs/$t.merge.log" 2>&1 || { echo "fuzz.sh: merging $t failed, see $work/logs/$t.merge.log" >&2; failed=1; }
    after=$(find "tests/fuzz/corpus/$t" -type f | wc -l)
    echo "merge $t: $((after - before)) new seed(s), corpus now $(du -sh "tests/fuzz/corpus/$t" | cut -f1)"
  done
fi

if [ $failed -ne 0 ]; then
  echo "fuzz.sh: findings; the inputs are in $work/crashes/" >&2
  exit 1
fi
