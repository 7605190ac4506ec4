#pragma once
// What the module's parts share: each binds one stage, and they convert
// Python arguments alike.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/track.hpp"

namespace chromatag::python {

namespace py = pybind11;

// One Detector per Python object. Its engines are its own, so calls on one
// object take turns; separate objects run side by side.
struct PyDetector {
    std::unique_ptr<Detector> detector;
    std::mutex mutex;
    DetectStats stats;  // of the last call
};

// A Tracker over a PyDetector, which it keeps alive (`owner`).
struct PyTracker {
    py::object owner;
    PyDetector* detector = nullptr;
    std::unique_ptr<Tracker> tracker;
    std::optional<Searched> searched;  // the last frame's
};

// The tracker's next frame: the GIL released, the detector's turn taken.
std::vector<Detection> track(PyTracker& tracker, const cv::Mat& frame);

// A frame from Python as the detector takes it (detect.cpp): a cv::Mat over
// the array's memory when its rows are whole runs of pixels, else over
// `keep`, a C-contiguous copy; TypeError or ValueError naming what was
// expected.
cv::Mat frame_mat(py::handle frame, bool chroma, py::array& keep);

void bind_board(py::module_& m);
void bind_calibrate(py::module_& m);  // after bind_board, bind_camera and bind_detect: it uses their types
void bind_camera(py::module_& m);
void bind_detect(py::module_& m);
void bind_frames(py::module_& m);
void bind_generate(py::module_& m);
void bind_simulate(py::module_& m);   // after bind_camera
void bind_verify(py::module_& m);

// Library text as a Python str: a message may quote a broken file's bytes,
// which become U+FFFD rather than a UnicodeDecodeError.
py::str text(const std::string& s);

// A comma list given as one str ("pdf,svg") or as a sequence of str; `what`
// names the argument in the TypeError for anything else.
std::vector<std::string> string_list(py::handle value, const char* what);

// A whole number from Python (int or anything with __index__, never bool),
// within [lo, hi]; else TypeError or ValueError naming `what`.
long long whole_number(py::handle value, const char* what, long long lo, long long hi);

// A finite number (int or float, never bool); else TypeError or ValueError naming `what`.
double finite_number(py::handle value, const char* what);

// numpy, both ways (arrays.cpp). Out: float64 copies of the library's
// numbers, shaped `shape`.
py::array_t<double> float64_array(const double* values, std::vector<py::ssize_t> shape);
// An 8-bit frame as a numpy array that owns the cv::Mat's pixels (no copy):
// (H, W) or (H, W, channels).
py::array image_array(const cv::Mat& frame);

// In: `value` (a numpy array, or anything numpy.asarray takes) as a
// C-ordered float64 array; TypeError naming `what` when it is not numbers,
// ValueError when any is not finite.
py::array_t<double, py::array::c_style> float64_input(py::handle value, const char* what);
// "(2, 3)", for messages.
std::string shape_text(const py::array& a);
// Three finite numbers: shape (3,), (3, 1) or (1, 3), as cv2 gives a
// vector; else ValueError naming `what`.
cv::Vec3d vec3_input(py::handle value, const char* what);
// (width, height): two whole numbers from `lo` to `hi`; else TypeError or
// ValueError naming `what`.
cv::Size size_input(py::handle value, const char* what, int lo, int hi);
// The pixels of an 8-bit BGR image, (H, W, 3) uint8, as a cv::Mat over the
// array's memory when its rows are contiguous; else `keep` takes a
// C-contiguous copy. TypeError or ValueError naming `what` for anything else.
cv::Mat bgr_input(py::handle value, const char* what, py::array& keep);

}  // namespace chromatag::python
