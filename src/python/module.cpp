// The Python module `chromatag`: the detector, the generator, the verifier,
// boards, board poses and calibration, as the command-line programs call
// them, and simulated views (docs/python.md).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "bindings.hpp"
#include "chromatag/colour.hpp"
#include "chromatag/chroma_family.hpp"
#include "chromatag/io.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/version.hpp"

namespace chromatag::python {

py::str text(const std::string& s) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
    if (!o) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

std::vector<std::string> string_list(py::handle value, const char* what) {
    const auto split = [](const std::string& s) {
        std::vector<std::string> parts;
        for (std::size_t start = 0; start <= s.size();) {
            const std::size_t comma = std::min(s.find(',', start), s.size());
            parts.push_back(s.substr(start, comma - start));
            start = comma + 1;
        }
        return parts;
    };
    if (py::isinstance<py::str>(value)) return split(value.cast<std::string>());
    if (!py::isinstance<py::sequence>(value) || py::isinstance<py::bytes>(value))
        throw py::type_error(std::string(what) + " must be a str or a sequence of str, not " +
                             py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    std::vector<std::string> items;
    for (py::handle item : value) {
        if (!py::isinstance<py::str>(item))
            throw py::type_error(std::string(what) + " must hold str items, not " +
                                 py::str(py::type::of(item).attr("__name__")).cast<std::string>());
        items.push_back(item.cast<std::string>());
    }
    return items;
}

namespace {

std::string type_name(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

}  // namespace

long long whole_number(py::handle value, const char* what, long long lo, long long hi) {
    // bool is an int to Python, but True for a thread count is a mistake.
    if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
        throw py::type_error(std::string(what) + " must be an int, not " + type_name(value));
    int overflow = 0;
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!index) throw py::error_already_set();
    const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow || v < lo || v > hi)
        throw py::value_error(std::string(what) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) +
                              " (got " + py::repr(value).cast<std::string>() + ")");
    return v;
}

double finite_number(py::handle value, const char* what) {
    if (py::isinstance<py::bool_>(value) || py::isinstance<py::str>(value) ||
        !(PyFloat_Check(value.ptr()) || PyIndex_Check(value.ptr()) || py::hasattr(value, "__float__")))
        throw py::type_error(std::string(what) + " must be a number, not " + type_name(value));
    const double v = PyFloat_AsDouble(value.ptr());
    if (v == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        throw py::value_error(std::string(what) + " is out of range (got " + py::repr(value).cast<std::string>() + ")");
    }
    if (!std::isfinite(v))
        throw py::value_error(std::string(what) + " must be a finite number (got " + py::repr(value).cast<std::string>() + ")");
    return v;
}

}  // namespace chromatag::python

PYBIND11_MODULE(chromatag, m) {
    namespace py = pybind11;
    using namespace chromatag;
    m.doc() =
        "ChromaTag: colour fiducial markers carrying two AprilTag codes, one on CIELab a*, one on b*.\n\n"
        "Detector finds them in numpy frames (frames() reads images and videos as chromatag-detect does); generate() writes printable sheets as chromatag-gen does;\n"
        "verify() checks such files as chromatag-verify does. read_board(), match_board(), estimate_board_pose() and\n"
        "calibrate_camera() give a board's pose and a camera as chromatag-detect --board and chromatag-calibrate do;\n"
        "ViewRenderer and simulate_view() render a printed target through a known Camera.\n"
        "Pixels are OpenCV's: pixel (i, j)'s centre is at (i, j).";
    m.attr("__version__") = kVersion;

    // pybind11 already makes std::invalid_argument a ValueError and
    // std::runtime_error a RuntimeError; files that cannot be written or
    // reached are the OS's errors to Python.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const OutputError& e) {
            PyErr_SetString(e.reason() == OutputError::Reason::exists ? PyExc_FileExistsError : PyExc_OSError, e.what());
        } catch (const std::filesystem::filesystem_error& e) {
            // OSError(errno, message[, file]): Python picks the subclass (FileNotFoundError, ...).
            py::tuple args = e.path1().empty() ? py::make_tuple(e.code().value(), chromatag::python::text(e.what()))
                                               : py::make_tuple(e.code().value(), chromatag::python::text(e.what()),
                                                                py::cast(e.path1()));
            PyErr_SetObject(PyExc_OSError, args.ptr());
        }
    });

    m.def("families", &ChromaFamily::names, "The ChromaTag families the library knows (the detector's and generate()'s family).");
    m.def("profiles", &Profile::presets, "The output device presets generate() accepts as profile (or give an ICC file).");
    m.def(
        "presets",
        [] {
            py::dict out;
            for (const SimPreset& p : simulation_presets()) out[chromatag::python::text(p.name)] = chromatag::python::text(p.description);
            return out;
        },
        "The simulation presets verify() accepts, by name, with their descriptions.");

    chromatag::python::bind_detect(m);
    chromatag::python::bind_frames(m);
    chromatag::python::bind_generate(m);
    chromatag::python::bind_verify(m);
    chromatag::python::bind_board(m);
    chromatag::python::bind_camera(m);
    chromatag::python::bind_calibrate(m);
    chromatag::python::bind_simulate(m);
}
