#!/usr/bin/env bash
# Sets up a Debian 12 machine for the ChromaTag toolkit and builds it.
#
#   bash scripts/setup.sh run    install, build the library and chromatag-gen
#                                only, write the example sheet (IDs 12 and
#                                40 at 3 cm) into chromatag-out/
#   bash scripts/setup.sh test   install, build everything as CI does
#                                (warnings are errors; benchmarks and the
#                                Python module too), run every test; then
#                                build with clang, ASan and UBSan in
#                                build-asan and run the unit tests and the
#                                fuzz targets' corpora under them
#                                (docs/fuzzing.md)
#   bash scripts/setup.sh        install and build the library, programs and tests
#
# Idempotent: installs only the Debian packages that are missing.
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-build}
case "$mode" in run|test|build) ;; *) echo "usage: $0 [run|test|build]" >&2; exit 2 ;; esac

# Every package the project needs, by Debian name (docs/dependencies.md says why).
packages=(
  build-essential cmake ninja-build pkg-config ccache
  libapriltag-dev libopencv-dev libopencv-contrib-dev liblcms2-dev libcairo2-dev
  libpng-dev zlib1g-dev libqpdf-dev librsvg2-dev libcli11-dev nlohmann-json3-dev libgtest-dev
  fonts-dejavu-core libgs-common icc-profiles-free
  ghostscript poppler-utils qpdf librsvg2-bin chromium opencv-doc python3
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Each mode states every option it relies on, so that modes run one after
# another in the same build folder do not inherit each other's.
case "$mode" in
  test)  options=(-DCHROMATAG_WERROR=ON -DCHROMATAG_BENCH=ON -DCHROMATAG_PYTHON=ON) ;;
  *)     options=(-DCHROMATAG_WERROR=OFF) ;;
esac
# ccache keeps what was compiled between runs on this machine (a second run
# of the test mode rebuilds in a minute, not ten); the results are the same.
# Paths under the checkout are hashed relative to it, so another clone of
# the same sources finds them (builds with debug information still hash the
# folder, so that their file names stay true).
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "${options[@]}" >/dev/null
if [ "$mode" = run ]; then
  cmake --build build --target chromatag-gen  # what the example sheet needs; the rest: cmake --build build
else
  cmake --build build
fi

case "$mode" in
  run)
    build/chromatag-gen --out chromatag-out --force
    echo "setup: built chromatag-gen; 'cmake --build build' builds chromatag-detect, chromatag-verify and the tests"
    ;;
  test)
    ctest --test-dir build --output-on-failure -j "$(nproc)"
    cmake -S . -B build-asan -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCHROMATAG_SANITIZE=ON -DCHROMATAG_BENCH=OFF -DCHROMATAG_WERROR=ON >/dev/null
    # Only what runs under the sanitizers: the unit tests and the fuzz targets.
    cmake --build build-asan --target sanitizer-tests
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L 'unit|fuzz'
    ;;
esac
