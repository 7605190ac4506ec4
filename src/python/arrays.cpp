// numpy arrays to and from the library's matrices, points and images.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"

namespace chromatag::python {

py::array_t<double> float64_array(const double* values, std::vector<py::ssize_t> shape) {
    py::array_t<double> out(shape);
    std::copy(values, values + out.size(), out.mutable_data());
    return out;
}

py::array image_array(const cv::Mat& frame) {
    auto* owner = new cv::Mat(frame.isContinuous() ? frame : frame.clone());
    py::capsule base(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
    const auto step = static_cast<py::ssize_t>(owner->step[0]);
    const auto channels = static_cast<py::ssize_t>(owner->channels());
    const auto rows = static_cast<py::ssize_t>(owner->rows), cols = static_cast<py::ssize_t>(owner->cols);
    if (channels == 1) return py::array_t<std::uint8_t>({rows, cols}, {step, py::ssize_t{1}}, owner->data, base);
    return py::array_t<std::uint8_t>({rows, cols, channels}, {step, channels, py::ssize_t{1}}, owner->data, base);
}

namespace {

std::string type_name(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

}  // namespace

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array_t<double, py::array::c_style> float64_input(py::handle value, const char* what) {
    // numpy would read "1.5" as a number; a str here is a mistake.
    if (value.is_none() || py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value))
        throw py::type_error(std::string(what) + " must be an array of numbers, not " + type_name(value));
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a) throw py::type_error(std::string(what) + " must be an array of numbers, not " + type_name(value));
    const double* v = a.data();
    for (py::ssize_t i = 0; i < a.size(); ++i)
        if (!std::isfinite(v[i])) throw py::value_error(std::string(what) + " must hold finite numbers (got " + py::repr(value).cast<std::string>() + ")");
    return a;
}

cv::Vec3d vec3_input(py::handle value, const char* what) {
    const auto a = float64_input(value, what);
    const bool shaped = (a.ndim() == 1 && a.shape(0) == 3) ||
                        (a.ndim() == 2 && ((a.shape(0) == 3 && a.shape(1) == 1) || (a.shape(0) == 1 && a.shape(1) == 3)));
    if (!shaped) throw py::value_error(std::string(what) + " must be 3 numbers, shape (3,), (3, 1) or (1, 3) (got shape " + shape_text(a) + ")");
    return {a.data()[0], a.data()[1], a.data()[2]};
}

cv::Size size_input(py::handle value, const char* what, int lo, int hi) {
    if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value) || py::len(value) != 2)
        throw py::type_error(std::string(what) + " must be (width, height), not " + py::repr(value).cast<std::string>());
    const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
    const std::string w = std::string(what) + " width", h = std::string(what) + " height";
    return {static_cast<int>(whole_number(s[0], w.c_str(), lo, hi)), static_cast<int>(whole_number(s[1], h.c_str(), lo, hi))};
}

cv::Mat bgr_input(py::handle value, const char* what, py::array& keep) {
    const std::string expected = std::string(what) + " must be a numpy uint8 array of shape (H, W, 3) (BGR)";
    if (!py::isinstance<py::array>(value)) throw py::type_error(expected + ", not " + type_name(value));
    keep = py::reinterpret_borrow<py::array>(value);
    const auto got = [&] { return py::value_error(expected + "; got " + py::str(keep.dtype()).cast<std::string>() + " array of shape " + shape_text(keep)); };
    if (!keep.dtype().is(py::dtype::of<std::uint8_t>()) || keep.ndim() != 3 || keep.shape(2) != 3) throw got();
    if (keep.shape(0) == 0 || keep.shape(1) == 0) throw got();
    constexpr py::ssize_t kMaxSide = std::numeric_limits<int>::max() / 3;
    if (keep.shape(0) > kMaxSide || keep.shape(1) > kMaxSide) throw got();
    const bool rows_whole = keep.strides(2) == 1 && keep.strides(1) == 3 && keep.strides(0) >= keep.shape(1) * 3;
    if (!rows_whole) keep = py::array_t<std::uint8_t, py::array::c_style>::ensure(keep);
    if (!keep) throw py::error_already_set();
    return cv::Mat(static_cast<int>(keep.shape(0)), static_cast<int>(keep.shape(1)), CV_8UC3, const_cast<void*>(keep.data()),
                   static_cast<std::size_t>(keep.strides(0)));
}

}  // namespace chromatag::python
