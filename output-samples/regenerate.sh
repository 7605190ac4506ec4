#!/usr/bin/env bash
# Regenerates the samples from a build made by scripts/setup.sh: the example
# sheet (IDs 12 and 40 at 3 cm on A4) for a screen (sRGB) and for a SWOP
# press (CMYK PDF), a 4x6 board with its description, and the palette chart
# of each profile. Output is
# deterministic: on an unchanged tree git sees nothing to commit afterwards.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/chromatag-gen ] || bash scripts/setup.sh build
gen=build/chromatag-gen
$gen -q --force --ids 12,40 --size 3cm --out output-samples --name example-12-40 --manifest output-samples/example-12-40.json
$gen -q --force --ids 12,40 --size 3cm --out output-samples --name example-12-40-swop --profile swop --format pdf,png
# A calibration board and its description (board.json, board.yml).
$gen -q --force --board 4x6 --size 3cm --spacing 0.3 --first-id 0 --out output-samples --name board-4x6 --format pdf,png 2>/dev/null
for profile in srgb swop; do
  $gen -q --force --palette --profile $profile --out docs/images --name $profile > output-samples/palette-$profile.txt
done
# What the verifier sees, with its detections drawn.
ann=$(mktemp -d)
build/chromatag-verify --annotate "$ann" output-samples/example-12-40-swop.pdf > /dev/null
cp "$ann"/*example-12-40-swop.pdf-p1.png docs/images/verified-example.png
rm -rf "$ann"
