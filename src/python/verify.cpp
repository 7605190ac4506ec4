// verify(): generator output files checked as chromatag-verify checks them,
// the report in the fields of its --json.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "chromatag/io.hpp"
#include "chromatag/simulate.hpp"
#include "chromatag/verify.hpp"

namespace chromatag::python {
namespace {

// The library's JSON of a report, as chromatag-verify --json prints it.
py::object parsed(const std::string& json_text) { return py::module_::import("json").attr("loads")(text(json_text)); }

std::vector<std::filesystem::path> path_list(py::handle value) {
    const auto one = [&](py::handle v) {
        if (!py::isinstance<py::str>(v) && !py::hasattr(v, "__fspath__"))
            throw py::type_error("paths must be file names (str or os.PathLike), not " +
                                 py::str(py::type::of(v).attr("__name__")).cast<std::string>());
        return v.cast<std::filesystem::path>();
    };
    if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) return {one(value)};
    if (!py::isinstance<py::sequence>(value) && !py::isinstance<py::iterable>(value))
        throw py::type_error("paths must be a file name or a sequence of them");
    std::vector<std::filesystem::path> out;
    for (py::handle v : value) out.push_back(one(v));
    return out;
}

py::dict verify(py::handle paths, py::handle simulate, const std::optional<std::filesystem::path>& set, py::handle dpi,
                py::handle seed, const std::optional<std::filesystem::path>& annotate, py::handle max_hamming,
                py::handle threads) {
    // What chromatag-verify refuses before it opens a file.
    const std::vector<std::filesystem::path> files = path_list(paths);
    if (files.empty()) throw py::value_error("no file to verify (give PDF, SVG or PNG files written by chromatag-gen)");
    VerifyOptions o;
    if (!simulate.is_none()) {
        o.simulate = string_list(simulate, "simulate");
        for (const std::string& p : o.simulate) {
            try {
                simulation_preset(p);
            } catch (const std::invalid_argument& e) {
                throw py::value_error(std::string("simulate: ") + e.what());
            }
        }
    }
    o.dpi = finite_number(dpi, "dpi");
    if (!check_dpi_in_range(o.dpi))
        throw py::value_error("dpi " + py::repr(dpi).cast<std::string>() + " out of range (" + check_dpi_range() + ")");
    o.seed = static_cast<std::uint64_t>(whole_number(seed, "seed", 0, std::numeric_limits<long long>::max()));
    if (annotate) o.annotate = *annotate;
    o.max_hamming = static_cast<int>(whole_number(max_hamming, "max_hamming", 0, 3));
    o.threads = static_cast<int>(whole_number(threads, "threads", 0, 64));

    Manifest run;
    std::vector<FileResult> results;
    std::optional<SetResult> set_result;
    {
        py::gil_scoped_release release;
        if (set) {
            try {
                run = read_run_manifest(*set);
            } catch (const ReadError& e) {
                const bool not_a_run = e.reason() == ReadError::Reason::not_a_run;
                throw ReadError(std::string("set: ") + e.what() + (not_a_run ? " (generate(manifest=...) writes a run's)" : ""),
                                e.reason());
            }
        }
        try {
            results = verify_files(files, o);
        } catch (const OutputError& e) {
            throw OutputError(std::string("annotate: ") + e.what(), e.reason());
        }
        if (set) set_result = check_set(run, results);
    }
    bool ok = true;
    py::list file_list;
    for (const FileResult& r : results) {
        ok = ok && r.readable() && r.ok();
        file_list.append(parsed(to_json(r)));
    }
    py::dict report;
    report["ok"] = ok && (!set_result || set_result->ok());
    if (set_result) report["set"] = parsed(to_json(*set_result, *set));
    report["files"] = file_list;
    return report;
}

}  // namespace

void bind_verify(py::module_& m) {
    m.def("verify", &verify, py::arg("paths"), py::arg("simulate") = py::none(), py::kw_only(), py::arg("set") = py::none(),
          py::arg("dpi") = 150, py::arg("seed") = 1, py::arg("annotate") = py::none(), py::arg("max_hamming") = 0,
          py::arg("threads") = 0,
          "verify(paths, simulate=None, *, set=None, dpi=150, seed=1, annotate=None, max_hamming=0, threads=0) -> dict\n\n"
          "Checks generator output files (a path or a sequence of them) as chromatag-verify does, with its\n"
          "options' names and defaults; simulate is a preset name, a comma list or a sequence (see\n"
          "presets()). Returns {'ok': every check held, 'files': [...]} and, with set (a run's\n"
          "manifest, generate(manifest=...)), 'set': {...}; each file and the set in the fields of\n"
          "the JSON report chromatag-verify prints. A file that cannot be read is reported ('readable': False, 'error'),\n"
          "not raised. Bad arguments raise ValueError or TypeError; a set manifest that cannot be read\n"
          "RuntimeError; an annotation that cannot be written OSError. The GIL is released meanwhile.");
}

}  // namespace chromatag::python
