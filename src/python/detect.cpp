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

namespace chromatag::python {
namespace {

// One Detector per Python object. Its engines are its own, so calls on one
// object take turns; separate objects run side by side.
struct PyDetector {
    std::unique_ptr<Detector> detector;
    std::mutex mutex;
};

const char* channel_name(ChromaChannel c) {
    switch (c) {
    case ChromaChannel::lab_a: return "lab_a";
    case ChromaChannel::opponent_and_lightness: return "opponent+lightness";
    case ChromaChannel::opponent: break;
    }
    return "opponent";
}

bool flag(py::handle value, const char* what) {
    if (!py::isinstance<py::bool_>(value))
        throw py::type_error(std::string(what) + " must be True or False, not " +
                             py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    return value.cast<bool>();
}

std::string word(py::handle value, const char* what) {
    if (!py::isinstance<py::str>(value))
        throw py::type_error(std::string(what) + " must be a str, not " +
                             py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    return value.cast<std::string>();
}

int small_int(py::handle value, const char* what, long long lo, long long hi) {
    return static_cast<int>(whole_number(value, what, lo, hi));
}

// The ranges chromatag-detect's options admit (src/cli/detect.cpp), named
// as DetectorOptions names them; the others the library itself checks.
DetectorOptions parse_options(const py::kwargs& kwargs) {
    DetectorOptions o;
    bool tag_size_given = false;
    for (const auto& [key, value] : kwargs) {
        const std::string k = py::str(key);
        if (k == "mode") {
            const std::string w = word(value, "mode");
            const auto mode = parse_tag_mode(w);
            if (!mode) throw py::value_error("mode must be 'chroma' or 'april' (got '" + w + "')");
            o.mode = *mode == TagMode::april ? DetectMode::april : DetectMode::chroma;
        } else if (k == "channel") {
            const std::string w = word(value, "channel");
            if (w == "opponent") o.channel = ChromaChannel::opponent;
            else if (w == "lab_a") o.channel = ChromaChannel::lab_a;
            else if (w == "opponent+lightness") o.channel = ChromaChannel::opponent_and_lightness;
            else throw py::value_error("channel must be 'opponent', 'lab_a' or 'opponent+lightness' (got '" + w + "')");
        } else if (k == "min_white_black_diff") {
            if (value.is_none()) o.min_white_black_diff.reset();
            else o.min_white_black_diff = small_int(value, "min_white_black_diff", 0, 255);
        } else if (k == "region_min_diff") {
            if (value.is_none()) o.region_min_diff.reset();
            else o.region_min_diff = small_int(value, "region_min_diff", 0, 255);
        } else if (k == "threads") {
            o.threads = small_int(value, "threads", 1, 64);
        } else if (k == "quad_decimate") {
            const double v = finite_number(value, "quad_decimate");
            if (!(v >= 1 && v <= 8)) throw py::value_error("quad_decimate must be from 1 to 8 (got " + py::repr(value).cast<std::string>() + ")");
            o.quad_decimate = static_cast<float>(v);
        } else if (k == "quad_sigma") {
            o.quad_sigma = static_cast<float>(finite_number(value, "quad_sigma"));
        } else if (k == "refine_edges") {
            o.refine_edges = flag(value, "refine_edges");
        } else if (k == "refine_corners") {
            o.refine_corners = flag(value, "refine_corners");
        } else if (k == "search_regions") {
            o.search_regions = flag(value, "search_regions");
        } else if (k == "decode_sharpening") {
            o.decode_sharpening = finite_number(value, "decode_sharpening");
        } else if (k == "max_hamming") {
            o.max_hamming = small_int(value, "max_hamming", 0, 3);
        } else if (k == "pairs_only") {
            o.pairs_only = flag(value, "pairs_only");
        } else if (k == "retry_undecoded") {
            o.retry_undecoded = flag(value, "retry_undecoded");
        } else if (k == "search_code_b") {
            o.search_code_b = flag(value, "search_code_b");
        } else if (k == "average_noisy") {
            o.average_noisy = flag(value, "average_noisy");
        } else if (k == "upsample") {
            o.upsample = small_int(value, "upsample", 1, 2);
        } else if (k == "camera") {
            if (value.is_none()) {
                o.camera.reset();
                continue;
            }
            if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value) || py::len(value) != 4)
                throw py::type_error("camera must be (fx, fy, cx, cy) in pixels, or None");
            const py::sequence s = py::reinterpret_borrow<py::sequence>(value);
            o.camera = CameraIntrinsics{finite_number(s[0], "camera fx"), finite_number(s[1], "camera fy"),
                                        finite_number(s[2], "camera cx"), finite_number(s[3], "camera cy")};
        } else if (k == "tag_size_m") {
            o.tag_size_m = finite_number(value, "tag_size_m");
            tag_size_given = o.tag_size_m != 0;
        } else {
            throw py::type_error("Detector() got an unknown option '" + k + "'");
        }
    }
    // As chromatag-detect: a size without a camera gives no pose, which is
    // not what was meant.
    if (tag_size_given && !o.camera) throw py::value_error("tag_size_m gives a pose only with camera=(fx, fy, cx, cy)");
    return o;
}

py::dict options_dict(const DetectorOptions& o) {
    py::dict d;
    d["mode"] = o.mode == DetectMode::april ? "april" : "chroma";
    d["channel"] = channel_name(o.channel);
    d["min_white_black_diff"] = o.min_white_black_diff ? py::object(py::int_(*o.min_white_black_diff)) : py::object(py::none());
    d["region_min_diff"] = o.region_min_diff ? py::object(py::int_(*o.region_min_diff)) : py::object(py::none());
    d["threads"] = o.threads;
    d["quad_decimate"] = o.quad_decimate;
    d["quad_sigma"] = o.quad_sigma;
    d["refine_edges"] = o.refine_edges;
    d["refine_corners"] = o.refine_corners;
    d["search_regions"] = o.search_regions;
    d["decode_sharpening"] = o.decode_sharpening;
    d["max_hamming"] = o.max_hamming;
    d["pairs_only"] = o.pairs_only;
    d["retry_undecoded"] = o.retry_undecoded;
    d["search_code_b"] = o.search_code_b;
    d["average_noisy"] = o.average_noisy;
    d["upsample"] = o.upsample;
    d["camera"] = o.camera ? py::object(py::make_tuple(o.camera->fx, o.camera->fy, o.camera->cx, o.camera->cy))
                           : py::object(py::none());
    d["tag_size_m"] = o.tag_size_m;
    return d;
}

// "uint8 array of shape (480, 640, 3)", for messages.
std::string describe(const py::array& a) {
    std::string s = py::str(a.dtype()).cast<std::string>() + " array of shape (";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

constexpr const char* kExpected =
    "a numpy uint8 array of shape (H, W, 3) (BGR), (H, W, 4) (BGRA) or (H, W) (grey, mode 'april')";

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

void bind_detect(py::module_& m) {
    py::class_<CodeRead>(m, "CodeRead", "One channel's decode: the code's id, the bits corrected, libapriltag's decision margin.")
        .def_readonly("id", &CodeRead::id)
        .def_readonly("hamming", &CodeRead::hamming)
        .def_readonly("margin", &CodeRead::margin)
        .def("__repr__", &code_repr);

    py::class_<Pose>(m, "Pose",
                     "libapriltag's pose of a tag in the camera frame: the tag's x right, y down, z into the tag;\n"
                     "t its centre in metres; error libapriltag's object-space error of the fit.")
        .def_property_readonly("R", [](const Pose& p) { return matrix(p.R.val, 3, 3); }, "3x3 rotation, numpy float64")
        .def_property_readonly("t", [](const Pose& p) { return matrix(p.t.val, 1, 3); }, "translation in metres, numpy float64 (3,)")
        .def_readonly("error", &Pose::error)
        .def("__repr__", [](const Pose& p) {
            return "Pose(t=(" + number(p.t[0], "%.4f") + ", " + number(p.t[1], "%.4f") + ", " + number(p.t[2], "%.4f") +
                   "), error=" + number(p.error, "%.3g") + ")";
        });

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
            "the four corners in pixels, libapriltag's order, numpy float64 (4, 2)")
        .def_property_readonly("centre", [](const Detection& d) { return py::make_tuple(d.centre.x, d.centre.y); }, "(x, y) in pixels")
        .def_property_readonly("pose", [](const Detection& d) { return d.pose; },
                               "Pose, when the detector has a camera and a tag size; else None")
        .def("__repr__", [](const Detection& d) {
            std::string s = "Detection(family='" + d.family + "', a=" + std::to_string(d.a.id) +
                            ", b=" + (d.b ? std::to_string(d.b->id) : "None") + ", centre=(" + number(d.centre.x) + ", " +
                            number(d.centre.y) + ")";
            if (d.pose) s += ", t=(" + number(d.pose->t[0], "%.4f") + ", " + number(d.pose->t[1], "%.4f") + ", " + number(d.pose->t[2], "%.4f") + ")";
            return s + ")";
        });

    py::class_<PyDetector>(m, "Detector",
                           "Detector(family='tag36h11', **options)\n\n"
                           "Finds ChromaTags (mode 'chroma') or plain AprilTags (mode 'april') in frames.\n"
                           "Options, by DetectorOptions' names: mode, channel ('opponent', 'lab_a', 'opponent+lightness'),\n"
                           "min_white_black_diff, region_min_diff, threads, quad_decimate, quad_sigma, refine_edges,\n"
                           "refine_corners, search_regions, decode_sharpening, max_hamming, pairs_only, retry_undecoded,\n"
                           "search_code_b, average_noisy, upsample, camera=(fx, fy, cx, cy) in pixels and tag_size_m (both: each detection's pose).\n"
                           "An unknown option is a TypeError, a bad value a ValueError or TypeError naming it.\n"
                           "Calls on one Detector take turns; use one Detector per thread to detect side by side.")
        .def(py::init([](const std::string& family, const py::kwargs& kwargs) {
                 const DetectorOptions options = parse_options(kwargs);
                 auto d = std::make_unique<PyDetector>();
                 d->detector = std::make_unique<Detector>(ChromaFamily::get(family), options);
                 return d;
             }),
             py::arg("family") = "tag36h11")
        .def_property_readonly("family", [](const PyDetector& d) { return d.detector->family().name(); })
        .def_property_readonly("options", [](const PyDetector& d) { return options_dict(d.detector->options()); },
                               "every option's value, defaults included, as a dict")
        .def(
            "detect",
            [](PyDetector& self, py::handle frame) {
                py::array keep;  // holds the pixels while the GIL is released
                const cv::Mat mat = frame_mat(frame, self.detector->options().mode == DetectMode::chroma, keep);
                std::vector<Detection> found;
                {
                    py::gil_scoped_release release;
                    const std::lock_guard lock(self.mutex);
                    found = self.detector->detect(mat);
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
                   (o.mode == DetectMode::april ? "april" : "chroma") + "', channel='" + channel_name(o.channel) + "')";
        });
}

}  // namespace chromatag::python
