"""Boards, board poses, calibration and simulated views against the programs.

One scene for all: a 3x4 board generated as chromatag-gen --board writes it,
seen through a known camera (with distortion) at known poses, the views
rendered by ViewRenderer and written as files; chromatag-calibrate and
chromatag-detect --board --camera read those files, the module the same
frames.
"""
import json
import pathlib

import numpy as np
import pytest

import chromatag
from programs import run, run_json, write_ppm

TRUTH = dict(matrix=[[700.0, 0.0, 401.5], [0.0, 705.0, 298.25], [0.0, 0.0, 1.0]],
             distortion=[-0.12, 0.05, 0.0008, -0.0005, 0.0], image_size=(800, 600))
PX_PER_MM = 4.0  # 101.6 dpi: a 30 mm tag36h11 tag's cells (3.75 mm) are 15 pixels, as the PNG needs them whole
# The board turned by (rx, ry, rz) degrees about its centre, which is
# `distance` metres ahead and moved by (dx, dy) metres.
PLACEMENTS = [
    (0, 0, 0, 0.36, 0, 0), (28, 0, 0, 0.38, 0, 0), (-25, 5, 5, 0.38, 0, 0), (0, 30, 0, 0.38, 0, 0),
    (5, -30, -5, 0.38, 0, 0), (20, 20, 10, 0.40, 0.05, 0.03), (-20, 22, -10, 0.40, -0.05, -0.03),
    (18, -22, 85, 0.40, 0.04, -0.03), (-15, -25, 80, 0.40, -0.04, 0.03),
]


def rodrigues(rvec):
    """The rotation matrix of a Rodrigues vector."""
    rvec = np.asarray(rvec, float)
    angle = np.linalg.norm(rvec)
    if angle == 0:
        return np.eye(3)
    k = rvec / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def rotation_vector(R):
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    if angle < 1e-12:
        return np.zeros(3)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2 * np.sin(angle))
    return axis * angle


