// Views of a printed target through a known camera: ViewRenderer and
// simulate_view (simulate.hpp), for calibration and pose with an exact truth.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "chromatag/simulate.hpp"

namespace chromatag::python {
namespace {

// The camera stages of a capture; its geometry fields are the pose's here.
Capture capture_of(const std::string& illuminant, bool white_balance, py::handle exposure_ev, py::handle blur_sigma_px,
                   py::handle noise, bool bayer, py::handle jpeg_quality) {
    Capture c;
    c.name = "view";
    if (illuminant == "D65") c.illuminant = Illuminant::d65;
    else if (illuminant == "A") c.illuminant = Illuminant::a;
    else if (illuminant == "F11") c.illuminant = Illuminant::f11;
    else throw py::value_error("illuminant must be 'D65', 'A' or 'F11' (got '" + illuminant + "')");
    c.white_balance = white_balance;
    c.exposure_ev = finite_number(exposure_ev, "exposure_ev");
    c.blur_sigma_px = finite_number(blur_sigma_px, "blur_sigma_px");
    c.noise = finite_number(noise, "noise");
    c.bayer = bayer;
    c.jpeg_quality = static_cast<int>(whole_number(jpeg_quality, "jpeg_quality", 0, 100));
    return c;
}

// What a view is of and from; the library checks the rest (px_per_mm's
// range, the pose, the capture's ranges) and names what is wrong.
struct View {
    py::array keep;  // holds the print's pixels while the GIL is released
    cv::Mat print;
    double px_per_mm = 0;
    cv::Vec3d rvec, tvec;
    std::uint64_t seed = 0;
    Capture capture;
};

View view_of(py::handle print, py::handle px_per_mm, py::handle rvec, py::handle tvec, py::handle seed, Capture capture) {
    View v;
    v.print = bgr_input(print, "print", v.keep);
    v.px_per_mm = finite_number(px_per_mm, "px_per_mm");
    v.rvec = vec3_input(rvec, "rvec");
    v.tvec = vec3_input(tvec, "tvec");
    v.seed = static_cast<std::uint64_t>(whole_number(seed, "seed", 0, std::numeric_limits<long long>::max()));
    v.capture = std::move(capture);
    return v;
}

void check_size(const Camera& camera) {
    if (camera.image_size.area() <= 0) throw py::value_error("camera: a view needs the camera's image_size");
}

constexpr const char* kRenderArgs =
    "print: numpy uint8 (H, W, 3), BGR sRGB: the target as a white-balanced camera sees it face on (a page\n"
    "as chromatag.frames() reads generate()'s PNG), at px_per_mm pixels a millimetre. The target's frame:\n"
    "origin at the print's top-left corner (the outer corner of pixel (0, 0)), x right, y down, z into\n"
    "the print, metres; (rvec, tvec) take its points into the camera's frame, as cv2.solvePnP and\n"
    "cv2.projectPoints have it. Then the camera's stages: illuminant ('D65', 'A', 'F11'), white_balance\n"
    "(on the paper), exposure_ev, blur_sigma_px, noise (0-1, linear), bayer (RGGB, demosaiced) and\n"
    "jpeg_quality (0: none). Returns the frame, numpy uint8 (height, width, 3) BGR; the same arguments and\n"
    "seed give the same bytes. Bad values raise ValueError naming them. The GIL is released meanwhile.";

}  // namespace

void bind_simulate(py::module_& m) {
    static const std::string renderer_doc =
        std::string("ViewRenderer(camera, supersample=3)\n\n"
                    "Renders views of a printed, planar target through one Camera (its matrix, distortion and\n"
                    "image_size, which must be known): each pixel averages supersample x supersample samples (1-8),\n"
                    "whose rays are undistorted once, here, so that each view after costs only the sampling.\n"
                    "docs/simulation.md describes the model.\n\n"
                    "render(print, px_per_mm, rvec, tvec, *, seed=0, illuminant='D65', white_balance=True,\n"
                    "       exposure_ev=0, blur_sigma_px=0, noise=0, bayer=False, jpeg_quality=0)\n") +
        kRenderArgs;
    py::class_<ViewRenderer>(m, "ViewRenderer", renderer_doc.c_str())
        .def(py::init([](const Camera& camera, py::handle supersample) {
                 const int s = static_cast<int>(whole_number(supersample, "supersample", 1, 8));
                 check_size(camera);
                 py::gil_scoped_release release;
                 return std::make_unique<ViewRenderer>(camera, s);
             }),
             py::arg("camera"), py::arg("supersample") = 3)
        .def_property_readonly("camera", &ViewRenderer::camera)
        .def_property_readonly("supersample", &ViewRenderer::supersample)
        .def(
            "render",
            [](const ViewRenderer& self, py::handle print, py::handle px_per_mm, py::handle rvec, py::handle tvec, py::handle seed,
               const std::string& illuminant, bool white_balance, py::handle exposure_ev, py::handle blur_sigma_px, py::handle noise,
               bool bayer, py::handle jpeg_quality) {
                const View v = view_of(print, px_per_mm, rvec, tvec, seed,
                                       capture_of(illuminant, white_balance, exposure_ev, blur_sigma_px, noise, bayer, jpeg_quality));
                cv::Mat frame;
                {
                    py::gil_scoped_release release;
                    frame = self.render(v.print, v.px_per_mm, v.rvec, v.tvec, v.capture, v.seed);
                }
                return image_array(frame);
            },
            py::arg("print"), py::arg("px_per_mm"), py::arg("rvec"), py::arg("tvec"), py::kw_only(), py::arg("seed") = 0,
            py::arg("illuminant") = "D65", py::arg("white_balance") = true, py::arg("exposure_ev") = 0, py::arg("blur_sigma_px") = 0,
            py::arg("noise") = 0, py::arg("bayer") = false, py::arg("jpeg_quality") = 0, kRenderArgs)
        .def("__repr__", [](const ViewRenderer& r) {
            return "ViewRenderer(camera=" + py::repr(py::cast(r.camera())).cast<std::string>() +
                   ", supersample=" + std::to_string(r.supersample()) + ")";
        });

    static const std::string view_doc =
        std::string("simulate_view(print, px_per_mm, camera, rvec, tvec, *, seed=0, illuminant='D65', white_balance=True,\n"
                    "              exposure_ev=0, blur_sigma_px=0, noise=0, bayer=False, jpeg_quality=0)\n\n"
                    "One view through a ViewRenderer(camera) made for it (3x3 samples a pixel); for many views of one\n"
                    "camera, make the ViewRenderer once.\n") +
        kRenderArgs;
    m.def(
        "simulate_view",
        [](py::handle print, py::handle px_per_mm, const Camera& camera, py::handle rvec, py::handle tvec, py::handle seed,
           const std::string& illuminant, bool white_balance, py::handle exposure_ev, py::handle blur_sigma_px, py::handle noise,
           bool bayer, py::handle jpeg_quality) {
            const View v = view_of(print, px_per_mm, rvec, tvec, seed,
                                   capture_of(illuminant, white_balance, exposure_ev, blur_sigma_px, noise, bayer, jpeg_quality));
            check_size(camera);
            cv::Mat frame;
            {
                py::gil_scoped_release release;
                frame = simulate_view(v.print, v.px_per_mm, camera, v.rvec, v.tvec, v.capture, v.seed);
            }
            return image_array(frame);
        },
        py::arg("print"), py::arg("px_per_mm"), py::arg("camera"), py::arg("rvec"), py::arg("tvec"), py::kw_only(), py::arg("seed") = 0,
        py::arg("illuminant") = "D65", py::arg("white_balance") = true, py::arg("exposure_ev") = 0, py::arg("blur_sigma_px") = 0,
        py::arg("noise") = 0, py::arg("bayer") = false, py::arg("jpeg_quality") = 0, view_doc.c_str());
}

}  // namespace chromatag::python
