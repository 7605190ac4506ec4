// A camera calibrated from views of a board: OpenCV's calibrateCamera on
// the views with enough of the board's tags.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "chromatag/calibrate.hpp"
#include "common/text.hpp"

namespace chromatag {
namespace {

constexpr double kSameViewPx = 2;

// Whether view i is view 0 again: over the board points both hold (at
// least two tags' worth), the homography that best maps view 0's onto
// view i's moves none of them more than kSameViewPx. Fitted over every
// point, it averages the corners' noise away, so noisy copies of one frame
// are still one view.
bool same_place(const std::vector<cv::Point2f>& image0, const std::vector<cv::Point3f>& object0,
                const std::vector<cv::Point2f>& image, const std::vector<cv::Point3f>& object) {
    std::vector<cv::Point2f> from, to;
    for (std::size_t k = 0; k < object.size(); ++k)
        for (std::size_t j = 0; j < object0.size(); ++j)
            if (object0[j] == object[k]) {
                from.push_back(image0[j]), to.push_back(image[k]);
                break;
            }
    if (from.size() < 8) return false;
    const cv::Mat H = cv::findHomography(from, to, 0);
    if (H.empty()) return false;
    std::vector<cv::Point2f> moved;
    cv::perspectiveTransform(from, moved, H);
    for (std::size_t k = 0; k < from.size(); ++k)
        if (cv::norm(moved[k] - from[k]) > kSameViewPx) return false;
    return true;
}

bool same_view(const std::vector<std::vector<cv::Point2f>>& image, const std::vector<std::vector<cv::Point3f>>& object) {
    for (std::size_t i = 1; i < image.size(); ++i)
        if (!same_place(image[0], object[0], image[i], object[i])) return false;
    return true;
}

}  // namespace

int Calibration::used_views() const {
    int n = 0;
    for (const CalibrationView& v : views) n += v.used;
    return n;
}

Calibration calibrate_camera(const std::vector<BoardView>& views, cv::Size image_size, const CalibrationOptions& options) {
    if (image_size.width < 1 || image_size.height < 1)
        throw std::invalid_argument("calibration needs the frames' size");
    if (options.min_tags < 1) throw std::invalid_argument("calibration needs at least 1 tag a view");
    if (options.min_views < 3) throw std::invalid_argument("calibration needs at least 3 views");

    Calibration c;
    c.flags = options.flags;
    std::vector<std::vector<cv::Point3f>> object_points;
    std::vector<std::vector<cv::Point2f>> image_points;
    std::vector<std::size_t> used;  // index into views of each view calibrated on
    for (std::size_t i = 0; i < views.size(); ++i) {
        CalibrationView cv_view;
        cv_view.tags = views[i].tag_count();
        if (cv_view.tags < options.min_tags) {
            cv_view.skipped = std::to_string(cv_view.tags) + " of the board's tags, " + std::to_string(options.min_tags) +
                              " needed";
        } else {
            cv_view.used = true;
            object_points.push_back(views[i].object_points);
            image_points.push_back(views[i].image_points);
            used.push_back(i);
        }
        c.views.push_back(cv_view);
    }
    const int usable = static_cast<int>(used.size()), total = static_cast<int>(views.size());
    if (usable < options.min_views)
        throw CalibrationError(std::to_string(usable) + " usable frame" + (usable == 1 ? "" : "s") + " of " +
                                   std::to_string(total) + " (a frame needs " + std::to_string(options.min_tags) +
                                   " of the board's tags), calibration needs " + std::to_string(options.min_views),
                               usable, total, options.min_views);

    if (same_view(image_points, object_points))
        throw DegenerateCalibration("the " + std::to_string(usable) +
                                    " usable frames show the board in one place (a homography moves the first's corners onto"
                                    " each frame's within " + text::format("%g", kSameViewPx) +
                                    " px): calibration needs views from several angles");

    cv::Mat K = cv::Mat::eye(3, 3, CV_64F), dist;  // CALIB_FIX_ASPECT_RATIO takes its ratio from K
    std::vector<cv::Mat> rvecs, tvecs;
    cv::Mat std_intrinsics, std_extrinsics, per_view;
    c.rms_px = cv::calibrateCamera(object_points, image_points, image_size, K, dist, rvecs, tvecs, std_intrinsics,
                                   std_extrinsics, per_view, options.flags, kCalibrationCriteria);
    if (!std::isfinite(c.rms_px)) throw std::runtime_error("calibration did not converge");
    K.convertTo(K, CV_64F);
    dist.convertTo(dist, CV_64F);
    c.camera.matrix = cv::Matx33d(K.ptr<double>());
    // As many coefficients as the flags' model has (OpenCV may hand back 14, the rest 0).
    const std::size_t model = (options.flags & cv::CALIB_TILTED_MODEL)       ? 14
                              : (options.flags & cv::CALIB_THIN_PRISM_MODEL) ? 12
                              : (options.flags & cv::CALIB_RATIONAL_MODEL)   ? 8
                                                                             : 5;
    c.camera.distortion.assign(dist.ptr<double>(), dist.ptr<double>() + std::min(model, dist.total()));
    c.camera.image_size = image_size;
    // Views too alike give a camera no detection could use (fx 2.7e7 from
    // three copies of a frame): refused rather than written.
    const auto& M = c.camera.matrix;
    std::string problem;
    try {
        check_camera(c.camera);
    } catch (const std::invalid_argument& e) {
        problem = e.what();
    }
    if (problem.empty() && !(M(0, 2) < image_size.width && M(1, 2) < image_size.height))
        problem = text::format("its principal point (%g, %g) lies outside the frame", M(0, 2), M(1, 2));
    if (!problem.empty())
        throw DegenerateCalibration("the calibration is degenerate: " + problem +
                                    "; the frames need more varied views of the board (angles, distances, places in the frame)");
    per_view.convertTo(per_view, CV_64F);
    for (std::size_t k = 0; k < used.size(); ++k) {
        CalibrationView& v = c.views[used[k]];
        v.rms_px = per_view.at<double>(static_cast<int>(k));
        v.rvec = cv::Vec3d(rvecs[k].ptr<double>());
        v.tvec = cv::Vec3d(tvecs[k].ptr<double>());
    }
    return c;
}

}  // namespace chromatag
