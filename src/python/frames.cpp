// frames(): images, folders of images and videos read as chromatag-detect
// reads its inputs, each frame a numpy array over the decoded pixels.
#include <pybind11/pybind11.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "chromatag/frames.hpp"

namespace chromatag::python {
namespace {

struct Frames {
    std::unique_ptr<FrameSource> source;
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
            return py::make_tuple(text(name), image_array(frame));
        })
        .def_property_readonly("is_sequence", [](const Frames& f) { return f.source->is_sequence(); },
                               "True for a folder or a video, False for one image");

    m.def(
        "frames",
        [](const std::filesystem::path& path, bool grey) {
            Frames f;
            {
                py::gil_scoped_release release;
                f.source = FrameSource::open(path, grey);
            }
            return f;
        },
        py::arg("path"), py::arg("grey") = false,
        "frames(path, grey=False) -> iterator of (name, frame)\n\n"
        "Reads an image, a folder of images (in name order) or a video as chromatag-detect reads its\n"
        "inputs: each frame a numpy uint8 array, (H, W, 3) BGR, or (H, W) with grey=True (for mode\n"
        "'april'). A path that is none of these raises RuntimeError naming it.");
}

}  // namespace chromatag::python
