// A frame's detections matched to a board, and the board's pose from them.
#include <cmath>
#include <map>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "chromatag/calibrate.hpp"

namespace chromatag {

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
            v.image_points.emplace_back(static_cast<float>(d.corners[k].x), static_cast<float>(d.corners[k].y));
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
