#!/usr/bin/env bash
# Mutation testing: each mutant of tests/mutants.txt (a small, plausible
# bug: a bound off by one, a check skipped, a guarantee dropped) is applied
# to a scratch copy of the tree, one at a time. The copy is built
# incrementally and the mutant's tests run; a mutant is killed when a test
# fails, survived when they all pass. Debian has no mutation tool for C++,
# so the mutants are written by hand and kept in the repository, beside the
# code they break.
#
#   bash scripts/mutants.sh [ID...]     every mutant, or those named
#   bash scripts/mutants.sh --list      the mutants, a line each
#
# The scratch copy is $MUTANTS_DIR (default ${TMPDIR:-/tmp}/chromatag-mutants):
# the tracked files of this tree as they are now, and a Release build
# without the benchmarks and the Python module (kept between runs, so a
# second run only rebuilds what the mutants touch). Before any mutant the
# unmutated copy must pass every test the mutants name. Exits 0 only if
# every mutant was killed or names, in `survives:`, why no test can see
# it; 1 if one survived unexplained, went stale (its `from` text is not in
# its file exactly once) or does not build; 2 on bad usage. On demand, not
# in the default test command: on 2 cores a run takes about 25 minutes,
# and the first build of the copy about 10 more.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
list=$root/tests/mutants.txt
scratch=${MUTANTS_DIR:-${TMPDIR:-/tmp}/chromatag-mutants}
jobs=${MUTANTS_JOBS:-$(nproc)}

if [ "${1:-}" = --list ]; then
  python3 "$root/scripts/mutants.py" list "$list"
  exit 0
fi
case "${1:-}" in -*) echo "usage: bash $0 [--list | ID...]" >&2; exit 2 ;; esac
python3 "$root/scripts/mutants.py" check "$list" "$root" "$@"  # every mutant applies, before an hour is spent

echo "mutants: copying the tree to $scratch/src"
python3 "$root/scripts/mutants.py" sync "$root" "$scratch/src"
cmake -S "$scratch/src" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCHROMATAG_WERROR=OFF \
  -DCHROMATAG_BENCH=OFF -DCHROMATAG_PYTHON=OFF > "$scratch/cmake.log"
echo "mutants: building the unmutated copy"
cmake --build "$scratch/build" -j "$jobs" > "$scratch/build.log" 2>&1 || { tail -20 "$scratch/build.log"; exit 1; }
exec python3 "$root/scripts/mutants.py" run "$list" "$scratch" "$jobs" "$@"
