// Detector, Detection, CodeRead and Pose: the library's detector on numpy
// frames, wrapped without a copy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>

#include "bindings.hpp"
#include "chromatag/chroma_family.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/manifest.hpp"
#include "chromatag/track.hpp"

namespace chromatag::python {
namespace {

std::string type_of(py::handle value) { return py::str(py::type::of(value).attr("__name__")).cast<std::string>(); }

// A keyword's value as the table's row takes it: TypeError for the wrong
// type, ValueError naming the keyword for a value out of its range.
OptionValue option_value(const DetectorOption& option, py::handle value) {
    const std::string name(option.name);
    if (value.is_none()) {
        if (option.may_be_unset) return {};
        throw py::type_error(name + " may not be None");
    }
    OptionValue v;
    switch (option.type) {
    case OptionType::flag:
        if (!py::isinstance<py::bool_>(value)) throw py::type_error(name + " must be True or False, not " + type_of(value));
        v = value.cast<bool>();
        break;
    case OptionType::whole:
        v = whole_number(value, name.c_str(), static_cast<long long>(option.min), static_cast<long long>(option.max));
        break;
    case OptionType::number:
        v = finite_number(value, name.c_str());
        break;
    case OptionType::word:
        if (!py::isinstance<py::str>(value)) throw py::type_error(name + " must be a str, not " + type_of(value));
        v = value.cast<std::string>();
        break;
    }
    if (const std::string why = check_option(option, v); !why.empty())
        throw py::value_error(name + " " + why + " (got " + py::repr(value).cast<std::string>() + ")");
    return v;
}

py::object option_object(const OptionValue& v) {
    if (const bool* b = std::get_if<bool>(&v)) return py::bool_(*b);
    if (const long long* w = std::get_if<long long>(&v)) return py::int_(*w);
    if (const double* n = std::get_if<double>(&v)) return py::float_(*n);
    if (const std::string* s = std::get_if<std::string>(&v)) return py::str(*s);
    return py::none();
}

// The keywords are the table's names (detector_options()), with camera and
// tag_size_m for a pose. Shorthands first, so that a pass's own keyword
// beside one wins, whatever the order the keywords came in.
DetectorOptions parse_options(const py::kwargs& kwargs) {
    DetectorOptions o;
    bool tag_size_given = false, distortion_given = false, camera_given = false;
    for (const auto& [key, value] : kwargs) {
        const std::string k = py::str(key);
        if (k == "camera") {
            if (value.is_none()) {
                o.camera.reset();
                camera_given = false;
                continue;
            }
            if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value) || py::len(value) != 4)
                throw py::type_error("camera must be (fx, fy, cx, cy) in pixels, or None");
            const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
            camera_given = true;
            std::vector<double> distortion = o.camera ? o.camera->distortion : std::vector<double>{};
            o.camera = Camera::pinhole({finite_number(s[0], "camera fx"), finite_number(s[1], "camera fy"),
                                        finite_number(s[2], "camera cx"), finite_number(s[3], "camera cy")});
            o.camera->distortion = std::move(distortion);
        } else if (k == "distortion") {
            distortion_given = !value.is_none();
            if (!distortion_given) continue;
            if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
                throw py::type_error("distortion must be OpenCV's coefficients (k1, k2, p1, p2[, k3, ...]), or None");
            std::vector<double> d;
            for (const py::handle v : py::reinterpret_borrow<py::sequence>(value)) d.push_back(finite_number(v, "a distortion coefficient"));
            if (!o.camera) o.camera = Camera{};
            o.camera->distortion = std::move(d);
        } else if (k == "tag_sizes_m") {
            o.tag_sizes_m.clear();
            if (value.is_none()) continue;
            if (!py::isinstance<py::dict>(value)) throw py::type_error("tag_sizes_m must be a dict {id: size in metres}");
            for (const auto& [id, size] : py::reinterpret_borrow<py::dict>(value)) {
                if (!py::isinstance<py::int_>(id)) throw py::type_error("tag_sizes_m's ids must be whole numbers");
                const std::string what = "tag_sizes_m's size of tag " + std::string(py::str(id));
                o.tag_sizes_m[id.cast<int>()] = finite_number(size, what.c_str());
            }
            tag_size_given = tag_size_given || !o.tag_sizes_m.empty();
        } else if (k == "tag_size_m") {
            o.tag_size_m = finite_number(value, "tag_size_m");
            tag_size_given = tag_size_given || o.tag_size_m != 0;
        } else if (!find_detector_option(k)) {
            throw py::type_error("Detector() got an unknown option '" + k + "'");
        }
    }
    for (const bool shorthands : {true, false})
        for (const DetectorOption& option : detector_options()) {
            if (option.shorthand != shorthands || !kwargs.contains(py::str(std::string(option.name)))) continue;
            option.set(o, option_value(option, kwargs[py::str(std::string(option.name))]));
        }
    // As chromatag-detect: a size without a camera gives no pose, which is
    // not what was meant.
    if (tag_size_given && !o.camera) throw py::value_error("tag_size_m gives a pose only with camera=(fx, fy, cx, cy)");
    if (distortion_given && !camera_given)
        throw py::value_error("distortion is the camera's: give camera=(fx, fy, cx, cy) as well");
    return o;
}

