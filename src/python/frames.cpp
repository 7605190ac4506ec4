// frames(): images, folders of images and videos read as chromatag-detect
// reads its inputs, each frame a numpy array over the decoded pixels; with
// a detector, each frame's detections too, a sequence tracked as the CLI
// tracks it.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/frames.hpp"
#include "chromatag/track.hpp"

namespace chromatag::python {
namespace {

struct Frames {
    std::unique_ptr<FrameSource> source;
    py::object detector;               // None, or the Detector whose detections each frame comes with
    std::optional<PyTracker> tracker;  // a sequence's, unless track=False
};

}  // namespace

void bind_frames(py::module_& m) {
    py::class_<Frames>(m, "Frames", "Frames of an image, a folder of images (in name order) or a video; see frames().")
        .def("__iter__", [](py::object self) { return self; })
        .def("__next__", [](Frames& f) {
            cv::Mat frame;
            std::string name;
            bool more = false;
            {
                py::gil_scoped_release release;
                more = f.source->next(frame, name);
            }
            if (!more) throw py::stop_iteration();
            if (frame.depth() != CV_8U) throw py::value_error(name + ": not an 8-bit image");
            if (f.detector.is_none()) return py::make_tuple(text(name), image_array(frame));
            std::vector<Detection> found;
            if (f.tracker) {
                found = track(*f.tracker, frame);
            } else {
                PyDetector& d = f.detector.cast<PyDetector&>();
                py::gil_scoped_release release;
                const std::lock_guard lock(d.mutex);
                found = d.detector->detect(frame, &d.stats);
            }
            return py::make_tuple(text(name), image_array(frame), py::cast(found));
        })
        .def_property_readonly("is_sequence", [](const Frames& f) { return f.source->is_sequence(); },
                               "True for a folder or a video, False for one image");

    m.def(
        "frames",
        [](const std::filesystem::path& path, bool grey, py::object detector, bool track) {
            Frames f;
            if (!detector.is_none()) {
                if (!py::isinstance<PyDetector>(detector))
                    throw py::type_error("detector must be a chromatag.Detector or None, not " +
                                         py::str(py::type::of(detector).attr("__name__")).cast<std::string>());
                if (grey && detector.cast<PyDetector&>().detector->options().mode == TagMode::chroma)
                    throw py::value_error("frames with grey=True are grey: a detector in mode 'chroma' needs colour frames");
            }
            {
                py::gil_scoped_release release;
                f.source = FrameSource::open(path, grey);
            }
            f.detector = detector;
            if (!detector.is_none() && track && f.source->is_sequence()) {
                PyTracker& t = f.tracker.emplace();
                t.owner = detector;
                t.detector = &detector.cast<PyDetector&>();
                t.tracker = std::make_unique<Tracker>(*t.detector->detector);
            }
            return f;
        },
        py::arg("path"), py::arg("grey") = false, py::arg("detector") = py::none(), py::arg("track") = true,
        "frames(path, grey=False, detector=None, track=True) -> iterator of (name, frame) or (name, frame, detections)\n\n"
        "Reads an image, a folder of images (in name order) or a video as chromatag-detect reads its\n"
        "inputs: each frame a numpy uint8 array, (H, W, 3) BGR, or (H, W) with grey=True (for mode\n"
        "'april'). A path that is none of these raises RuntimeError naming it. With a detector, each\n"
        "frame comes with its detections, and a sequence (a folder or a video) is tracked as\n"
        "chromatag-detect tracks it (see Tracker) unless track=False, which searches every frame whole.");
}

}  // namespace chromatag::python
