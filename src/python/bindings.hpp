#pragma once
// What the module's parts share: each binds one stage, and they convert
// Python arguments alike.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace chromatag::python {

namespace py = pybind11;

void bind_detect(py::module_& m);
void bind_frames(py::module_& m);
void bind_generate(py::module_& m);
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

}  // namespace chromatag::python
