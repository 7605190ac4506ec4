"""The Python module against the programs: same inputs, same answers.

ctest sets CHROMATAG_DETECT, CHROMATAG_GEN, CHROMATAG_VERIFY and
CHROMATAG_CALIBRATE to the built programs and PYTHONPATH to the module's
folder (src/python/CMakeLists.txt). Boards, poses, calibration and simulated
views are test_calibrate.py's.
"""
import json
import os
import pathlib
import threading
import time
import tracemalloc

import numpy as np
import pytest

import chromatag
from programs import run, run_json, write_ppm

SOURCE = pathlib.Path(os.environ.get("CHROMATAG_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SAMPLE = SOURCE / "output-samples" / "example-12-40.png"  # ids 12 and 40, 600 dpi
CROP = (slice(0, 1400), slice(1200, 3700))  # both tags, with paper around them


def by_id(detections):
    return sorted(detections, key=lambda d: d.a.id)


def same_as_program(found, reported):
    """Detections equal to chromatag-detect --json's, corners to 1e-9 px."""
    reported = sorted(reported, key=lambda d: d["a"]["id"])
    assert [(d.a.id, d.b.id if d.b else None) for d in by_id(found)] == [
        (r["a"]["id"], r["b"]["id"] if r["b"] else None) for r in reported
    ]
    for d, r in zip(by_id(found), reported):
        assert d.family == r["family"]
        assert (d.a.hamming, d.a.margin) == pytest.approx((r["a"]["hamming"], r["a"]["margin"]), abs=1e-9)
        if r["b"]:
            assert (d.b.hamming, d.b.margin) == pytest.approx((r["b"]["hamming"], r["b"]["margin"]), abs=1e-9)
        assert d.corners.shape == (4, 2) and d.corners.dtype == np.float64
        np.testing.assert_allclose(d.corners, np.array(r["corners"]), rtol=0, atol=1e-9)
        np.testing.assert_allclose(d.centre, r["centre"], rtol=0, atol=1e-9)


@pytest.fixture(scope="module")
def sample():
    frames = chromatag.frames(SAMPLE)
    name, frame = next(frames)
    with pytest.raises(StopIteration):
        next(frames)
    return frame


@pytest.fixture(scope="module")
def sample_report():
    (report,) = run_json("CHROMATAG_DETECT", "--json", SAMPLE)
    return report


@pytest.fixture(scope="module")
def sheets(tmp_path_factory):
    """One generate() run, its files and its run manifest."""
    folder = tmp_path_factory.mktemp("gen")
    manifest = chromatag.generate("12,40", out=folder / "out", manifest=folder / "run.json")
    return folder, manifest


# --- the module and its reader ---------------------------------------------


def test_version_is_the_programs():
    assert run("CHROMATAG_DETECT", "--version").stdout.strip() == f"chromatag-detect {chromatag.__version__}"


def test_frames_reads_as_the_program(sample, sample_report):
    assert sample.dtype == np.uint8 and sample.flags.c_contiguous
    assert sample.shape == (sample_report["height"], sample_report["width"], 3)
    frames = chromatag.frames(SAMPLE, grey=True)
    assert not frames.is_sequence
    name, grey = next(frames)
    assert name == str(SAMPLE) and grey.shape == sample.shape[:2]
    with pytest.raises(RuntimeError, match="no-such-file.png"):
        chromatag.frames(SAMPLE.parent / "no-such-file.png")


def test_frames_refuses_what_would_block_or_swamp_it(tmp_path):
    os.mkfifo(tmp_path / "fifo.png")
    with pytest.raises(RuntimeError, match="fifo.png: is a FIFO, not a regular file$"):
        chromatag.frames(tmp_path / "fifo.png")
    with pytest.raises(RuntimeError, match="^/dev/zero: is a device, not a regular file$"):
        chromatag.frames("/dev/zero")
    (tmp_path / "huge.png").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\x0dIHDR" + (100000).to_bytes(4, "big") * 2 + b"\x08\x02\x00\x00\x00")
    with pytest.raises(RuntimeError, match="huge.png: an image of 100000x100000 pixels, more than the 100 million"):
        chromatag.frames(tmp_path / "huge.png")


# A folder is a sequence: with a detector, frames() tracks it as the CLI
# does (confirming each frame's tags in the next) and finds what a whole
# search of every frame finds; Tracker is the same step by step.
def test_frames_with_a_detector_track_a_sequence(tmp_path, sample):
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(4):
        shifted = np.full_like(sample, 255)
        shifted[:, 8 * i:] = sample[:, :sample.shape[1] - 8 * i]  # 8 px further right each frame
        write_ppm(folder / f"f{i}.ppm", shifted)
    detector = chromatag.Detector()
    tracked = [(name, [(d.a.id, d.b.id, d.centre[0]) for d in by_id(found)]) for name, _, found in chromatag.frames(folder, detector=detector)]
    whole = [(name, [(d.a.id, d.b.id, d.centre[0]) for d in by_id(found)])
             for name, _, found in chromatag.frames(folder, detector=detector, track=False)]
    assert [n for n, _ in tracked] == [n for n, _ in whole] == [str(folder / f"f{i}.ppm") for i in range(4)]
    for (_, t), (_, w) in zip(tracked, whole):
        assert [x[:2] for x in t] == [x[:2] for x in w] == [(12, 12), (40, 40)]
        assert all(abs(a[2] - b[2]) < 0.02 for a, b in zip(t, w))
    assert whole[3][1][0][2] - whole[0][1][0][2] == pytest.approx(24, abs=0.05)
    tracker = chromatag.Tracker(detector, whole_every=3)
    assert tracker.searched is None
    searched = []
    for _, frame in chromatag.frames(folder):
        assert [(d.a.id, d.b.id) for d in by_id(tracker.detect(frame))] == [(12, 12), (40, 40)]
        searched.append(tracker.searched)
    assert searched == ["whole", "tracked", "tracked", "whole"]
    tracker.reset()
    tracker.detect(sample)
    assert tracker.searched == "whole"
    with pytest.raises(ValueError, match=r"^track option whole_every must be 1 to 1000 \(got 0\)$"):
        chromatag.Tracker(detector, whole_every=0)
    with pytest.raises(TypeError, match="^detector must be a chromatag.Detector, not str$"):
        chromatag.Tracker("tag36h11")
    with pytest.raises(TypeError, match="^detector must be a chromatag.Detector or None, not int$"):
        chromatag.frames(folder, detector=3)
    with pytest.raises(ValueError, match="a detector in mode 'chroma' needs colour frames"):
        chromatag.frames(folder, grey=True, detector=detector)
    _, _, found = next(chromatag.frames(SAMPLE, detector=detector))  # one image: detected, nothing to track
    assert [(d.a.id, d.b.id) for d in by_id(found)] == [(12, 12), (40, 40)]


# A principal point a million pixels off the frame, within the documented
# range, once aborted the interpreter in the pose code.
def test_a_far_principal_point_gives_detections_not_an_abort(sample):
    found = chromatag.Detector(camera=(900, 900, 999999, 360), tag_size_m=0.03).detect(sample)
    assert [(d.a.id, d.b.id) for d in by_id(found)] == [(12, 12), (40, 40)]


def test_module_lists_what_the_library_knows():
    assert {"tag36h11", "tag16h5"} <= set(chromatag.families())
    assert "srgb" in chromatag.profiles()
    assert "default" in chromatag.presets() and all(chromatag.presets().values())


# --- detection ------------------------------------------------------------


def test_detect_matches_the_program(sample, sample_report):
    found = chromatag.Detector().detect(sample)
    assert [(d.a.id, d.b.id) for d in by_id(found)] == [(12, 12), (40, 40)]
    same_as_program(found, sample_report["detections"])
    assert all(d.pose is None for d in found)
    text = repr(by_id(found)[0])
    assert "a=12" in text and "b=12" in text and "tag36h11" in text and "centre=(1989.50, 678.50)" in text  # OpenCV's pixel convention


def test_pose_matches_the_program(sample, tmp_path):
    crop = np.ascontiguousarray(sample[CROP])
    write_ppm(tmp_path / "crop.ppm", crop)
    (report,) = run_json("CHROMATAG_DETECT", "--json", "--size", "3cm", "--fx", 3000, "--fy", 3000, "--cx", 1250,
                         "--cy", 700, tmp_path / "crop.ppm")
    found = by_id(chromatag.Detector(camera=(3000, 3000, 1250, 700), tag_size_m=0.03).detect(crop))
    same_as_program(found, report["detections"])
    for d, r in zip(found, sorted(report["detections"], key=lambda r: r["a"]["id"])):
        assert d.pose.R.shape == (3, 3) and d.pose.t.shape == (3,)
        np.testing.assert_allclose(d.pose.R, np.array(r["pose"]["R"]), rtol=0, atol=1e-9)
        np.testing.assert_allclose(d.pose.t, np.array(r["pose"]["t_m"]), rtol=0, atol=1e-9)
        assert d.pose.error == pytest.approx(r["pose"]["error"], abs=1e-9)
        np.testing.assert_allclose(d.pose.R @ d.pose.R.T, np.eye(3), atol=1e-9)
        assert d.pose.t[2] > 0 and "t=(" in repr(d)


def test_rows_in_place_other_layouts_copied_once(sample):
    detector = chromatag.Detector()
    view = sample[CROP]  # rows of the big array: read where they are
    assert not view.flags.c_contiguous
    tracemalloc.start()
    try:
        in_place = detector.detect(view)
        assert tracemalloc.get_traced_memory()[1] < view.nbytes // 100
        fortran = np.asfortranarray(view)
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        copied = detector.detect(fortran)
        assert tracemalloc.get_traced_memory()[1] - before >= view.nbytes
    finally:
        tracemalloc.stop()
    reference = detector.detect(np.ascontiguousarray(view))
    bgra = np.dstack([view, np.full(view.shape[:2], 255, np.uint8)])
    for other in (in_place, copied, detector.detect(bgra)):
        assert [(d.a.id, d.b.id) for d in by_id(other)] == [(12, 12), (40, 40)]
        for d, r in zip(by_id(other), by_id(reference)):
            np.testing.assert_array_equal(d.corners, r.corners)


def test_april_mode_on_grey_matches_the_program(tmp_path):
    out = tmp_path / "april"
    with pytest.warns(UserWarning, match="snapping cells to whole pixels at 100 dpi"):
        chromatag.generate("12,40", mode="april", out=out, formats="png", dpi=100)
    name, grey = next(chromatag.frames(out / "sheet.png", grey=True))
    assert grey.ndim == 2
    found = chromatag.Detector(mode="april").detect(grey)
    assert [(d.a.id, d.b) for d in by_id(found)] == [(12, None), (40, None)]
    (report,) = run_json("CHROMATAG_DETECT", "--json", "--mode", "april", out / "sheet.png")
    same_as_program(found, report["detections"])


BAD_FRAMES = {
    "float32": (np.zeros((64, 64, 3), np.float32), "float32 array of shape (64, 64, 3)"),
    "4-D": (np.zeros((2, 64, 64, 3), np.uint8), "uint8 array of shape (2, 64, 64, 3)"),
    "2-channel": (np.zeros((64, 64, 2), np.uint8), "uint8 array of shape (64, 64, 2)"),
    "empty": (np.zeros((0, 0, 3), np.uint8), "empty uint8 array of shape (0, 0, 3)"),
    "grey in chroma mode": (np.zeros((64, 64), np.uint8), "uint8 array of shape (64, 64)"),
}


@pytest.mark.parametrize("kind", BAD_FRAMES)
def test_bad_frame_raises_naming_shape_and_dtype(kind):
    frame, got = BAD_FRAMES[kind]
    detector = chromatag.Detector()
    with pytest.raises(ValueError) as e:
        detector.detect(frame)
    assert "uint8" in str(e.value) and "(H, W, 3)" in str(e.value) and got in str(e.value)
    # The process and the detector go on.
    assert detector.detect(np.full((64, 64, 3), 255, np.uint8)) == []


def test_not_an_array_raises_type_error():
    with pytest.raises(TypeError, match=r"uint8 array of shape \(H, W, 3\).*not list"):
        chromatag.Detector().detect([[0, 0, 0]])


def test_every_option_by_its_name():
    given = dict(mode="april", channel="lab_a", min_white_black_diff=10, region_min_diff=20, threads=2,
                 quad_decimate=1.5, quad_sigma=0.5, refine_edges=False, refine_corners=False, search_regions=False,
                 decode_sharpening=0.5, max_hamming=1, pairs_only=True, retry_lightness=False,
                 retry_full_resolution=False, retry_grown=False, search_code_b=False, code_b_full_resolution=False,
                 retry_undecoded=False, average_noisy=False, upsample=2, camera=(900.0, 910.0, 640.0, 360.0),
                 distortion=[-0.1, 0.01, 0.001, 0.0], tone_curve="linear", tag_size_m=0.05, tag_sizes_m={12: 0.03})
    detector = chromatag.Detector("tag16h5", **given)
    assert detector.family == "tag16h5"
    assert detector.options == given
    # The shorthand sets the four passes over undecoded regions; a pass's own
    # keyword beside it wins, whatever the order.
    some = chromatag.Detector(retry_lightness=True, retry_undecoded=False).options
    assert some["retry_lightness"] and not some["retry_undecoded"]
    assert not (some["retry_full_resolution"] or some["retry_grown"] or some["code_b_full_resolution"])
    assert some["search_code_b"]
    defaults = chromatag.Detector().options
    assert defaults["mode"] == "chroma" and defaults["channel"] == "opponent"
    assert defaults["min_white_black_diff"] is None and defaults["camera"] is None
    assert defaults["retry_undecoded"] and defaults["search_code_b"] and defaults["average_noisy"]
    assert defaults["threads"] == 1 and defaults["quad_decimate"] == 2.0
    assert chromatag.Detector(channel="opponent+lightness").options["channel"] == "opponent+lightness"


BAD_OPTIONS = [
    (dict(quad_decimat=2), TypeError, "quad_decimat"),
    (dict(threads=0), ValueError, "threads"),
    (dict(threads=65), ValueError, "threads"),
    (dict(threads=True), TypeError, "threads"),
    (dict(quad_decimate=float("nan")), ValueError, "quad_decimate"),
    (dict(quad_decimate=9), ValueError, "quad_decimate"),
    (dict(max_hamming=4), ValueError, "max_hamming"),
    (dict(min_white_black_diff=256), ValueError, "min_white_black_diff"),
    (dict(region_min_diff=-1), ValueError, "region_min_diff"),
    (dict(upsample=3), ValueError, "upsample"),
    (dict(mode="colour"), ValueError, "mode"),
    (dict(channel="b"), ValueError, "channel"),
    (dict(refine_edges=1), TypeError, "refine_edges"),
    (dict(quad_sigma="1"), TypeError, "quad_sigma"),
    (dict(quad_sigma=11), ValueError, "quad_sigma must be a number from 0 to 10"),
    (dict(decode_sharpening=-1), ValueError, "decode_sharpening must be a number from 0 to 10"),
    (dict(camera=(1, 2, 3)), TypeError, "camera"),
    (dict(camera=(float("inf"), 900, 640, 360), tag_size_m=0.03), ValueError, "camera fx"),
    (dict(camera=(0.5, 900, 640, 360), tag_size_m=0.03), ValueError, "focal lengths"),
    (dict(camera=(900, 900, -1, 360), tag_size_m=0.03), ValueError, "principal point"),
    (dict(camera=(900, 900, 640, 360), tag_size_m=1e-6), ValueError, "tag size"),
    (dict(distortion=[-0.1, 0.01, 0, 0]), ValueError, "distortion"),
    (dict(camera=(900, 900, 640, 360), distortion=[-0.1, 0.01, 0]), ValueError, "distortion coefficients"),
    (dict(camera=(900, 900, 640, 360), distortion="abc"), TypeError, "distortion"),
    (dict(tone_curve="gamma"), ValueError, "tone_curve"),
    (dict(camera=(900, 900, 640, 360), tag_sizes_m={12: 0}), ValueError, "size of tag 12"),
    (dict(camera=(900, 900, 640, 360), tag_sizes_m=[0.03]), TypeError, "tag_sizes_m"),
    (dict(tag_sizes_m={12: 0.03}), ValueError, "tag_size_m"),
    (dict(tag_size_m=0.03), ValueError, "tag_size_m"),
]


def test_last_stats_report_every_pass(sample, sample_report):
    detector = chromatag.Detector()
    found = detector.detect(sample)
    stats = detector.last_stats
    expected = sample_report["stats"]
    assert [(p["pass"], p["regions"], p["found"]) for p in stats.passes] == \
        [(p["pass"], p["regions"], p["found"]) for p in expected["passes"]]
    assert stats.passes[0]["pass"] == "primary"
    assert sum(p["found"] for p in stats.passes) == len(found)
    assert (stats.regions, stats.retried, stats.averaged) == (expected["regions"], expected["retried"], expected["averaged"])
    assert stats.searched == pytest.approx(expected["searched"])
    for d in found:
        H = d.homography
        assert H.shape == (3, 3)
        # The corners are where the homography puts the tag's corners (to
        # the refit's float precision).
        for (x, y), (u, v) in zip([(-1, 1), (1, 1), (1, -1), (-1, -1)], d.corners):
            p = H @ np.array([x, y, 1.0])
            assert p[0] / p[2] == pytest.approx(u, abs=1e-3) and p[1] / p[2] == pytest.approx(v, abs=1e-3)


@pytest.mark.parametrize("options,error,name", BAD_OPTIONS, ids=[str(o[0]) for o in BAD_OPTIONS])
def test_bad_option_raises_naming_it(options, error, name):
    with pytest.raises(error, match=name.replace("(", r"\(")):
        chromatag.Detector(**options)


def test_unknown_family_gives_the_librarys_message():
    with pytest.raises(ValueError) as e:
        chromatag.Detector("tag99h1")
    cli = run("CHROMATAG_DETECT", "--family", "tag99h1", SAMPLE, expect=2).stderr
    assert cli.strip() == f"chromatag-detect: error: {e.value}"
    assert "unknown family 'tag99h1'" in str(e.value)


# --- threads --------------------------------------------------------------


def test_detect_releases_the_gil(sample):
    detector = chromatag.Detector(search_regions=False)  # the whole 35 Mpx frame: a long call
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["found"] = detector.detect(sample)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.0005)  # waking needs the GIL back
    worker.join()
    assert [(d.a.id, d.b.id) for d in by_id(span["found"])] == [(12, 12), (40, 40)]
    inside = [t for t in ticks if span["start"] < t < span["end"]]
    # Held, the GIL would stop this thread for the whole call: not one tick
    # could fall inside it. Released, this thread runs on through it (the
    # call takes about a second; a few ticks need only milliseconds).
    assert span["end"] - span["start"] > 0.05
    assert len(inside) >= 3


def test_threads_each_finish(sample):
    frame = sample[CROP]
    expected = chromatag.Detector().detect(frame)
    shared = chromatag.Detector()
    results = [None] * 4

    def work(i, detector):
        results[i] = detector.detect(frame)

    # Two with their own detectors, two taking turns on one.
    threads = [threading.Thread(target=work, args=(i, d))
               for i, d in enumerate([chromatag.Detector(), chromatag.Detector(), shared, shared])]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
        assert not t.is_alive()
    for found in results:
        assert len(found) == 2
        for d, r in zip(by_id(found), by_id(expected)):
            assert (d.a.id, d.b.id) == (r.a.id, r.b.id)
            np.testing.assert_array_equal(d.corners, r.corners)


# --- generate and verify --------------------------------------------------


def test_generate_writes_what_the_program_writes(sheets, tmp_path):
    folder, manifest = sheets
    manifest = dict(manifest)
    files = [pathlib.Path(f) for f in manifest.pop("files")]
    assert sorted(f.name for f in files) == ["run.json", "sheet.pdf", "sheet.png", "sheet.svg"]
    assert all(f.stat().st_size > 0 for f in files)
    tags = [(t["a"], t["b"]) for page in manifest["pages"] for t in page["tags"]]
    assert tags == [(12, 12), (40, 40)]
    assert manifest["family"] == "tag36h11" and manifest["tag_size_mm"] == 30
    run("CHROMATAG_GEN", "--ids", "12,40", "--out", tmp_path / "cli", "--manifest", tmp_path / "cli.json", "-q")
    from_program = json.loads((tmp_path / "cli.json").read_text())
    assert from_program.pop("formats") == ["pdf", "svg", "png"]
    assert from_program.pop("png_dpi") == 600
    assert manifest == from_program
    run_manifest = json.loads((folder / "run.json").read_text())
    run_manifest.pop("formats")
    run_manifest.pop("png_dpi")
    assert manifest == run_manifest


def test_detect_finds_what_the_sheet_carries(tmp_path):
    """The module against the sheet's own truth, not against the programs:
    every tag of the manifest, by its ids, each size-square corner where the
    manifest puts it (OpenCV's convention: pixel i's centre at i). Cells of
    3.175 mm at 400 dpi are 50 pixels exactly, so the PNG keeps every size;
    a tag's place moves by at most half a pixel to sit on whole pixels."""
    manifest = chromatag.generate("12,40,5:9,300", size="25.4mm", formats=("png",), dpi=400, out=tmp_path)
    _, frame = next(chromatag.frames(tmp_path / "sheet.png"))
    ppm = 400 / 25.4
    assert frame.shape[:2] == (round(297 * ppm), round(210 * ppm))
    found = chromatag.Detector().detect(frame)
    tags = [t for page in manifest["pages"] for t in page["tags"]]
    assert sorted((d.a.id, d.b.id) for d in found) == sorted((t["a"], t["b"]) for t in tags) == [(5, 9), (12, 12), (40, 40), (300, 300)]
    for t in tags:
        d = next(d for d in found if (d.a.id, d.b.id) == (t["a"], t["b"]))
        (cx, cy), half = t["centre_mm"], t["size_mm"] / 2
        want = [((cx + sx * half) * ppm - 0.5, (cy + sy * half) * ppm - 0.5) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        corners = np.asarray(d.corners)
        for w in want:
            assert np.min(np.hypot(*(corners - w).T)) < 0.6, (t, w, corners)
        assert np.hypot(d.centre[0] - (cx * ppm - 0.5), d.centre[1] - (cy * ppm - 0.5)) < 0.6


def test_verify_reports_as_the_program(sheets):
    folder, manifest = sheets
    files = [str(folder / "out" / n) for n in ("sheet.pdf", "sheet.svg", "sheet.png")]
    report = chromatag.verify(files, set=folder / "run.json")
    assert report["ok"] and report["set"]["ok"] and all(f["ok"] for f in report["files"])
    assert [[t["a"] for t in f["tags"]] for f in report["files"]] == [[12, 40]] * 3
    cli = run_json("CHROMATAG_VERIFY", "--json", "--set", folder / "run.json", *files)
    assert report["set"] == cli["set"]
    for mine, theirs in zip(report["files"], cli["files"], strict=True):
        assert mine.pop("seconds") > 0 and theirs.pop("seconds") > 0
        assert mine == theirs


def test_verify_simulates(sheets):
    folder, _ = sheets
    report = chromatag.verify(folder / "out" / "sheet.png", "clean")
    assert report["ok"]
    sims = [s for t in report["files"][0]["tags"] for s in t["simulations"]]
    assert sims and all(s["preset"] == "clean" and s["decoded"] for s in sims)


def test_verify_reports_an_unreadable_file(sheets, tmp_path):
    folder, _ = sheets
    junk = tmp_path / "junk.png"
    junk.write_bytes(b"not a png")
    report = chromatag.verify([folder / "out" / "sheet.svg", junk])
    assert not report["ok"]
    good, bad = report["files"]
    assert good["ok"] and not bad["readable"] and not bad["ok"] and "junk.png" in bad["error"]


@pytest.mark.parametrize("arguments,error,text", [
    (dict(paths=[]), ValueError, "no file to verify"),
    (dict(simulate="sunset"), ValueError, "simulate: unknown simulation preset 'sunset'"),
    (dict(dpi=20), ValueError, "dpi"),
    (dict(seed=-1), ValueError, "seed"),
    (dict(max_hamming=5), ValueError, "max_hamming"),
    (dict(set="/nonexistent/run.json"), RuntimeError, "set: /nonexistent/run.json"),
])
def test_verify_bad_input_raises(sheets, arguments, error, text):
    folder, _ = sheets
    with pytest.raises(error, match=text):
        chromatag.verify(**({"paths": [folder / "out" / "sheet.svg"]} | arguments))


def test_verify_names_its_keyword_for_a_run_manifest(sheets, tmp_path):
    """A file's manifest given as the set's: the hint is in Python's terms."""
    folder, _ = sheets
    one_file = json.loads((folder / "run.json").read_text())
    one_file.pop("formats")
    (tmp_path / "page.json").write_text(json.dumps(one_file))
    with pytest.raises(RuntimeError, match=r"not of a run \(generate\(manifest=\.\.\.\) writes a run's\)$"):
        chromatag.verify(folder / "out" / "sheet.svg", set=tmp_path / "page.json")


@pytest.mark.parametrize("arguments,text", [
    (dict(ids="12,12"), "listed twice; pass allow_copies=True"),
    (dict(family="tag99h1"), "unknown family 'tag99h1'"),
    (dict(ids="99999"), "99999"),
    (dict(size="3"), "no unit"),
    (dict(formats="png,gif"), "gif"),
    (dict(dpi=10), "dpi"),
    (dict(ink_limit="500%"), "ink limit"),
    (dict(mode="colour"), "mode"),
    (dict(orientation="sideways"), "orientation"),
    (dict(ids="5:9", mode="april"), "mode='chroma'"),
])
def test_generate_bad_input_raises_and_writes_nothing(tmp_path, arguments, text):
    out = tmp_path / "out"
    with pytest.raises(ValueError, match=text):
        chromatag.generate(**({"out": out, "manifest": tmp_path / "run.json"} | arguments))
    assert list(tmp_path.iterdir()) == []


def test_generate_ids_none_is_refused_not_the_default(tmp_path):
    with pytest.raises(TypeError, match=r"ids must be a string such as '12,40' \(leave it out for the default\), not None"):
        chromatag.generate(ids=None, out=tmp_path / "out")
    with pytest.raises(TypeError, match="not 12"):
        chromatag.generate(ids=12, out=tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_generate_board_writes_what_the_program_writes(tmp_path):
    made = chromatag.generate(board="3x2", size="25mm", first_id=7, out=tmp_path / "py", formats=["svg", "png"], dpi=150)
    names = sorted(pathlib.Path(f).name for f in made["files"])
    assert names == ["board.json", "board.png", "board.svg", "board.yml"]
    assert made["board"]["cols"] == 3 and made["board"]["rows"] == 2 and made["board"]["spacing"] == 0.3
    assert [(t["a"], t["b"]) for t in made["pages"][0]["tags"]] == [(i, i) for i in range(7, 13)]
    run("CHROMATAG_GEN", "--board", "3x2", "--size", "25mm", "--first-id", "7", "--format", "svg,png", "--dpi", "150",
        "--out", tmp_path / "cli", "-q")
    for name in names:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


@pytest.mark.parametrize("arguments,text", [
    (dict(board="4"), "bad board '4'"),
    (dict(board="2x2", ids="1,2,3"), "holds 4 tags, but 3 are listed"),
    (dict(board="2x2", ids="0-3", first_id=0), "by ids or by first_id, not both"),
    (dict(board="2x2", spacing=0.1), "board spacing 0.1 is out of range"),
    (dict(board="4x6", first_id=580), "first id 580: a 4x6 board needs codes 580-603"),
    (dict(board="4x6", size="4cm"), "does not fit on A4: it is 16 mm too wide and 57 mm too tall.*fewer tags"),
    (dict(spacing=0.4), "spacing is for boards"),
    (dict(first_id=3), "first_id is for boards"),
])
def test_generate_bad_board_raises_and_writes_nothing(tmp_path, arguments, text):
    with pytest.raises(ValueError, match=text):
        chromatag.generate(**({"out": tmp_path / "out"} | arguments))
    assert list(tmp_path.iterdir()) == []


def test_generate_unknown_family_is_the_librarys_message(tmp_path):
    with pytest.raises(ValueError) as from_module:
        chromatag.generate(family="tag99h1", out=tmp_path / "out")
    with pytest.raises(ValueError) as from_detector:
        chromatag.Detector("tag99h1")
    assert str(from_module.value) == str(from_detector.value)
    cli = run("CHROMATAG_GEN", "--family", "tag99h1", "--out", tmp_path / "cli", expect=2).stderr
    assert cli.strip() == f"chromatag-gen: error: {from_module.value}"
    assert list(tmp_path.iterdir()) == []


def test_generate_refuses_to_replace_unless_forced(tmp_path):
    first = chromatag.generate("7", out=tmp_path, formats=["svg"], per_tag=True)
    (path,) = first["files"]
    assert pathlib.Path(path).name == "tag36h11-7.svg"
    before = pathlib.Path(path).read_bytes()
    with pytest.raises(FileExistsError, match="force=True"):
        chromatag.generate("7", out=tmp_path, formats=["svg"], per_tag=True)
    again = chromatag.generate("7", out=tmp_path, formats=["svg"], per_tag=True, force=True)
    assert again["files"] == [path] and pathlib.Path(path).read_bytes() == before


def test_generate_type_errors():
    with pytest.raises(TypeError, match="formats"):
        chromatag.generate(formats=3)
    with pytest.raises(TypeError, match="threads"):
        chromatag.generate(threads=1.5)


def test_several_families_in_one_detector():
    """'tag36h11 tag25h9' (or with a comma): one detector, both families' tags, each named."""
    both = chromatag.Detector("tag36h11 tag25h9")
    assert both.families == ["tag36h11", "tag25h9"] and both.family == "tag36h11"
    assert chromatag.Detector("tag36h11,tag25h9").families == ["tag36h11", "tag25h9"]
    with pytest.raises(ValueError, match="unknown family 'nope'"):
        chromatag.Detector("tag36h11,nope")
    with pytest.raises(ValueError, match="tag36h11 is given twice"):
        chromatag.Detector("tag36h11 tag36h11")
    with pytest.raises(ValueError, match="at least one family"):
        chromatag.Detector(" , ")
