#!/usr/bin/env bash
# Remakes the seed corpora of the fuzz targets (tests/fuzz/corpus/TARGET/
# seed-*) from what the toolkit writes: one-tag sheets at a small size and
# low resolution (the SVGs without the label's glyphs, which are most of
# their bytes), their manifests, the shipped family and preset definitions,
# small ICC files Debian ships and detector frames cropped from a rendered
# tag. Inputs kept for a finding (regress-*) are left as they are.
#
#   bash tests/fuzz/make_corpus.sh [BUILD_DIR]    (default: build)
set -euo pipefail
cd "$(dirname "$0")"
here=$PWD
build=$(cd "../../${1:-build}" && pwd)
gen=$build/chromatag-gen
corpus=$here/corpus
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for t in spec units manifest board camera png svg pdf family profile icc detect; do
  mkdir -p "$corpus/$t"
  rm -f "$corpus/$t"/seed-*
done

# Sheets: cells of whole pixels at 72 dpi (32 pt / 8 cells = 4 px a cell).
sheet() {  # NAME DPI, then chromatag-gen's options
  local name=$1 dpi=$2
  shift 2
  "$gen" -q --dpi "$dpi" --out "$tmp/$name" --name "$name" --manifest "$tmp/$name.json" "$@"
}
sheet srgb 72 --ids 0 --size 32pt --per-tag
sheet h5 72 --ids 3 --family tag16h5 --size 24pt --per-tag
sheet april 72 --ids 7 --size 32pt --per-tag --mode april
sheet adobergb 72 --ids 1 --size 32pt --per-tag --profile adobergb
sheet gray 72 --ids 2 --size 32pt --per-tag --profile gray --mode april --format pdf
sheet swop 72 --ids 4 --size 32pt --per-tag --profile swop --format png
sheet pages 72 --ids 5,6:9,10 --size 60pt --paper 64x66mm --margin 2mm --format pdf
sheet k2 144 --ids 8 --size 24pt --per-tag --format png
sheet k3 216 --ids 9 --size 24pt --per-tag --format png

# A board: its description as JSON and as YAML; its PNG and manifest below.
"$gen" -q --board 2x2 --size 20mm --dpi 72 --format png --out "$tmp/board" --manifest "$tmp/board.json"
for f in "$tmp"/board/board.json "$tmp"/board/board.yml; do cp "$f" "$corpus/board/seed-$(basename "$f")"; done

# Camera files: OpenCV's calibration sample layout in FileStorage YAML (as
# chromatag-calibrate writes it), and the same in XML and JSON, which the
# reader refuses.
cat > "$corpus/camera/seed-camera.yml" <<'YML'
%YAML:1.0
---
nr_of_frames: 2
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
avg_reprojection_error: 0.2
YML
cat > "$corpus/camera/seed-camera.xml" <<'XML'
<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>600. 0. 320. 0. 600. 240. 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>-0.1 0.01 0. 0. 0.</data></distortion_coefficients>
</opencv_storage>
XML
cat > "$corpus/camera/seed-camera.json" <<'JSON'
{
    "image_width": 640,
    "image_height": 480,
    "camera_matrix": { "type_id": "opencv-matrix", "rows": 3, "cols": 3, "dt": "d",
        "data": [ 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0 ] },
    "distortion_coefficients": { "type_id": "opencv-matrix", "rows": 5, "cols": 1, "dt": "d",
        "data": [ -0.1, 0.01, 0.0, 0.0, 0.0 ] }
}
JSON

for f in "$tmp"/*/*.png "$tmp"/*/*.pdf; do
  cp "$f" "$corpus/${f##*.}/seed-$(basename "$(dirname "$f")")-$(basename "$f")"
