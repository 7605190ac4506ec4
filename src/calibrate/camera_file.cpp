// The camera file: OpenCV's calibration sample layout in FileStorage YAML,
// written from a calibration and read back with every field checked.
#include <cmath>

#include <opencv2/core/persistence.hpp>

#include "chromatag/calibrate.hpp"
#include "chromatag/io.hpp"
#include "io/filestorage_text.hpp"

namespace chromatag {

std::string camera_yaml(const Calibration& c, const Board& board, const std::string& calibration_time) {
    cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!calibration_time.empty()) fs << "calibration_time" << calibration_time;
    const int used = c.used_views();
    fs << "nr_of_frames" << used;
    fs << "image_width" << c.camera.image_size.width << "image_height" << c.camera.image_size.height;
    fs << "board_width" << board.grid.cols << "board_height" << board.grid.rows;
    fs << "square_size" << board.tag_size_m;
    fs << "flags" << c.flags << "fisheye_model" << 0;
    fs << "camera_matrix" << cv::Mat(c.camera.matrix);
    fs << "distortion_coefficients" << cv::Mat(c.camera.distortion, true).reshape(1, static_cast<int>(c.camera.distortion.size()));
    fs << "avg_reprojection_error" << c.rms_px;
    cv::Mat errors(used, 1, CV_64F), extrinsics(used, 6, CV_64F);
    int row = 0;
    for (const CalibrationView& v : c.views) {
        if (!v.used) continue;
        errors.at<double>(row) = v.rms_px;
        for (int k = 0; k < 3; ++k) {
            extrinsics.at<double>(row, k) = v.rvec[k];
            extrinsics.at<double>(row, 3 + k) = v.tvec[k];
        }
        ++row;
    }
    fs << "per_view_reprojection_errors" << errors;
    fs << "extrinsic_parameters" << extrinsics;
    return fs.releaseAndGetString();
}

namespace {

// The most values a camera file's matrix has: per-view errors, one a frame.
constexpr long long kMaxMatrixValues = 1000000;

class Fields {
public:
    Fields(const cv::FileNode& root, const std::string& where) : root_(root), where_(where) {}

    [[noreturn]] void fail(const std::string& field, const std::string& why) const {
        throw ReadError(where_ + ": camera field " + field + " " + why);
    }
    bool has(const char* key) const { return !root_[key].empty() && !root_[key].isNone(); }
    cv::FileNode node(const char* key) const {
        const cv::FileNode n = root_[key];
        if (n.empty() || n.isNone()) fail(key, "is missing");
        return n;
    }
    int whole(const char* key, int lo, int hi) const {
        const cv::FileNode n = node(key);
        if (!n.isInt()) fail(key, "is not a whole number");
        const int v = static_cast<int>(n);
        if (v < lo || v > hi) fail(key, "is " + std::to_string(v) + ", not " + std::to_string(lo) + "-" + std::to_string(hi));
        return v;
    }
    double number(const char* key, bool positive) const {
        const cv::FileNode n = node(key);
        if (!n.isReal() && !n.isInt()) fail(key, "is not a number");
        const double v = static_cast<double>(n);
        if (!std::isfinite(v) || v < 0 || (positive && v == 0))
            fail(key, positive ? "must be a positive number" : "must be a number, 0 or more");
        return v;
    }
    // An opencv-matrix of doubles, rows x cols (-1: any).
    cv::Mat matrix(const char* key, int rows, int cols) const {
        const cv::FileNode n = node(key);
        if (!n.isMap() || n["data"].empty()) fail(key, "is not an opencv-matrix");
        // Its size checked before OpenCV allocates it: a rows or cols that is
        // not a number reads as anything (a fuzzed file asked for 51 GB).
        const cv::FileNode rows_node = n["rows"], cols_node = n["cols"], data = n["data"];
        if (!rows_node.isInt() || !cols_node.isInt()) fail(key, "is not an opencv-matrix (rows and cols must be whole numbers)");
        const long long rr = static_cast<int>(rows_node), cc = static_cast<int>(cols_node);
        if (rr < 0 || cc < 0 || rr * cc > kMaxMatrixValues)
            fail(key, "is " + std::to_string(rr) + "x" + std::to_string(cc) + ", not a camera file's size (at most " +
                          std::to_string(kMaxMatrixValues) + " values)");
        if (!data.isSeq() || static_cast<long long>(data.size()) != rr * cc)
            fail(key, "has " + std::to_string(data.isSeq() ? data.size() : 1) + " values, not rows x cols = " + std::to_string(rr * cc));
        cv::Mat m;
        try {
            n >> m;
        } catch (const cv::Exception& e) {
            fail(key, "is not an opencv-matrix (" + e.err + ")");
        }
        if (m.empty() && (rows != 0 && cols != 0)) fail(key, "is empty");
        if (m.channels() != 1) fail(key, "must have one channel");
        if ((rows >= 0 && m.rows != rows) || (cols >= 0 && m.cols != cols))
            fail(key, "is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) + ", not " +
                          (rows >= 0 ? std::to_string(rows) : "N") + "x" + (cols >= 0 ? std::to_string(cols) : "N"));
        m.convertTo(m, CV_64F);
        for (int r = 0; r < m.rows; ++r)
            for (int c = 0; c < m.cols; ++c)
                if (!std::isfinite(m.at<double>(r, c))) fail(key, "has a value that is not finite");
        return m;
    }

private:
    cv::FileNode root_;
    std::string where_;
};

}  // namespace

