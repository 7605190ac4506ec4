// Camera, and the camera file read (read_camera, parse_camera): OpenCV's
// model, in OpenCV's pixel convention, as the library holds it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "bindings.hpp"
#include "chromatag/calibrate.hpp"
#include "chromatag/camera.hpp"

namespace chromatag::python {
namespace {

constexpr int kMaxImageSide = 1000000;

Camera make_camera(py::handle matrix, py::handle distortion, py::handle image_size) {
    Camera c;
    const auto k = float64_input(matrix, "matrix");
    if (k.ndim() != 2 || k.shape(0) != 3 || k.shape(1) != 3)
        throw py::value_error("matrix must be 3x3, [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (got shape " + shape_text(k) + ")");
    c.matrix = cv::Matx33d(k.data());
    if (!distortion.is_none()) {
        const auto d = float64_input(distortion, "distortion");
        // A row or a column, as cv2.calibrateCamera gives it ((1, 5)), or flat.
        if (d.ndim() > 2 || (d.ndim() == 2 && d.shape(0) != 1 && d.shape(1) != 1))
            throw py::value_error("distortion must be a list of coefficients, not an array of shape " + shape_text(d));
        const auto n = static_cast<std::size_t>(d.size());
        if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
            throw py::value_error("distortion must have 0, 4, 5, 8, 12 or 14 coefficients (OpenCV's k1 k2 p1 p2 [k3 [k4 k5 k6 ...]]), not " +
                                  std::to_string(n));
        c.distortion.assign(d.data(), d.data() + n);
    }
    if (!image_size.is_none()) c.image_size = size_input(image_size, "image_size", 0, kMaxImageSide);
    if ((c.image_size.width == 0) != (c.image_size.height == 0))
        throw py::value_error("image_size must be (width, height), both positive, or None when not known (got " +
                              py::repr(image_size).cast<std::string>() + ")");
    check_camera(c);  // the pose's rules: focal lengths, principal point, the matrix's shape
    return c;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string camera_repr(const Camera& c) {
    const CameraIntrinsics k = c.intrinsics();
    std::string s = "Camera(fx=" + number(k.fx) + ", fy=" + number(k.fy) + ", cx=" + number(k.cx) + ", cy=" + number(k.cy) +
                    ", distortion=[";
    for (std::size_t i = 0; i < c.distortion.size(); ++i) s += (i ? ", " : "") + number(c.distortion[i]);
    s += "], image_size=";
    s += c.image_size.area() > 0 ? "(" + std::to_string(c.image_size.width) + ", " + std::to_string(c.image_size.height) + ")"
                                 : std::string("None");
    return s + ")";
}

}  // namespace

void bind_camera(py::module_& m) {
    py::class_<Camera>(m, "Camera",
                       "Camera(matrix, distortion=None, image_size=None)\n\n"
                       "A camera as OpenCV models it, in OpenCV's pixel convention (pixel (i, j)'s centre at (i, j), as\n"
                       "cv2.projectPoints and cv2.solvePnP have it): matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (3x3),\n"
                       "distortion in OpenCV's order (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]]: 0, 4, 5, 8, 12\n"
                       "or 14 of them; None or empty: none), image_size (width, height) of its frames, or None when not\n"
                       "known. Any array-like is taken (cv2.calibrateCamera's own results too). Bad values raise\n"
                       "ValueError naming them. A Camera does not change: its arrays are copies.")
        .def(py::init(&make_camera), py::arg("matrix"), py::arg("distortion") = py::none(), py::arg("image_size") = py::none())
        .def_static(
            "pinhole",
            [](py::handle fx, py::handle fy, py::handle cx, py::handle cy, py::handle image_size) {
                const CameraIntrinsics k{finite_number(fx, "fx"), finite_number(fy, "fy"), finite_number(cx, "cx"), finite_number(cy, "cy")};
                const Camera c = Camera::pinhole(k);
                return make_camera(float64_array(c.matrix.val, {3, 3}), py::none(), image_size);
            },
            py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::kw_only(), py::arg("image_size") = py::none(),
            "Camera.pinhole(fx, fy, cx, cy, *, image_size=None) -> Camera without distortion")
        .def_property_readonly("matrix", [](const Camera& c) { return float64_array(c.matrix.val, {3, 3}); },
                               "numpy float64 (3, 3)")
        .def_property_readonly(
            "distortion",
            [](const Camera& c) {
                return float64_array(c.distortion.data(), {static_cast<py::ssize_t>(c.distortion.size())});
            },
            "numpy float64 (N,), OpenCV's order")
        .def_property_readonly(
            "image_size",
            [](const Camera& c) -> py::object {
                if (c.image_size.area() <= 0) return py::none();
                return py::make_tuple(c.image_size.width, c.image_size.height);
            },
            "(width, height), or None when not known")
        .def_property_readonly("fx", [](const Camera& c) { return c.matrix(0, 0); })
        .def_property_readonly("fy", [](const Camera& c) { return c.matrix(1, 1); })
        .def_property_readonly("cx", [](const Camera& c) { return c.matrix(0, 2); })
        .def_property_readonly("cy", [](const Camera& c) { return c.matrix(1, 2); })
        .def("__eq__",
             [](const Camera& a, const Camera& b) {
                 return a.matrix == b.matrix && a.distortion == b.distortion && a.image_size == b.image_size;
             },
             py::is_operator())
        .def("__repr__", &camera_repr);

    m.def("read_camera", &read_camera, py::arg("path"),
          "read_camera(path) -> Camera\n\n"
          "A camera file (chromatag-calibrate's, camera_yaml()'s, or OpenCV's calibration sample's YAML), every field\n"
          "checked. RuntimeError naming the file and the field when it cannot be read or is malformed.");
    m.def("parse_camera", &parse_camera, py::arg("text"), py::arg("where") = "<camera>",
          "parse_camera(text, where='<camera>') -> Camera\n\n"
          "read_camera() on text: RuntimeError beginning with `where` and naming the field when it is malformed.");
}

}  // namespace chromatag::python