done
for f in "$tmp"/*.json; do cp "$f" "$corpus/manifest/seed-$(basename "$f")"; done

# An RGB and a grey rendering of a one-tag PDF, and crops of 64 x 64
# pixels for the detector (about 4 pixels a cell).
pdftoppm -png -r 36 -singlefile "$tmp"/srgb/*.pdf "$tmp/page-rgb"
pdftoppm -png -gray -r 36 -singlefile "$tmp"/srgb/*.pdf "$tmp/page-grey"
pdftoppm -r 72 -W 64 -H 64 -singlefile "$tmp"/srgb/*.pdf "$tmp/crop-srgb"
pdftoppm -r 96 -W 64 -H 64 -singlefile "$tmp"/h5/*.pdf "$tmp/crop-h5"
pdftoppm -gray -r 72 -W 64 -H 64 -singlefile "$tmp"/april/*.pdf "$tmp/crop-april"

python3 - "$tmp" "$corpus" <<'EOF'
import glob, os, re, struct, sys, zlib

tmp, corpus = sys.argv[1], sys.argv[2]

def chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

def chunks(png):
    at = 8
    while at < len(png):
        n = struct.unpack(">I", png[at:at + 4])[0]
        yield png[at + 4:at + 8], png[at + 8:at + 8 + n]
        at += 12 + n

# SVGs without the label's glyphs: they still render and verify.
for f in glob.glob(os.path.join(tmp, "*", "*.svg")):
    svg = open(f).read()
    svg = re.sub(r'<symbol overflow="visible" id="glyph[^"]*">.*?</symbol>\n?', "", svg, flags=re.S)
    name = os.path.basename(os.path.dirname(f)) + "-" + os.path.basename(f)
    open(os.path.join(corpus, "svg", "seed-" + name), "w").write(svg)

# The manifest in an RGB and a grey PNG (the generator writes palette
# images only), rendered by pdftoppm: the reader's other pixel layouts.
manifest = open(os.path.join(tmp, "srgb.json"), "rb").read().strip()
for name in ("rgb", "grey"):
    png = open(os.path.join(tmp, "page-" + name + ".png"), "rb").read()
    out = png[:33] + chunk(b"tEXt", b"chromatag-manifest\0" + manifest) + png[33:]
    open(os.path.join(corpus, "png", "seed-" + name + ".png"), "wb").write(out)

# The built-in sRGB profile as the generator embeds it (iCCP).
png = open(glob.glob(os.path.join(tmp, "swop", "*.png"))[0], "rb").read()
for kind, body in chunks(png):
    if kind == b"iCCP":
        name_end = body.index(b"\0")
        open(os.path.join(corpus, "icc", "seed-builtin-srgb.icc"), "wb").write(zlib.decompress(body[name_end + 2:]))

# Detector frames: the header fuzz_detect.cpp reads, then the pixels.
def frame(ppm, mode, family, out):
    data = open(ppm, "rb").read()
    magic, w, h, _, pixels = re.match(rb"(P[56])\s+(\d+)\s+(\d+)\s+(\d+)\s(.*)", data, re.S).groups()
    w, h = int(w), int(h)
    channels = 3 if magic == b"P6" else 1
    if channels == 3:  # RGB to the detector's BGR
        pixels = b"".join(pixels[i:i + 3][::-1] for i in range(0, len(pixels), 3))
    bits = {1: 0, 3: 1}[channels] | mode
    open(os.path.join(corpus, "detect", out), "wb").write(bytes([w - 1, h - 1, bits, family]) + pixels)

frame(os.path.join(tmp, "crop-srgb.ppm"), 0x80, 0, "seed-chroma-36h11")
frame(os.path.join(tmp, "crop-srgb.ppm"), 0x80 | 0x08, 0, "seed-chroma-36h11-lab")
frame(os.path.join(tmp, "crop-srgb.ppm"), 0x80 | 0x10 | 0x40, 0, "seed-chroma-36h11-lightness")
frame(os.path.join(tmp, "crop-srgb.ppm"), 0x20, 0x04, "seed-chroma-36h11-upsampled")
frame(os.path.join(tmp, "crop-h5.ppm"), 0x80, 1, "seed-chroma-16h5")
frame(os.path.join(tmp, "crop-april.pgm"), 0x80 | 0x04, 0x08, "seed-april-36h11")
EOF

# Text: the first byte picks the family (spec) or the parser (units).
printf '\x03%s' '12,5:9,100-120' >"$corpus/spec/seed-list"
printf '\x00%s' 'all' >"$corpus/spec/seed-all"
printf '\x01%s' ' 0 - 29 , 3:4 ' >"$corpus/spec/seed-spaces"
printf '\x00%s' '3cm' >"$corpus/units/seed-cm"
printf '\x00%s' ' 1.5 in' >"$corpus/units/seed-in"
printf '\x01%s' '0mm' >"$corpus/units/seed-zero"
printf '\x00%s' '72pt' >"$corpus/units/seed-pt"
printf '\x02%s' '100x150mm' >"$corpus/units/seed-paper"
printf '\x02%s' '4inx6in' >"$corpus/units/seed-paper-in"
printf '\x02%s' 'Letter' >"$corpus/units/seed-letter"

# Definitions as shipped, the families renamed to the target's file name.
for f in ../../families/*.json; do
  sed 's/"name": *"[^"]*"/"name": "fuzz"/' "$f" >"$corpus/family/seed-$(basename "$f")"
done
for f in ../../profiles/*.json; do cp "$f" "$corpus/profile/seed-$(basename "$f")"; done
for f in compatibleWithAdobeRGB1998.icc Gray.icc LStar-RGB.icc CineLogCurve.icc \
         ghostscript/default_gray.icc ghostscript/default_rgb.icc ghostscript/lab.icc; do
  cp "/usr/share/color/icc/$f" "$corpus/icc/seed-$(basename "$f")"
done
du -sh "$corpus"