def euler(rx, ry, rz):
    x, y, z = np.radians([rx, ry, rz])
    Rx = np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])
    Ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    Rz = np.array([[np.cos(z), -np.sin(z), 0], [np.sin(z), np.cos(z), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def project(points, R, t, camera):
    """OpenCV's projection with k1 k2 p1 p2 k3, as cv2.projectPoints does it."""
    p = np.asarray(points, float) @ R.T + t
    x, y = p[:, 0] / p[:, 2], p[:, 1] / p[:, 2]
    k1, k2, p1, p2, k3 = camera.distortion
    r2 = x * x + y * y
    radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 ** 3
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return np.column_stack([camera.fx * xd + camera.cx, camera.fy * yd + camera.cy])


def rotation_error_deg(R, truth):
    return np.degrees(np.arccos(np.clip((np.trace(R.T @ truth) - 1) / 2, -1, 1)))


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    """The board, its print, the true camera and poses, the views and their files."""
    folder = tmp_path_factory.mktemp("scene")
    made = chromatag.generate(board="3x4", size="3cm", first_id=0, formats=["png"], dpi=25.4 * PX_PER_MM, out=folder)
    board = chromatag.read_board(folder / "board.json")
    _, page = next(chromatag.frames(folder / "board.png"))
    assert page.shape == (round(made["paper"]["height_mm"] * PX_PER_MM), round(made["paper"]["width_mm"] * PX_PER_MM), 3)
    origin = np.array([*made["board"]["origin_mm"], 0]) / 1000  # the board's frame in the page's
    camera = chromatag.Camera(**TRUTH)
    renderer = chromatag.ViewRenderer(camera, supersample=2)
    centre = np.array([*board.size_m, 0]) / 2
    poses, views = [], folder / "views"
    views.mkdir()
    for i, (rx, ry, rz, distance, dx, dy) in enumerate(PLACEMENTS):
        R = euler(rx, ry, rz)
        t = np.array([dx, dy, distance]) - R @ centre  # x_camera = R x_board + t
        frame = renderer.render(page, PX_PER_MM, rotation_vector(R), t - R @ origin, seed=i, blur_sigma_px=0.6, noise=0.004)
        write_ppm(views / f"view-{i:02}.ppm", frame)
        poses.append((R, t))
    return dict(folder=folder, board=board, page=page, origin=origin, camera=camera, renderer=renderer, poses=poses,
                views=views)


@pytest.fixture(scope="module")
def matched(scene):
    """Every view's frame, detected and matched to the board as chromatag-calibrate does."""
    detector = chromatag.Detector(scene["board"].family)
    out = []
    for name, frame in chromatag.frames(scene["views"]):
        out.append((name, frame, chromatag.match_board(scene["board"], detector.detect(frame))))
    return out


@pytest.fixture(scope="module")
def calibrated(scene, matched):
    """The program's camera file and report, and the module's calibration, of the same frames."""
    camera_file = scene["folder"] / "camera.yml"
    # One round: the module's calibrate_camera is one calibration of the views it is given.
    report = run_json("CHROMATAG_CALIBRATE", "--board", scene["folder"] / "board.json", scene["views"], "-o", camera_file,
                      "--json", "--rounds", 1)
    calibration = chromatag.calibrate_camera([v for _, _, v in matched], matched[0][1].shape[1::-1])
    return camera_file, report, calibration


# --- boards -----------------------------------------------------------------


def test_board_read_and_written_as_the_generator_writes_it(scene):
    board, folder = scene["board"], scene["folder"]
    assert (board.family, board.cols, board.rows, len(board)) == ("tag36h11", 3, 4, 12)
    assert board.tag_size_m == 0.03 and board.spacing == 0.3
    assert board.pitch_m == pytest.approx(0.039, abs=1e-12)
    assert board.size_m == pytest.approx((3 * 0.03 + 2 * 0.009, 4 * 0.03 + 3 * 0.009), abs=1e-12)
    assert chromatag.board_json(board) == (folder / "board.json").read_text()
    assert chromatag.board_yaml(board) == (folder / "board.yml").read_text()
    from_yaml = chromatag.read_board(folder / "board.yml")
    assert chromatag.board_json(from_yaml) == chromatag.board_json(board)
    parsed = chromatag.parse_board((folder / "board.json").read_text())
    np.testing.assert_array_equal(parsed.corners, board.corners)


def test_board_tags_and_corners(scene):
    board = scene["board"]
    assert [(t.a, t.b, t.col, t.row) for t in board.tags] == [(i, i, i % 3, i // 3) for i in range(12)]
    assert board.corners.shape == (12, 4, 3) and board.corners.dtype == np.float64
    # Tag 4 (column 1, row 1): bottom-left, bottom-right, top-right, top-left.
    x, y, s = 0.039, 0.039, 0.03
    np.testing.assert_allclose(board.tags[4].corners, [[x, y + s, 0], [x + s, y + s, 0], [x + s, y, 0], [x, y, 0]], atol=1e-12)
    np.testing.assert_array_equal(board.find(4).corners, board.corners[4])
    assert board.find(4).col == 1 and board.find(99) is None
    assert repr(board) == "Board(family='tag36h11', grid='3x4', tag_size_m=0.03, spacing=0.3)"


def test_make_board_is_the_generators(scene, tmp_path):
    made = chromatag.make_board("3x4", tag_size_m=0.03, first_id=0)
    assert chromatag.board_json(made) == (scene["folder"] / "board.json").read_text()
    other = chromatag.make_board("2x2", tag_size_m=0.05, ids="7,9:3,11,20", spacing=0.5)
    assert [(t.a, t.b) for t in other.tags] == [(7, 7), (9, 3), (11, 11), (20, 20)]
    assert other.pitch_m == pytest.approx(0.075)
    run("CHROMATAG_GEN", "--board", "2x2", "--size", "5cm", "--ids", "7,9:3,11,20", "--spacing", "0.5", "--format", "svg",
        "--out", tmp_path, "-q")
    assert chromatag.board_json(other) == (tmp_path / "board.json").read_text()


@pytest.mark.parametrize("arguments,error,text", [
    (dict(grid="4"), ValueError, "bad board '4'"),
    (dict(tag_size_m=0), ValueError, "tag_size_m must be positive"),
    (dict(tag_size_m="3cm"), TypeError, "tag_size_m must be a number"),
    (dict(ids="1,2,3"), ValueError, "holds 4 tags, but 3 are listed"),
    (dict(ids="1,1:2,3,4"), ValueError, "code 1 is on code A of two tags"),
    (dict(ids="0-3", first_id=0), ValueError, "by ids or by first_id, not both"),
    (dict(first_id=585), ValueError, "first_id 585: a 2x2 board needs codes 585-588, but tag36h11 has 0-586"),
    (dict(spacing=0.1), ValueError, "board spacing 0.1 is out of range"),
    (dict(family="tag99h1"), ValueError, "unknown family 'tag99h1'"),
])
def test_make_board_bad_input_raises_naming_it(arguments, error, text):
    with pytest.raises(error, match=text):
        chromatag.make_board(**({"grid": "2x2", "tag_size_m": 0.03} | arguments))


def test_board_that_cannot_be_read_raises_naming_it(scene, tmp_path):
    with pytest.raises(RuntimeError, match="no-such-board.json: no such file"):
        chromatag.read_board(tmp_path / "no-such-board.json")
    description = json.loads((scene["folder"] / "board.json").read_text())
    description["tag_size"] = -1
    with pytest.raises(RuntimeError, match="^mine.json: .*tag_size"):
        chromatag.parse_board(json.dumps(description), "mine.json")
    description = json.loads((scene["folder"] / "board.json").read_text())
    description["family"] = "tag99h1"
    with pytest.raises(ValueError, match="unknown family 'tag99h1'"):
        chromatag.parse_board(json.dumps(description))


# --- cameras ---------------------------------------------------------------


def test_camera_holds_what_it_is_given():
    camera = chromatag.Camera(**TRUTH)
    assert camera.matrix.shape == (3, 3) and camera.matrix.dtype == np.float64
    np.testing.assert_array_equal(camera.matrix, TRUTH["matrix"])
    np.testing.assert_array_equal(camera.distortion, TRUTH["distortion"])
    assert camera.image_size == (800, 600)
    assert (camera.fx, camera.fy, camera.cx, camera.cy) == (700, 705, 401.5, 298.25)
    camera.matrix[0, 0] = 1  # a copy
    assert camera.fx == 700
    # cv2's shapes: distortion (1, 5), a float32 matrix.
    same = chromatag.Camera(np.array(TRUTH["matrix"], np.float32), np.array([TRUTH["distortion"]]), image_size=[800, 600])
    assert same == camera and same != chromatag.Camera(TRUTH["matrix"])
    pinhole = chromatag.Camera.pinhole(700, 705, 401.5, 298.25)
    assert pinhole == chromatag.Camera(TRUTH["matrix"]) and pinhole.image_size is None and pinhole.distortion.shape == (0,)
    assert repr(camera) == ("Camera(fx=700, fy=705, cx=401.5, cy=298.25, distortion=[-0.12, 0.05, 0.0008, -0.0005, 0], "
                            "image_size=(800, 600))")


@pytest.mark.parametrize("arguments,error,text", [
    (dict(matrix=np.eye(2)), ValueError, r"matrix must be 3x3.*got shape \(2, 2\)"),
    (dict(matrix=np.ones(9)), ValueError, r"matrix must be 3x3.*got shape \(9,\)"),
    (dict(matrix="eye"), TypeError, "matrix must be an array of numbers, not str"),
    (dict(matrix=[[700, 0, 400], [0, 700, float("nan")], [0, 0, 1]]), ValueError, "matrix must hold finite numbers"),
    (dict(matrix=[[0.5, 0, 400], [0, 700, 300], [0, 0, 1]]), ValueError, "focal lengths fx and fy"),
    (dict(matrix=[[700, 1, 400], [0, 700, 300], [0, 0, 1]]), ValueError, r"\[fx 0 cx; 0 fy cy; 0 0 1\]"),
    (dict(distortion=[0.1, 0.2, 0.3]), ValueError, "distortion must have 0, 4, 5, 8, 12 or 14 coefficients.*not 3"),
    (dict(distortion=np.zeros((2, 5))), ValueError, r"distortion must be a list of coefficients.*\(2, 5\)"),
    (dict(distortion=[0.1, 0, 0, float("inf")]), ValueError, "distortion must hold finite numbers"),
    (dict(image_size=(800,)), TypeError, "image_size must be \\(width, height\\)"),
    (dict(image_size=(800, -1)), ValueError, "image_size height must be from 0"),
    (dict(image_size=(800, 0)), ValueError, r"image_size must be \(width, height\), both positive, or None.*\(800, 0\)"),
])
def test_bad_camera_raises_naming_the_argument(arguments, error, text):
    with pytest.raises(error, match=text):
        chromatag.Camera(**({"matrix": TRUTH["matrix"]} | arguments))


# --- simulated views ---------------------------------------------------------


def test_views_land_where_the_camera_puts_them(scene, matched):
    """Each tag's corners, found in a rendered view, lie where OpenCV's model projects the board's."""
    camera, board = scene["camera"], scene["board"]
    for (R, t), (name, frame, view) in zip(scene["poses"], matched, strict=True):
        assert frame.shape == (600, 800, 3)
        assert view.tag_count == 12 and view.not_on_board == 0 and view.repeated == 0, name
        assert view.object_points.shape == (48, 3) and view.image_points.shape == (48, 2)
        np.testing.assert_allclose(view.object_points, board.corners[view.tags].reshape(-1, 3), atol=1e-7)
        offset = view.image_points - project(view.object_points, R, t, camera)
        assert np.linalg.norm(offset, axis=1).max() < 0.4, name  # measured: under 0.3
        assert np.linalg.norm(offset.mean(axis=0)) < 0.05, name  # no bias (measured: 0.01): one pixel convention


def test_simulate_view_is_one_renderer_view(scene):
    R, t = scene["poses"][3]
    camera, page, origin = scene["camera"], scene["page"], scene["origin"]
    rvec, tvec = rotation_vector(R), (t - R @ origin).reshape(3, 1)  # a column, as cv2 gives it
    one = chromatag.simulate_view(page, PX_PER_MM, camera, rvec, tvec, seed=5, noise=0.01)
    assert one.shape == (600, 800, 3) and one.dtype == np.uint8 and one.flags.c_contiguous
    renderer = chromatag.ViewRenderer(camera)
    assert renderer.supersample == 3 and renderer.camera == camera
    arguments = (page, PX_PER_MM, rvec, tvec)
    np.testing.assert_array_equal(one, renderer.render(*arguments, seed=5, noise=0.01))
    other = renderer.render(*arguments, seed=6, noise=0.01)
    assert np.abs(other.astype(int) - one).max() > 0  # the seed draws the noise
    # The camera's own stages: under tungsten without white balance, paper is orange.
    warm = renderer.render(*arguments, illuminant="A", white_balance=False)
    paper = project([[-0.02, scene["board"].size_m[1] / 2, 0]], R, t, camera)[0].round().astype(int)  # left of the board
    blue, green, red = warm[paper[1], paper[0]].astype(int)
    assert red > green > blue


@pytest.mark.parametrize("arguments,error,text", [
    (dict(print=np.zeros((10, 10, 3), np.float32)), ValueError, r"print must be a numpy uint8 array.*float32 array of shape \(10, 10, 3\)"),
    (dict(print=np.zeros((10, 10), np.uint8)), ValueError, r"print must be a numpy uint8 array of shape \(H, W, 3\)"),
    (dict(print=[[0, 0, 0]]), TypeError, "print must be a numpy uint8 array.*not list"),
    (dict(rvec=[0, 0]), ValueError, r"rvec must be 3 numbers.*got shape \(2,\)"),
    (dict(tvec=[0, 0, float("nan")]), ValueError, "tvec must hold finite numbers"),
    (dict(px_per_mm="4"), TypeError, "px_per_mm must be a number"),
    (dict(px_per_mm=0), ValueError, "px_per_mm"),
    (dict(seed=-1), ValueError, "seed"),
    (dict(jpeg_quality=101), ValueError, "jpeg_quality"),
    (dict(blur_sigma_px=60), ValueError, "blur"),
    (dict(illuminant="D50"), ValueError, "illuminant must be 'D65', 'A' or 'F11'"),
    (dict(camera=chromatag.Camera(TRUTH["matrix"])), ValueError, "camera: a view needs the camera's image_size"),
])
def test_bad_view_raises_naming_the_argument(arguments, error, text):
    given = dict(print=np.full((64, 64, 3), 255, np.uint8), px_per_mm=4, camera=chromatag.Camera(**TRUTH),
                 rvec=[0, 0, 0], tvec=[0, 0, 0.5])
    with pytest.raises(error, match=text):
        chromatag.simulate_view(**(given | arguments))


def test_bad_renderer_raises_naming_the_argument():
    with pytest.raises(ValueError, match="supersample must be from 1 to 8"):
        chromatag.ViewRenderer(chromatag.Camera(**TRUTH), supersample=9)
    with pytest.raises(ValueError, match="image_size"):
        chromatag.ViewRenderer(chromatag.Camera(TRUTH["matrix"]))


# --- board pose ---------------------------------------------------------------


def test_board_pose_is_the_truth(scene, matched):
    camera = scene["camera"]
    for (R, t), (name, _, view) in zip(scene["poses"], matched, strict=True):
        pose = chromatag.estimate_board_pose(view, camera)
        assert pose.tags == 12 and pose.rms_px < 0.3, name
        assert pose.R.shape == (3, 3) and pose.rvec.shape == (3,) and pose.tvec.shape == (3,)
        np.testing.assert_allclose(pose.R, rodrigues(pose.rvec), atol=1e-9)
        assert rotation_error_deg(pose.R, R) < 0.15, name  # measured: under 0.05 degrees, 0.4 mm
        assert np.linalg.norm(pose.tvec - t) < 0.001, name
        assert pose.distance_m == pytest.approx(np.linalg.norm(t), rel=0.005)


def test_board_pose_matches_the_program(scene, matched, calibrated):
    """chromatag-detect --board --camera on the views: the module's pose through the same camera file."""
    camera_file, _, _ = calibrated
    # --no-track: each view searched whole, as detect() here searches it (a
    # tracked tag's corners are refitted from its last place, within 0.01 px).
    (report,) = run_json("CHROMATAG_DETECT", "--json", "--no-track", "--board", scene["folder"] / "board.json", "--camera", camera_file,
                         scene["views"])
    camera = chromatag.read_camera(camera_file)
    # The program detects with the camera it is given: its distortion is taken off each edge.
    detector = chromatag.Detector(scene["board"].family, camera=(camera.fx, camera.fy, camera.cx, camera.cy),
                                  distortion=list(camera.distortion))
    for (name, image, _), frame in zip(matched, report["frames"], strict=True):
        view = chromatag.match_board(scene["board"], detector.detect(image))
        assert frame["frame"] == name
        reported = frame["board"]
        assert [scene["board"].tags[i].a for i in view.tags] == reported["tags"]
        assert (view.not_on_board, view.code_b_mismatch, view.repeated) == \
            (reported["not_on_board"], reported["code_b_mismatch"], reported["repeated"])
        pose = chromatag.estimate_board_pose(view, camera)
        np.testing.assert_allclose(pose.rvec, reported["pose"]["rvec"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(pose.tvec, reported["pose"]["tvec_m"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(pose.R, reported["pose"]["R"], rtol=1e-9, atol=1e-12)
        assert pose.rms_px == pytest.approx(reported["pose"]["rms_px"], rel=1e-9)
        assert pose.tags == reported["pose"]["tags"] and pose.distance_m == pytest.approx(reported["pose"]["distance_m"], rel=1e-9)


def test_no_tags_no_pose(scene):
    view = chromatag.match_board(scene["board"], [])
    assert (view.tag_count, view.tags, view.object_points.shape) == (0, [], (0, 3))
    assert chromatag.estimate_board_pose(view, scene["camera"]) is None


def test_board_tags_told_apart(scene, matched):
    """Another board's tags are not this one's; a tag seen twice is neither's."""
    _, frame, _ = matched[0]
    found = chromatag.Detector().detect(frame)
    other = chromatag.make_board("2x2", tag_size_m=0.03, ids="3,4,100,101")
    view = chromatag.match_board(other, found)
    assert view.tag_count == 2 and view.not_on_board == 10
    assert sorted(other.tags[i].a for i in view.tags) == [3, 4]
    twice = chromatag.match_board(scene["board"], found + [d for d in found if d.a.id == 5])
    assert twice.tag_count == 11 and twice.repeated == 2 and 5 not in [scene["board"].tags[i].a for i in twice.tags]


# --- calibration ------------------------------------------------------------------


def test_calibration_matches_the_program(scene, matched, calibrated):
    camera_file, report, calibration = calibrated
    camera = calibration.camera
    np.testing.assert_allclose(camera.matrix, report["camera_matrix"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(camera.distortion, report["distortion"], rtol=1e-9, atol=1e-12)
    assert camera.image_size == (report["image_width"], report["image_height"])
    assert calibration.rms_px == pytest.approx(report["rms_px"], rel=1e-9)
    assert (calibration.flags, calibration.used_views) == (report["flags"], report["frames_used"])
    for view, frame in zip(calibration.views, report["frames"], strict=True):
        assert (view.tags, view.used) == (frame["tags"], frame["used"])
        assert view.rms_px == pytest.approx(frame["rms_px"], rel=1e-9) and view.skipped is None
    # The camera file, byte for byte.
    assert chromatag.camera_yaml(calibration, scene["board"]) == camera_file.read_text()


def test_calibration_recovers_the_camera(scene, calibrated):
    _, _, calibration = calibrated
    truth, camera = scene["camera"], calibration.camera
    assert calibration.used_views == len(PLACEMENTS) and calibration.rms_px < 0.2
    assert camera.fx == pytest.approx(truth.fx, rel=0.005) and camera.fy == pytest.approx(truth.fy, rel=0.005)
    assert camera.cx == pytest.approx(truth.cx, abs=2) and camera.cy == pytest.approx(truth.cy, abs=2)
    assert camera.distortion.shape == (5,)
    assert camera.distortion[0] == pytest.approx(truth.distortion[0], abs=0.03)
    for view, (R, t) in zip(calibration.views, scene["poses"], strict=True):
        assert view.rms_px < 0.3
        assert rotation_error_deg(rodrigues(view.rvec), R) < 0.3 and np.linalg.norm(view.tvec - t) < 0.004
    assert "used_views=9 of 9" in repr(calibration)


def test_the_docs_calibration_example_runs(scene, tmp_path, monkeypatch):
    """docs/python.md's dozen lines, on the scene's files: the program's camera file."""
    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "python.md").read_text()
    section = doc[doc.index("## Calibrating a camera"):]
    code = section[section.index("```python\n") + len("```python\n"):section.index("```\n", section.index("```python"))]
    assert len(code.strip().splitlines()) <= 12
    (tmp_path / "chromatag-out").mkdir()
    (tmp_path / "chromatag-out" / "board.json").write_text((scene["folder"] / "board.json").read_text())
    (tmp_path / "shots").symlink_to(scene["views"])
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "docs/python.md", "exec"), {"print": lambda *a: None})
    program = tmp_path / "program.yml"  # its default two rounds, as the example
    run("CHROMATAG_CALIBRATE", "--board", scene["folder"] / "board.json", scene["views"], "-o", program, "-q")
    assert (tmp_path / "camera.yml").read_text() == program.read_text()


def test_camera_file_read_back(calibrated):
    camera_file, _, calibration = calibrated
    camera = chromatag.read_camera(camera_file)
    np.testing.assert_allclose(camera.matrix, calibration.camera.matrix, rtol=1e-12)
    np.testing.assert_allclose(camera.distortion, calibration.camera.distortion, rtol=1e-12, atol=1e-15)
    assert camera.image_size == calibration.camera.image_size
    assert chromatag.parse_camera(camera_file.read_text()) == camera
    stamped = chromatag.camera_yaml(calibration, chromatag.read_board(camera_file.parent / "board.json"),
                                    calibration_time="2024-06-11 10:00:00 UTC")
    assert 'calibration_time: "2024-06-11 10:00:00 UTC"' in stamped.splitlines()[2]
    assert chromatag.parse_camera(stamped) == camera


def test_camera_file_that_cannot_be_read_raises_naming_it(calibrated, tmp_path):
    camera_file, _, _ = calibrated
    with pytest.raises(RuntimeError, match="missing.yml: no such file"):
        chromatag.read_camera(tmp_path / "missing.yml")
    text = camera_file.read_text().replace("image_width: 800", "image_width: -800")
    with pytest.raises(RuntimeError, match="^cam.yml: .*image_width"):
        chromatag.parse_camera(text, "cam.yml")


def test_calibration_options_as_the_programs_flags(scene, matched):
    views = [v for _, _, v in matched]
    fixed = chromatag.calibrate_camera(views, (800, 600), fix_k3=True, zero_tangent=True, fix_aspect_ratio=True)
    report = run_json("CHROMATAG_CALIBRATE", "--board", scene["folder"] / "board.json", scene["views"], "--fix-k3",
                      "--zero-tangent", "--fix-aspect-ratio", "--json", "--rounds", 1)
    assert fixed.flags == report["flags"] == 128 + 8 + 2  # cv2.CALIB_FIX_K3, CALIB_ZERO_TANGENT_DIST, CALIB_FIX_ASPECT_RATIO
    np.testing.assert_allclose(fixed.camera.matrix, report["camera_matrix"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fixed.camera.distortion, report["distortion"], rtol=1e-9, atol=1e-12)
    assert fixed.camera.fx == fixed.camera.fy and list(fixed.camera.distortion[2:]) == [0, 0, 0]
    rational = chromatag.calibrate_camera(views, (800, 600), rational=True, flags=128)
    assert rational.flags == (1 << 14) | 128 and rational.camera.distortion.shape == (8,)


def test_too_few_views_as_the_program_says(scene, matched, tmp_path):
    few = tmp_path / "few"
    few.mkdir()
    for name, frame, _ in matched[:3]:
        write_ppm(few / pathlib.Path(name).name, frame)
    with pytest.raises(chromatag.CalibrationError) as e:
        chromatag.calibrate_camera([v for _, _, v in matched[:3]], (800, 600), min_tags=5)
    assert isinstance(e.value, ValueError)
    assert (e.value.usable, e.value.total, e.value.needed) == (3, 3, 4)
    program = run("CHROMATAG_CALIBRATE", "--board", scene["folder"] / "board.json", "--min-tags", 5, few, expect=2).stderr
    assert program.strip() == f"chromatag-calibrate: error: {e.value} (--min-frames, --min-tags)"
    # A view with too few tags is skipped, and says why.
    views = [v for _, _, v in matched[:4]] + [chromatag.match_board(scene["board"], [])]
    calibration = chromatag.calibrate_camera(views, (800, 600), min_views=3)
    skipped = calibration.views[-1]
    assert (skipped.used, skipped.skipped, skipped.rms_px, skipped.rvec) == (False, "0 of the board's tags, 4 needed", None, None)


@pytest.mark.parametrize("arguments,error,text", [
    (dict(min_tags=0), ValueError, "min_tags must be from 1 to 10000"),
    (dict(min_views=2), ValueError, "min_views must be from 3"),
    (dict(min_views=4.0), TypeError, "min_views must be an int"),
    (dict(image_size=(0, 600)), ValueError, "image_size width must be from 1"),
    (dict(image_size=800), TypeError, r"image_size must be \(width, height\)"),
    (dict(flags=-1), ValueError, "flags"),
    (dict(views=[1, 2]), TypeError, "incompatible"),
])
def test_bad_calibration_arguments_raise_naming_them(matched, arguments, error, text):
    given = dict(views=[v for _, _, v in matched], image_size=(800, 600))
    with pytest.raises(error, match=text):
        chromatag.calibrate_camera(**(given | arguments))