py::dict options_dict(const DetectorOptions& o) {
    py::dict d;
    for (const DetectorOption& option : detector_options()) d[py::str(std::string(option.name))] = option_object(option.get(o));
    if (o.camera) {
        const CameraIntrinsics k = o.camera->intrinsics();
        d["camera"] = py::make_tuple(k.fx, k.fy, k.cx, k.cy);
        d["distortion"] = py::cast(o.camera->distortion);
    } else {
        d["camera"] = py::none();
        d["distortion"] = py::none();
    }
    d["tag_size_m"] = o.tag_size_m;
    d["tag_sizes_m"] = py::cast(o.tag_sizes_m);
    return d;
}

// The keywords Detector() takes, for its docstring: every row of the table.
std::string option_help() {
    std::string s;
    for (const DetectorOption& option : detector_options())
        s += "  " + std::string(option.name) + " (default " + std::string(option.default_text) + "): " + std::string(option.help) + "\n";
    return s;
}

// "uint8 array of shape (480, 640, 3)", for messages.
std::string describe(const py::array& a) {
    std::string s = py::str(a.dtype()).cast<std::string>() + " array of shape (";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

constexpr const char* kExpected =
    "a numpy uint8 array of shape (H, W, 3) (BGR), (H, W, 4) (BGRA) or (H, W) (grey, mode 'april')";

std::string number(double v, const char* format = "%.2f") {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string code_repr(const CodeRead& r) {
    return "CodeRead(id=" + std::to_string(r.id) + ", hamming=" + std::to_string(r.hamming) + ", margin=" + number(r.margin, "%.1f") + ")";
}

py::array_t<double> matrix(const double* values, py::ssize_t rows, py::ssize_t cols) {
    py::array_t<double> out(rows == 1 ? std::vector<py::ssize_t>{cols} : std::vector<py::ssize_t>{rows, cols});
    std::copy(values, values + rows * cols, out.mutable_data());
    return out;
}

}  // namespace

// The frame as a cv::Mat over the array's own memory, when its rows are
// whole runs of pixels; else `keep` takes a C-contiguous copy, once.
cv::Mat frame_mat(py::handle frame, bool chroma, py::array& keep) {
    if (!py::isinstance<py::array>(frame))
        throw py::type_error(std::string("frame must be ") + kExpected + ", not " +
                             py::str(py::type::of(frame).attr("__name__")).cast<std::string>());
    keep = py::reinterpret_borrow<py::array>(frame);
    const auto bad = [&](const std::string& expected, const char* got) {
        return py::value_error(expected + "; got " + got + describe(keep));
    };
    const std::string expected = std::string("frame must be ") + kExpected;
    if (!keep.dtype().is(py::dtype::of<std::uint8_t>())) throw bad(expected, "");
    const py::ssize_t nd = keep.ndim();
    if (nd != 2 && nd != 3) throw bad(expected, "");
    const py::ssize_t depth = nd == 2 ? 1 : keep.shape(2);
    if (depth != 1 && depth != 3 && depth != 4) throw bad(expected, "");
    const int channels = static_cast<int>(depth);
    if (keep.shape(0) == 0 || keep.shape(1) == 0) throw bad(expected, "an empty ");
    // cv::Mat counts rows and columns in int.
    constexpr py::ssize_t kMaxSide = std::numeric_limits<int>::max();
    if (keep.shape(0) > kMaxSide || keep.shape(1) * channels > kMaxSide) throw bad(expected, "too large a frame, ");
    if (chroma && channels == 1)
        throw bad("mode 'chroma' needs a colour frame, a numpy uint8 array of shape (H, W, 3) (BGR) or (H, W, 4) (BGRA)", "");
    const py::ssize_t pixel = channels;
    const bool rows_whole = keep.strides(nd - 1) == 1 && (nd == 2 || keep.strides(1) == pixel) &&
                            keep.strides(0) >= keep.shape(1) * pixel;
    if (!rows_whole) keep = py::array_t<std::uint8_t, py::array::c_style>::ensure(keep);
    if (!keep) throw py::error_already_set();
    return cv::Mat(static_cast<int>(keep.shape(0)), static_cast<int>(keep.shape(1)), CV_8UC(channels),
                   const_cast<void*>(keep.data()), static_cast<std::size_t>(keep.strides(0)));
}

void bind_detect(py::module_& m) {
    py::class_<CodeRead>(m, "CodeRead", "One channel's decode: the code's id, the bits corrected, libapriltag's decision margin.")
        .def_readonly("id", &CodeRead::id)
        .def_readonly("hamming", &CodeRead::hamming)
        .def_readonly("margin", &CodeRead::margin)
        .def("__repr__", &code_repr);

    const auto pose_repr = [](const PoseSolution& p) {
        return "Pose(t=(" + number(p.t[0], "%.4f") + ", " + number(p.t[1], "%.4f") + ", " + number(p.t[2], "%.4f") +
               "), error=" + number(p.error, "%.3g") + ")";
    };
    py::class_<PoseSolution>(m, "PoseSolution", "One pose of a tag: R, t and its object-space error.")
        .def_property_readonly("R", [](const PoseSolution& p) { return matrix(p.R.val, 3, 3); }, "3x3 rotation, numpy float64")
        .def_property_readonly("t", [](const PoseSolution& p) { return matrix(p.t.val, 1, 3); },
                               "translation in metres, numpy float64 (3,)")
        .def_readonly("error", &PoseSolution::error)
        .def("__repr__", pose_repr);
    py::class_<Pose, PoseSolution>(m, "Pose",
                     "A tag's pose in the camera frame (x_camera = R x_tag + t): the tag's x right, y down, z into the tag;\n"
                     "t its centre in metres; error libapriltag's object-space error; alternative the other solution of\n"
                     "a square's planar ambiguity (a PoseSolution), or None.")
        .def_property_readonly("alternative", [](const Pose& p) { return p.alternative; })
        .def("__repr__", pose_repr);

    py::class_<Detection>(m, "Detection", "One tag found in a frame.")
        .def_readonly("family", &Detection::family)
        .def_property_readonly("a", [](const Detection& d) { return d.a; }, "code A (on a*; in april mode the grey code)")
        .def_property_readonly("b", [](const Detection& d) { return d.b; },
                               "code B (on b*), or None in april mode and where it could not be read")
        .def_property_readonly(
            "corners",
            [](const Detection& d) {
                double xy[8];
                for (int i = 0; i < 4; ++i) xy[2 * i] = d.corners[static_cast<std::size_t>(i)].x, xy[2 * i + 1] = d.corners[static_cast<std::size_t>(i)].y;
                return matrix(xy, 4, 2);
            },
            "the four corners in pixels (OpenCV's convention: pixel i's centre at i), libapriltag's order, numpy float64 (4, 2)")
        .def_property_readonly("centre", [](const Detection& d) { return py::make_tuple(d.centre.x, d.centre.y); }, "(x, y) in pixels")
        .def_property_readonly("homography", [](const Detection& d) { return matrix(d.homography.val, 3, 3); },
                               "tag coordinates (-1..1 across the border, libapriltag's) to pixels, numpy float64 (3, 3)")
        .def_property_readonly("pose", [](const Detection& d) { return d.pose; },
                               "Pose, when the detector has a camera and a tag size; else None")
        .def_readonly("no_pose", &Detection::no_pose, "why there is no pose though the detector has a camera and size; else ''")
        .def("__repr__", [](const Detection& d) {
            std::string s = "Detection(family='" + d.family + "', a=" + std::to_string(d.a.id) +
                            ", b=" + (d.b ? std::to_string(d.b->id) : "None") + ", centre=(" + number(d.centre.x) + ", " +
                            number(d.centre.y) + ")";
            if (d.pose) s += ", t=(" + number(d.pose->t[0], "%.4f") + ", " + number(d.pose->t[1], "%.4f") + ", " + number(d.pose->t[2], "%.4f") + ")";
            return s + ")";
        });

    static const std::string detector_doc =
        "Detector(family='tag36h11', **options)\n\n"
        "family: one family, or several separated by commas or spaces ('tag36h11 tag25h9'): one search,\n"
        "each quad decoded against every family; Detection.family says whose.\n"
        "Finds ChromaTags (mode 'chroma') or plain AprilTags (mode 'april') in frames.\n"
        "Options, by DetectorOptions' names:\n" +
        option_help() +
        "  camera=(fx, fy, cx, cy) in pixels (OpenCV's convention), distortion=(k1, k2, p1, p2[, k3...]) and\n"
        "  tag_size_m, tag_sizes_m={id: size} (camera and size: each detection's pose).\n"
        "An unknown option is a TypeError, a bad value a ValueError or TypeError naming it.\n"
        "Calls on one Detector take turns; use one Detector per thread to detect side by side.";
    py::class_<DetectStats>(m, "DetectStats", "What the detector saw besides its detections (Detector.last_stats).")
        .def_readonly("quads_a", &DetectStats::quads_a)
        .def_readonly("rejected_b", &DetectStats::rejected_b)
        .def_readonly("a_only", &DetectStats::a_only)
        .def_readonly("rejected_rotation", &DetectStats::rejected_rotation)
        .def_readonly("regions", &DetectStats::regions, "regions the first step searched")
        .def_readonly("searched", &DetectStats::searched, "their share of the frame")
        .def_readonly("averaged", &DetectStats::averaged, "of them, searched on block means")
        .def_readonly("retried", &DetectStats::retried, "of them, undecoded ones that lightness, full_resolution or grown searched again")
        .def_readonly("code_b_regions", &DetectStats::code_b_regions)
        .def_readonly("found_by_code_b", &DetectStats::found_by_code_b)
        .def_property_readonly(
            "passes",
            [](const DetectStats& s) {
                py::list out;
                for (const PassStats& p : s.passes) {
                    py::dict d;
                    d["pass"] = p.pass, d["channel"] = p.channel, d["regions"] = p.regions, d["searched"] = p.searched;
                    d["averaged"] = p.averaged, d["undecoded"] = p.undecoded, d["found"] = p.found;
                    out.append(d);
                }
                return out;
            },
            "every pass run, in order: dicts of pass, channel, regions, searched, averaged, undecoded, found")
        .def("__repr__", [](const DetectStats& s) {
            return "DetectStats(regions=" + std::to_string(s.regions) + ", searched=" + number(s.searched, "%.3f") +
                   ", retried=" + std::to_string(s.retried) + ", passes=" + std::to_string(s.passes.size()) + ")";
        });

    py::class_<PyDetector>(m, "Detector", detector_doc.c_str())
        .def(py::init([](const std::string& family, const py::kwargs& kwargs) {
                 const DetectorOptions options = parse_options(kwargs);
                 // One family, or several separated by commas or spaces (as pupil-apriltags' families).
                 std::vector<const ChromaFamily*> families;
                 std::string name;
                 for (const char c : family + " ") {
                     if (c != ',' && c != ' ') {
                         name += c;
                         continue;
                     }
                     if (!name.empty()) families.push_back(&ChromaFamily::get(name));
                     name.clear();
                 }
                 if (families.empty()) throw py::value_error("family must name at least one family");
                 auto d = std::make_unique<PyDetector>();
                 d->detector = std::make_unique<Detector>(families, options);
                 return d;
             }),
             py::arg("family") = "tag36h11")
        .def_property_readonly("family", [](const PyDetector& d) { return d.detector->family().name(); }, "the first family")
        .def_property_readonly(
            "families",
            [](const PyDetector& d) {
                std::vector<std::string> names;
                for (const ChromaFamily* f : d.detector->families()) names.push_back(f->name());
                return names;
            },
            "every family searched, in order")
        .def_property_readonly("options", [](const PyDetector& d) { return options_dict(d.detector->options()); },
                               "every option's value, defaults included, as a dict")
        .def_property_readonly(
            "last_stats",
            [](PyDetector& d) {
                const std::lock_guard lock(d.mutex);
                return d.stats;
            },
            "DetectStats of the last detect() call")
        .def(
            "detect",
            [](PyDetector& self, py::handle frame) {
                py::array keep;  // holds the pixels while the GIL is released
                const cv::Mat mat = frame_mat(frame, self.detector->options().mode == TagMode::chroma, keep);
                std::vector<Detection> found;
                {
                    py::gil_scoped_release release;
                    const std::lock_guard lock(self.mutex);
                    found = self.detector->detect(mat, &self.stats);
                }
                return found;
            },
            py::arg("frame"),
            "detect(frame) -> list[Detection]\n\n"
            "frame: numpy uint8 array, (H, W, 3) BGR as OpenCV gives it, (H, W, 4) BGRA, or (H, W) grey\n"
            "(mode 'april'). Read in place when each row is contiguous (a C-contiguous array, or rows\n"
            "sliced from one); any other layout is copied once. Anything else raises ValueError naming\n"
            "the shape and dtype expected. The GIL is released while the detector runs.")
        .def("__repr__", [](const PyDetector& d) {
            const DetectorOptions& o = d.detector->options();
            return "Detector(family='" + d.detector->family().name() + "', mode='" +
                   to_string(o.mode) + "', channel='" + to_string(o.channel) + "')";
        });

    py::class_<PyTracker>(m, "Tracker",
                          "Tracker(detector, *, whole_every=8, margin=0.5): detection in a sequence, each frame's tags\n"
                          "confirmed in the next where their motion takes them, the rest searched for round there, the\n"
                          "whole frame every whole_every frames (a tag coming into view is found at most whole_every - 1\n"
                          "frames late). The detector's calls take turns with the tracker's.")
        .def(py::init([](py::object detector, int whole_every, double margin) {
                 if (!py::isinstance<PyDetector>(detector))
                     throw py::type_error("detector must be a chromatag.Detector, not " + type_of(detector));
                 TrackOptions o;
                 o.whole_every = whole_every;
                 o.margin = margin;
                 auto t = std::make_unique<PyTracker>();
                 t->owner = detector;
                 t->detector = &detector.cast<PyDetector&>();
                 t->tracker = std::make_unique<Tracker>(*t->detector->detector, o);
                 return t;
             }),
             py::arg("detector"), py::kw_only(), py::arg("whole_every") = TrackOptions{}.whole_every,
             py::arg("margin") = TrackOptions{}.margin)
        .def(
            "detect",
            [](PyTracker& self, py::handle frame) {
                py::array keep;
                const cv::Mat mat = frame_mat(frame, self.detector->detector->options().mode == TagMode::chroma, keep);
                return track(self, mat);
            },
            py::arg("frame"),
            "detect(frame) -> list[Detection]: the sequence's next frame, as Detector.detect takes it")
        .def_property_readonly(
            "searched", [](const PyTracker& t) { return t.searched ? py::object(py::str(to_string(*t.searched))) : py::object(py::none()); },
            "how the last frame was searched: 'whole' or 'tracked' (None before the first)")
        .def("reset", [](PyTracker& t) { t.tracker->reset(); }, "forget the sequence: the next frame is searched whole");
}

std::vector<Detection> track(PyTracker& t, const cv::Mat& frame) {
    std::vector<Detection> found;
    py::gil_scoped_release release;
    const std::lock_guard lock(t.detector->mutex);
    Searched how{};
    found = t.tracker->detect(frame, &t.detector->stats, &how);
    t.searched = how;
    return found;
}

}  // namespace chromatag::python
