// A frame's detections matched to a board, and the board's pose from them.
#include <cmath>
#include <map>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "chromatag/calibrate.hpp"
#include "common/text.hpp"

namespace chromatag {

void check_camera(const Camera& camera) {
    const cv::Matx33d& K = camera.matrix;
    const auto focal_ok = [](double f) { return f >= 1 && f <= 1e6; };  // false for NaN
    const auto centre_ok = [](double c) { return c > 0 && c <= 1e6; };
    if (!focal_ok(K(0, 0)) || !focal_ok(K(1, 1)))
        throw std::invalid_argument(text::format("camera focal lengths fx and fy must be 1 to 1000000 pixels (fx %g, fy %g)",
                                                 K(0, 0), K(1, 1)));
    if (!centre_ok(K(0, 2)) || !centre_ok(K(1, 2)))
        throw std::invalid_argument(text::format(
            "camera principal point cx and cy must be positive and at most 1000000 pixels (cx %g, cy %g)", K(0, 2), K(1, 2)));
    if (K(0, 1) != 0 || K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
        throw std::invalid_argument("a camera matrix must be [fx 0 cx; 0 fy cy; 0 0 1]");
    const std::size_t n = camera.distortion.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
        throw std::invalid_argument("a camera has 0, 4, 5, 8, 12 or 14 distortion coefficients, not " + std::to_string(n));
    for (double d : camera.distortion)
        if (!std::isfinite(d) || std::abs(d) > 1e6)
            throw std::invalid_argument(text::format("distortion coefficient %g is not a usable number", d));
}

BoardView match_board(const Board& board, const std::vector<Detection>& detections) {
    std::map<std::uint32_t, int> index;  // code A to Board::tags index
    for (std::size_t i = 0; i < board.tags.size(); ++i) index[board.tags[i].spec.a] = static_cast<int>(i);
    // First the detections each board tag has, so that one seen twice is told apart.
    std::map<int, std::vector<const Detection*>> seen;
    BoardView v;
    for (const Detection& d : detections) {
        const auto it = d.a.id >= 0 ? index.find(static_cast<std::uint32_t>(d.a.id)) : index.end();
        if (it == index.end()) {
            ++v.not_on_board;
            continue;
        }
        if (d.b && static_cast<std::uint32_t>(d.b->id) != board.tags[static_cast<std::size_t>(it->second)].spec.b) {
            ++v.code_b_mismatch;
            continue;
        }
        seen[it->second].push_back(&d);
    }
    for (const Detection& d : detections) {
        const auto it = d.a.id >= 0 ? index.find(static_cast<std::uint32_t>(d.a.id)) : index.end();
        if (it == index.end()) continue;
        const auto s = seen.find(it->second);
        if (s == seen.end()) continue;  // its code B disagreed
        if (s->second.size() > 1) {
            if (s->second.front() == &d) v.repeated += static_cast<int>(s->second.size());
            continue;
        }
        if (s->second.front() != &d) continue;
        const BoardTag& t = board.tags[static_cast<std::size_t>(it->second)];
        v.tags.push_back(it->second);
        for (std::size_t k = 0; k < 4; ++k) {
            v.object_points.emplace_back(static_cast<float>(t.corners[k].x), static_cast<float>(t.corners[k].y),
                                         static_cast<float>(t.corners[k].z));
            // Detections put pixel i's centre at i + 0.5 (libapriltag's
            // coordinates); OpenCV's camera models put it at i.
            v.image_points.emplace_back(static_cast<float>(d.corners[k].x - 0.5), static_cast<float>(d.corners[k].y - 0.5));
        }
    }
    return v;
}

namespace {

double rms_reprojection(const BoardView& view, const Camera& camera, const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(view.object_points, rvec, tvec, camera.matrix, camera.distortion, projected);
    double sum = 0;
    for (std::size_t i = 0; i < projected.size(); ++i) {
        const cv::Point2f e = projected[i] - view.image_points[i];
        sum += e.dot(e);
    }
    return projected.empty() ? 0 : std::sqrt(sum / static_cast<double>(projected.size()));
}

bool finite(const cv::Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

std::optional<BoardPose> estimate_board_pose(const BoardView& view, const Camera& camera) {
    check_camera(camera);
    if (view.object_points.size() < 4) return std::nullopt;
    // IPPE is exact for a plane, and it picks the better of a plane's two
    // solutions; the others are for a solver that fails on degenerate input.
    cv::Vec3d rvec, tvec;
    bool solved = false;
    for (const int method : {cv::SOLVEPNP_IPPE, cv::SOLVEPNP_SQPNP, cv::SOLVEPNP_ITERATIVE}) {
        try {
            solved = cv::solvePnP(view.object_points, view.image_points, camera.matrix, camera.distortion, rvec, tvec,
                                  false, method) &&
                     finite(rvec) && finite(tvec) && tvec[2] > 0;
        } catch (const cv::Exception&) {
            solved = false;
        }
        if (solved) break;
    }
    if (!solved) return std::nullopt;
    cv::solvePnPRefineLM(view.object_points, view.image_points, camera.matrix, camera.distortion, rvec, tvec);
    if (!finite(rvec) || !finite(tvec)) return std::nullopt;
    BoardPose p;
    p.rvec = rvec;
    p.tvec = tvec;
    cv::Rodrigues(rvec, p.R);
    p.rms_px = rms_reprojection(view, camera, rvec, tvec);
    p.tags = view.tag_count();
    return p;
}

}  // namespace chromatag
