#!/usr/bin/env bash
# Regenerates the example sheet (IDs 12 and 40 at 3 cm on A4) in the three
# formats, from a build made by scripts/setup.sh. Output is deterministic:
# running this on an unchanged tree leaves git with nothing to commit.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/chromatag-gen ] || bash scripts/setup.sh build
build/chromatag-gen --ids 12,40 --size 3cm --out output-samples --name example-12-40 --force
build/chromatag-gen --palette > output-samples/palette.txt
