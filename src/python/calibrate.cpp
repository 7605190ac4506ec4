// A board's pose and a camera's calibration, as calibrate.hpp has them:
// match_board, estimate_board_pose, calibrate_camera, camera_yaml.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "bindings.hpp"
#include "chromatag/board.hpp"
#include "chromatag/calibrate.hpp"

namespace chromatag::python {
namespace {

template <typename Point>
py::array_t<double> points_array(const std::vector<Point>& points, int dims) {
    std::vector<double> v;
    v.reserve(points.size() * static_cast<std::size_t>(dims));
    for (const Point& p : points) {
        v.push_back(p.x), v.push_back(p.y);
        if constexpr (requires { p.z; }) v.push_back(p.z);
    }
    return float64_array(v.data(), {static_cast<py::ssize_t>(points.size()), dims});
}

std::string number(double v, const char* format) {
    char buf[48];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string vec_text(const cv::Vec3d& v) {
    return "(" + number(v[0], "%.4f") + ", " + number(v[1], "%.4f") + ", " + number(v[2], "%.4f") + ")";
}

Calibration calibrate(const std::vector<BoardView>& views, py::handle image_size, py::handle min_tags, py::handle min_views,
                      bool fix_k3, bool zero_tangent, bool fix_aspect_ratio, bool fix_principal_point, bool rational, py::handle flags) {
    CalibrationOptions o;
    // chromatag-calibrate's ranges for --min-tags and --min-frames.
    o.min_tags = static_cast<int>(whole_number(min_tags, "min_tags", 1, kMaxBoardSide * kMaxBoardSide));
    o.min_views = static_cast<int>(whole_number(min_views, "min_views", 3, 1000000));
    o.flags = static_cast<int>(whole_number(flags, "flags", 0, 1 << 30)) | (fix_k3 ? cv::CALIB_FIX_K3 : 0) |
              (zero_tangent ? cv::CALIB_ZERO_TANGENT_DIST : 0) | (fix_aspect_ratio ? cv::CALIB_FIX_ASPECT_RATIO : 0) |
              (fix_principal_point ? cv::CALIB_FIX_PRINCIPAL_POINT : 0) | (rational ? cv::CALIB_RATIONAL_MODEL : 0);
    const cv::Size size = size_input(image_size, "image_size", 1, 1000000);
    py::gil_scoped_release release;
    return calibrate_camera(views, size, o);
}

// CalibrationError(ValueError) with the counts, for a caller that retries
// with other options.
void bind_calibration_error(py::module_& m) {
    // Never destroyed: the translator may run until the interpreter ends.
    static auto* error = new py::exception<CalibrationError>(m, "CalibrationError", PyExc_ValueError);
    error->doc() = "Too few usable views for calibrate_camera(): usable, total and needed say how many.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const CalibrationError& e) {
            py::object instance = py::handle(error->ptr())(text(e.what()));
            instance.attr("usable") = e.usable();
            instance.attr("total") = e.total();
            instance.attr("needed") = e.needed();
            PyErr_SetObject(error->ptr(), instance.ptr());
        }
    });
}

}  // namespace

