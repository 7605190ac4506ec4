// generate(): sheets written as chromatag-gen writes them, by the same
// library calls in the same order, returning their manifest.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "chromatag/io.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/render.hpp"
#include "chromatag/sheet.hpp"
#include "chromatag/tag.hpp"
#include "chromatag/units.hpp"

namespace chromatag::python {
namespace {

struct Request {
    SheetRequest sheet;
    bool force = false;
    std::optional<std::filesystem::path> manifest;
    int threads = 0;
    std::filesystem::path out;
    std::string name;
    std::vector<Format> formats;
    double dpi = 600;
};

// "300%", "300" or 300: percent of one ink, as a fraction (3.0).
double ink_limit_of(py::handle value) {
    if (py::isinstance<py::str>(value)) return parse_ink_limit(value.cast<std::string>());
    const double v = finite_number(value, "ink_limit");
    if (!(v > 0 && v <= 400))
        throw py::value_error("bad ink limit " + py::repr(value).cast<std::string>() + " (a percentage above 0 and at most 400, e.g. '300%')");
    return v / 100;
}

// The remedy in this function's own argument names, as chromatag-gen names its flags.
std::string hint(const LayoutError& e, bool board) {
    switch (e.reason()) {
    case LayoutError::Reason::does_not_fit:
        return board ? " (try a larger paper, a smaller size or spacing, or fewer tags)"
                     : " (try a larger paper, a smaller size or per_tag=True)";
    case LayoutError::Reason::cells_too_small: return " (raise size or dpi)";
    case LayoutError::Reason::page_too_large: return ": lower dpi";
    case LayoutError::Reason::two_codes_in_april: return " (use mode='chroma')";
    case LayoutError::Reason::other: break;
    }
    return "";
}

// Runs without the GIL: nothing here touches Python.
std::vector<std::filesystem::path> write(const Request& r, Sheet& sheet, std::vector<std::string>& warnings) {
    try {
        sheet = make_sheet(r.sheet);

        OutputOptions oo;
        oo.dir = r.out;
        oo.basename = r.name;
        oo.dpi = r.dpi;
        oo.force = r.force;
        if (r.manifest) oo.manifest = *r.manifest;
        oo.threads = r.threads;
        oo.formats = r.formats;
        oo.inputs = {r.sheet.profile};
        std::mutex mutex;
        WriteHooks hooks;
        hooks.warn = [&](const std::string& m) {
            const std::lock_guard lock(mutex);
            warnings.push_back(m);
        };
        return write_sheet(sheet, oo, hooks);
    } catch (const SpecError& e) {
        if (e.reason() != SpecError::Reason::duplicate) throw;
        throw SpecError(std::string(e.what()) + "; pass allow_copies=True to print it more than once", e.reason());
    } catch (const LayoutError& e) {
        throw LayoutError(e.what() + hint(e, !r.sheet.board.empty()), e.reason());
    } catch (const OutputError& e) {
        if (e.reason() != OutputError::Reason::exists) throw;
        throw OutputError(std::string(e.what()) + " (pass force=True to replace it)", e.reason());
    }
}

// ids left out (the default, an Ellipsis) is '12,40' for a sheet and a
// board's codes from first_id; None is refused, not read as left out.
std::optional<std::string> ids_of(py::handle ids) {
    if (ids.is(py::ellipsis())) return std::nullopt;
    if (!py::isinstance<py::str>(ids))
        throw py::type_error("ids must be a string such as '12,40' (leave it out for the default), not " +
                             py::repr(ids).cast<std::string>());
    return ids.cast<std::string>();
}

py::dict generate(py::handle ids_arg, const std::string& family, const std::string& size, const std::string& paper,
                  const std::string& margin, const std::string& orientation, const std::string& profile,
                  py::handle ink_limit, const std::string& mode, bool per_tag, bool allow_copies,
                  const std::optional<std::filesystem::path>& manifest, py::handle threads, const std::filesystem::path& out,
                  const std::optional<std::string>& name, py::handle formats, py::handle dpi, bool force,
                  const std::optional<std::string>& board, py::handle spacing, py::handle first_id) {
    // What chromatag-gen's parser refuses before anything runs.
    const std::optional<std::string> ids = ids_of(ids_arg);
    Request r;
    if (board) {
        r.sheet.board = *board;
        if (!spacing.is_none()) r.sheet.spacing = finite_number(spacing, "spacing");
        if (ids && !first_id.is_none()) throw py::value_error("give a board's tags by ids or by first_id, not both");
        if (!ids) r.sheet.first_id = first_id.is_none() ? 0 : whole_number(first_id, "first_id", -(1LL << 40), 1LL << 40);
    } else if (!first_id.is_none() || !spacing.is_none()) {
        throw py::value_error(std::string(first_id.is_none() ? "spacing" : "first_id") + " is for boards: pass board='COLSxROWS'");
    }
    r.sheet.ids = ids.value_or("12,40"), r.sheet.family = family, r.sheet.size = size, r.sheet.paper = paper, r.sheet.margin = margin;
    r.sheet.profile = profile;
    if (orientation != "portrait" && orientation != "landscape")
        throw py::value_error("orientation must be 'portrait' or 'landscape' (got '" + orientation + "')");
    r.sheet.landscape = orientation == "landscape";
    const std::optional<TagMode> tag_mode = parse_tag_mode(mode);
    if (!tag_mode) throw py::value_error("mode must be 'chroma' or 'april' (got '" + mode + "')");
    r.sheet.mode = *tag_mode;
    r.sheet.gamut.ink_limit = ink_limit_of(ink_limit);
    r.threads = static_cast<int>(whole_number(threads, "threads", 0, 64));
    r.dpi = finite_number(dpi, "dpi");
    if (!(r.dpi >= 36 && r.dpi <= 2400)) throw py::value_error("dpi must be from 36 to 2400 (got " + py::repr(dpi).cast<std::string>() + ")");
    for (const std::string& f : string_list(formats, "formats")) {
        if (f == "pdf") r.formats.push_back(Format::pdf);
        else if (f == "svg") r.formats.push_back(Format::svg);
        else if (f == "png") r.formats.push_back(Format::png);
        else throw py::value_error("formats: '" + f + "' is not one of pdf, svg, png");
    }
    r.sheet.per_tag = per_tag, r.sheet.copies = allow_copies ? Copies::allow : Copies::refuse, r.force = force;
    r.manifest = manifest, r.out = out, r.name = name.value_or(board ? "board" : "sheet");

    Sheet sheet;
    std::vector<std::string> warnings;
    std::vector<std::filesystem::path> written;
    {
        py::gil_scoped_release release;
        written = write(r, sheet, warnings);
    }
    // Raised only after the files are in place: a warning turned error says so, nothing is undone.
    for (const std::string& w : warnings)
        if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
    py::dict result = py::module_::import("json").attr("loads")(text(to_json(manifest_of(sheet))));
    py::list files;
    for (const auto& p : written) files.append(py::cast(p).attr("__fspath__")());
    result["files"] = files;
    return result;
}

}  // namespace

void bind_generate(py::module_& m) {
    m.def("generate", &generate, py::arg("ids") = py::ellipsis(), py::kw_only(), py::arg("family") = "tag36h11",
          py::arg("size") = "3cm", py::arg("paper") = "A4", py::arg("margin") = "10mm", py::arg("orientation") = "portrait",
          py::arg("profile") = "srgb", py::arg("ink_limit") = "300%", py::arg("mode") = "chroma", py::arg("per_tag") = false,
          py::arg("allow_copies") = false, py::arg("manifest") = py::none(), py::arg("threads") = 0,
          py::arg("out") = "chromatag-out", py::arg("name") = py::none(),
          py::arg("formats") = py::make_tuple("pdf", "svg", "png"), py::arg("dpi") = 600, py::arg("force") = false,
          py::arg("board") = py::none(), py::arg("spacing") = py::none(), py::arg("first_id") = py::none(),
          "generate(ids='12,40', *, family='tag36h11', size='3cm', paper='A4', margin='10mm',\n"
          "         orientation='portrait', profile='srgb', ink_limit='300%', mode='chroma', per_tag=False,\n"
          "         allow_copies=False, manifest=None, threads=0, out='chromatag-out', name=None,\n"
          "         formats=('pdf', 'svg', 'png'), dpi=600, force=False, board=None, spacing=None,\n"
          "         first_id=None) -> dict\n\n"
          "Writes sheets as chromatag-gen does, with its options' names and defaults (formats: a\n"
          "sequence or a comma list, 'pdf,svg'; out: the output folder; ids left out is '12,40' for a\n"
          "sheet (None is refused: TypeError), and for a board (board='4x6', spacing None: 0.3) the codes from first_id (0) on; name\n"
          "None is 'sheet', or 'board', whose description NAME.json and NAME.yml is written too).\n"
          "Either every file appears or none does. Returns the manifest the files carry (every page) as a dict, with one key added:\n"
          "'files', the paths written. Bad arguments raise ValueError (TypeError for a wrong type)\n"
          "before anything is written; a file that exists without force=True raises FileExistsError,\n"
          "one that cannot be written OSError. Warnings (a PNG's tag size moved by snapping cells to\n"
          "pixels) come as UserWarning. The GIL is released while the sheets are laid out and drawn.");
}

}  // namespace chromatag::python