Camera parse_camera(const std::string& text, const std::string& where) {
    // YAML only: OpenCV 4.6's XML parser crashes on some broken text (the
    // camera fuzz target found `<?xml version=` at the end of the text).
    if (text.rfind("%YAML", 0) != 0)
        throw ReadError(where + ": not a camera file (OpenCV FileStorage YAML, which starts with %YAML; XML and JSON camera files are not read)");
    cv::FileStorage fs;
    io::open_filestorage_yaml(fs, text, where, "camera file", "OpenCV FileStorage YAML");
    const Fields f(fs.root(), where);
    Camera c;
    c.image_size.width = f.whole("image_width", 1, 1000000);
    c.image_size.height = f.whole("image_height", 1, 1000000);
    c.matrix = cv::Matx33d(f.matrix("camera_matrix", 3, 3).ptr<double>());
    const cv::Mat d = f.matrix("distortion_coefficients", -1, -1);
    if (d.rows != 1 && d.cols != 1 && !d.empty()) f.fail("distortion_coefficients", "must be one row or one column");
    c.distortion.assign(d.ptr<double>(), d.ptr<double>() + d.total());
    try {
        check_camera(c);
    } catch (const std::invalid_argument& e) {
        throw ReadError(where + ": " + e.what());
    }
    if (f.has("fisheye_model") && f.whole("fisheye_model", 0, 1) != 0)
        f.fail("fisheye_model", "is 1: a fisheye camera is not supported");
    if (f.has("calibration_time") && !f.node("calibration_time").isString())
        f.fail("calibration_time", "is not a string");
    if (f.has("flags")) f.whole("flags", 0, 1 << 30);
    if (f.has("board_width")) f.whole("board_width", 1, kMaxBoardSide);
    if (f.has("board_height")) f.whole("board_height", 1, kMaxBoardSide);
    if (f.has("square_size")) f.number("square_size", true);
    if (f.has("avg_reprojection_error")) f.number("avg_reprojection_error", false);
    int frames = -1;
    if (f.has("nr_of_frames")) frames = f.whole("nr_of_frames", 1, 1000000);
    for (const char* key : {"per_view_reprojection_errors", "extrinsic_parameters"}) {
        if (!f.has(key)) continue;
        if (frames < 0) f.fail(key, "is given without nr_of_frames");
        const bool extrinsic = std::string(key) == "extrinsic_parameters";
        const cv::Mat m = f.matrix(key, frames, extrinsic ? 6 : 1);
        if (!extrinsic)
            for (int i = 0; i < m.rows; ++i)
                if (m.at<double>(i) < 0) f.fail(key, "has a negative error");
    }
    return c;
}

Camera read_camera(const std::filesystem::path& path) {
    return parse_camera(read_input_text(path, "camera file"), path.string());
}

}  // namespace chromatag