void bind_calibrate(py::module_& m) {
    py::class_<BoardView>(m, "BoardView",
                          "A frame's detections matched to a board (match_board()): the tags used and their corners paired\n"
                          "with the board's.")
        .def_readonly("tags", &BoardView::tags, "index into Board.tags of each tag used, in detection order")
        .def_property_readonly("tag_count", &BoardView::tag_count)
        .def_property_readonly(
            "object_points", [](const BoardView& v) { return points_array(v.object_points, 3); },
            "numpy float64 (4 * tag_count, 3): the corners in the board's frame, metres (four a tag)")
        .def_property_readonly(
            "image_points", [](const BoardView& v) { return points_array(v.image_points, 2); },
            "numpy float64 (4 * tag_count, 2): the same corners in the frame, pixels, OpenCV's convention (for\n"
            "cv2.solvePnP and cv2.calibrateCamera as they are)")
        .def_readonly("not_on_board", &BoardView::not_on_board, "detections whose code A is none of the board's")
        .def_readonly("code_b_mismatch", &BoardView::code_b_mismatch, "code A on the board, code B read and not the board's: not used")
        .def_readonly("repeated", &BoardView::repeated, "detections of a board tag seen more than once in the frame: none used")
        .def("__repr__", [](const BoardView& v) {
            return "BoardView(tag_count=" + std::to_string(v.tag_count()) + ", not_on_board=" + std::to_string(v.not_on_board) +
                   ", code_b_mismatch=" + std::to_string(v.code_b_mismatch) + ", repeated=" + std::to_string(v.repeated) + ")";
        });

    py::class_<BoardPose>(m, "BoardPose",
                          "The board frame's pose in the camera's: x_camera = R @ x_board + tvec (estimate_board_pose()).")
        .def_property_readonly("rvec", [](const BoardPose& p) { return float64_array(p.rvec.val, {3}); },
                               "Rodrigues vector, numpy float64 (3,)")
        .def_property_readonly("tvec", [](const BoardPose& p) { return float64_array(p.tvec.val, {3}); },
                               "translation, metres, numpy float64 (3,)")
        .def_property_readonly("R", [](const BoardPose& p) { return float64_array(p.R.val, {3, 3}); }, "rotation, numpy float64 (3, 3)")
        .def_property_readonly("distance_m", &BoardPose::distance_m, "|tvec|: the board's origin from the camera, metres")
        .def_readonly("rms_px", &BoardPose::rms_px, "reprojection error over the corners used, pixels")
        .def_readonly("tags", &BoardPose::tags, "the tags the pose is from")
        .def("__repr__", [](const BoardPose& p) {
            return "BoardPose(tvec=" + vec_text(p.tvec) + ", rvec=" + vec_text(p.rvec) + ", rms_px=" + number(p.rms_px, "%.3f") +
                   ", tags=" + std::to_string(p.tags) + ")";
        });

    m.def("match_board", &match_board, py::arg("board"), py::arg("detections"),
          "match_board(board, detections) -> BoardView\n\n"
          "Matches a frame's detections (Detector.detect()'s list) to the board's tags by code A; a code B read must be\n"
          "the board's too, and a board tag detected twice is ambiguous, neither used (docs/calibration.md).");
    m.def("estimate_board_pose", &estimate_board_pose, py::arg("view"), py::arg("camera"),
          "estimate_board_pose(view, camera) -> BoardPose or None\n\n"
          "The board's pose from every corner of a BoardView, as chromatag-detect --board --camera reports it:\n"
          "cv2.solvePnP (IPPE; SQPNP, then the iterative solver, should it fail) refined by Levenberg-Marquardt, with the\n"
          "camera's distortion. None when the view has no tags or no solver succeeds.");

    py::class_<CalibrationView>(m, "CalibrationView", "One view given to calibrate_camera(): whether it was used, and how it fitted.")
        .def_readonly("tags", &CalibrationView::tags)
        .def_readonly("used", &CalibrationView::used)
        .def_property_readonly(
            "skipped", [](const CalibrationView& v) -> py::object { return v.used ? py::object(py::none()) : py::object(text(v.skipped)); },
            "why it was not used, or None")
        .def_property_readonly(
            "rms_px", [](const CalibrationView& v) -> py::object { return v.used ? py::object(py::float_(v.rms_px)) : py::object(py::none()); },
            "its corners' reprojection error under the calibration, pixels; None when not used")
        .def_property_readonly(
            "rvec", [](const CalibrationView& v) -> py::object { return v.used ? py::object(float64_array(v.rvec.val, {3})) : py::object(py::none()); },
            "the board's pose in it (as BoardPose.rvec); None when not used")
        .def_property_readonly(
            "tvec", [](const CalibrationView& v) -> py::object { return v.used ? py::object(float64_array(v.tvec.val, {3})) : py::object(py::none()); },
            "metres; None when not used")
        .def("__repr__", [](const CalibrationView& v) {
            return "CalibrationView(tags=" + std::to_string(v.tags) + (v.used ? ", rms_px=" + number(v.rms_px, "%.3f") : ", skipped='" + v.skipped + "'") + ")";
        });

    py::class_<Calibration>(m, "Calibration", "calibrate_camera()'s result.")
        .def_readonly("camera", &Calibration::camera, "the Camera: matrix, distortion, the frames' size")
        .def_readonly("rms_px", &Calibration::rms_px, "cv2.calibrateCamera's RMS reprojection error over every corner used, pixels")
        .def_readonly("flags", &Calibration::flags, "the cv2.CALIB_* flags it ran with")
        .def_readonly("views", &Calibration::views, "list of CalibrationView, one a view given, in order")
        .def_property_readonly("used_views", &Calibration::used_views)
        .def("__repr__", [](const Calibration& c) {
            return "Calibration(rms_px=" + number(c.rms_px, "%.4f") + ", used_views=" + std::to_string(c.used_views()) + " of " +
                   std::to_string(c.views.size()) + ", camera=" + py::repr(py::cast(c.camera)).cast<std::string>() + ")";
        });

    bind_calibration_error(m);
    m.def("calibrate_camera", &calibrate, py::arg("views"), py::arg("image_size"), py::kw_only(),
          py::arg("min_tags") = kMinCalibrationTags, py::arg("min_views") = kMinCalibrationViews, py::arg("fix_k3") = false,
          py::arg("zero_tangent") = false, py::arg("fix_aspect_ratio") = false, py::arg("fix_principal_point") = false,
          py::arg("rational") = false, py::arg("flags") = 0,
          "calibrate_camera(views, image_size, *, min_tags=4, min_views=4, fix_k3=False, zero_tangent=False,\n"
          "                 fix_aspect_ratio=False, fix_principal_point=False, rational=False, flags=0) -> Calibration\n\n"
          "cv2.calibrateCamera on the BoardViews (match_board()'s) with at least min_tags tags, as chromatag-calibrate\n"
          "runs it: image_size (width, height) of the frames; the booleans are its --fix-k3, --zero-tangent,\n"
          "--fix-aspect-ratio, --fix-principal-point and --rational, and flags any other cv2.CALIB_* values, OR-ed in.\n"
          "Too few usable views raise CalibrationError (a ValueError); bad arguments ValueError or TypeError naming them.\n"
          "The GIL is released while OpenCV solves.");
    m.def(
        "camera_yaml",
        [](const Calibration& c, const Board& board, const std::optional<std::string>& calibration_time) {
            return camera_yaml(c, board, calibration_time.value_or(""));
        },
        py::arg("calibration"), py::arg("board"), py::kw_only(), py::arg("calibration_time") = py::none(),
        "camera_yaml(calibration, board, *, calibration_time=None) -> str\n\n"
        "The camera file chromatag-calibrate -o writes (OpenCV's calibration sample's YAML, docs/calibration.md), the\n"
        "same bytes for the same calibration; calibration_time (a str) goes first when given. read_camera() reads it.");
}

}  // namespace chromatag::python
