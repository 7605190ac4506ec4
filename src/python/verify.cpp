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

py::list texts(const std::vector<std::string>& lines) {
    py::list out;
    for (const std::string& l : lines) out.append(text(l));
    return out;
}

py::list numbers(const std::array<double, 4>& v) { return py::cast(std::vector<double>(v.begin(), v.end())); }

// Lists, not tuples, so that a report compares equal to the program's JSON.
template <typename T>
py::list pair(T first, T second) {
    py::list l;
    l.append(first);
    l.append(second);
    return l;
}

py::str path_text(const std::filesystem::path& p) { return py::cast(p).attr("__fspath__")(); }

// The library has no JSON of its results: chromatag-verify's report is
// built in the program, so its fields are built here alike.
py::dict tag_dict(const TagResult& t) {
    py::dict j;
    j["page"] = t.page + 1;
    j["a"] = t.expected.spec.a;
    j["b"] = t.expected.spec.b;
    j["ok"] = t.ok();
    j["found"] = t.found;
    j["centre_mm"] = pair(t.expected.centre_x_mm, t.expected.centre_y_mm);
    j["size_mm"] = t.expected.size_mm;
    if (t.found) {
        j["centre_error_mm"] = t.centre_error_mm;
        j["size_error_mm"] = t.size_error_mm;
        j["hamming"] = pair(t.hamming_a, t.hamming_b);
        j["margin"] = pair(t.margin_a, t.margin_b);
        j["wrong_cells"] = t.wrong_cells;
        j["palette_delta_e"] = numbers(t.palette_delta_e);
    }
    if (!t.simulations.empty()) {  // as in --json: no key without a simulation
        py::list sims;
        for (const SimulationResult& s : t.simulations) {
            py::dict d;
            d["preset"] = text(s.preset);
            d["capture"] = text(s.capture);
            d["decoded"] = s.decoded;
            sims.append(d);
        }
        j["simulations"] = sims;
    }
    j["problems"] = texts(t.problems);
    return j;
}

py::dict file_dict(const FileResult& r) {
    py::dict j;
    j["file"] = path_text(r.path);
    j["readable"] = r.readable();
    j["ok"] = r.ok();
    if (!r.readable()) {
        j["error"] = text(r.read_error);
        return j;
    }
    j["kind"] = to_string(r.kind);
    j["dpi"] = r.dpi;
    j["set"] = text(r.manifest.set.id);
    j["pages"] = py::cast(r.manifest.page_numbers);
    j["seconds"] = r.seconds;
    j["palette_delta_e"] = numbers(r.palette_delta_e);
    j["problems"] = texts(r.problems);
    py::list tags;
    for (const TagResult& t : r.tags) tags.append(tag_dict(t));
    j["tags"] = tags;
    return j;
}

py::dict set_dict(const std::filesystem::path& path, const SetResult& s) {
    py::dict j;
    j["manifest"] = path_text(path);
    j["id"] = text(s.id);
    j["ok"] = s.ok();
    j["pages"] = s.pages;
    j["tags"] = s.tags;
    j["formats"] = texts(s.formats);
    j["problems"] = texts(s.problems);
    return j;
}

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
                throw ReadError(std::string("set: ") + e.what());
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
        file_list.append(file_dict(r));
    }
    py::dict report;
    report["ok"] = ok && (!set_result || set_result->ok());
    if (set_result) report["set"] = set_dict(*set, *set_result);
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
          "chromatag-verify --json. A file that cannot be read is reported ('readable': False, 'error'),\n"
          "not raised. Bad arguments raise ValueError or TypeError; a set manifest that cannot be read\n"
          "RuntimeError; an annotation that cannot be written OSError. The GIL is released meanwhile.");
}

}  // namespace chromatag::python
