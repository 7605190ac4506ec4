#pragma once
// A board seen by a known camera (intrinsics and distortion) at a known
// pose: ground truth for board pose and calibration. Each frame pixel's
// ray (cv::undistortPoints) meets the board's plane at a point of the
// board's picture, sampled with cv::remap at twice the frame's resolution
// and averaged down, in linear light. Frame coordinates are OpenCV's (pixel centres on whole
// numbers), as the camera model's.
#include <set>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/board.hpp"
#include "chromatag/camera.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "perspective.hpp"
#include "tag_image.hpp"

class BoardViews {
public:
    // `px` picture pixels a cell. Tags are placed on whole picture pixels:
    // a board whose pitch is a whole number of cells is drawn exactly.
    BoardViews(const chromatag::Board& board, const chromatag::ChromaFamily& family, const chromatag::Palette& palette,
               const chromatag::Camera& camera, int px = 16)
        : board_(board), family_(family), palette_(palette), camera_(camera), px_(px) {
        cell_m_ = board.tag_size_m / family.width_at_border();
        margin_cells_ = 2 * family.border_offset() + 2;  // the grids beyond the size squares, then paper
        // The ray through every sample, once: it depends on the camera only.
        const cv::Size big = camera.image_size * kSuper;
        std::vector<cv::Point2f> pixels;
        pixels.reserve(static_cast<std::size_t>(big.area()));
        for (int y = 0; y < big.height; ++y)
            for (int x = 0; x < big.width; ++x)
                pixels.emplace_back((static_cast<float>(x) + 0.5f) / kSuper - 0.5f, (static_cast<float>(y) + 0.5f) / kSuper - 0.5f);
        cv::undistortPoints(pixels, rays_, camera.matrix, camera.distortion, cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 10, 1e-10));
    }

    // The board's picture, paper white, with `hidden` tags (indices into
    // Board::tags) covered by grey card.
    cv::Mat picture(const std::set<int>& hidden = {}) const {
        const cv::Size2d size = board_.size_m();
        const int w = static_cast<int>(std::ceil(size.width / cell_m_)) + 2 * (margin_cells_ - family_.border_offset());
        const int h = static_cast<int>(std::ceil(size.height / cell_m_)) + 2 * (margin_cells_ - family_.border_offset());
        cv::Mat pic(h * px_, w * px_, CV_8UC3, cv::Scalar(255, 255, 255));
        for (std::size_t i = 0; i < board_.tags.size(); ++i) {
            const chromatag::BoardTag& t = board_.tags[i];
            const cv::Mat tag = draw_grid(chromatag::compose(family_, t.spec), palette_, px_, 0);
            const cv::Point at = to_picture(t.corners[3]) - cv::Point(family_.border_offset() * px_, family_.border_offset() * px_);
            if (hidden.count(static_cast<int>(i))) pic(cv::Rect(at, tag.size())).setTo(cv::Scalar(110, 120, 115));
            else tag.copyTo(pic(cv::Rect(at, tag.size())));
        }
        return pic;
    }

    // The frame the camera sees with the board at pose (R, t): x_camera = R x_board + t.
    cv::Mat render(const cv::Matx33d& R, const cv::Vec3d& t, const cv::Mat& pic) const {
        const cv::Matx33d G(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
        const cv::Matx33d Gi = G.inv();
        const double scale = px_ / cell_m_, off = (margin_cells_ - family_.border_offset()) * px_;
        const cv::Size big = camera_.image_size * kSuper;
        cv::Mat mx(big, CV_32F), my(big, CV_32F);
        for (int y = 0; y < big.height; ++y)
            for (int x = 0; x < big.width; ++x) {
                const cv::Point2f& r = rays_[static_cast<std::size_t>(y * big.width + x)];
                const cv::Vec3d b = Gi * cv::Vec3d(r.x, r.y, 1);
                const bool front = b[2] > 0;  // the ray meets the plane ahead of the camera (G x_board = ray / b[2])
                mx.at<float>(y, x) = front ? static_cast<float>(b[0] / b[2] * scale + off - 0.5) : -1e6f;
                my.at<float>(y, x) = front ? static_cast<float>(b[1] / b[2] * scale + off - 0.5) : -1e6f;
            }
        // Light mixes in linear values, as in a camera.
        cv::Mat sampled, frame, back(1, 1, CV_8UC3, cv::Scalar(90, 100, 95));
        cv::remap(to_linear(pic), sampled, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::mean(to_linear(back)));
        cv::resize(sampled, frame, camera_.image_size, 0, 0, cv::INTER_AREA);
        return to_srgb8(frame);
    }

    // Where a board point (metres) projects in the frame.
    cv::Point2d project(const cv::Point3d& p, const cv::Matx33d& R, const cv::Vec3d& t) const {
        cv::Vec3d rvec;
        cv::Rodrigues(R, rvec);
        std::vector<cv::Point2d> out;
        cv::projectPoints(std::vector<cv::Point3d>{p}, rvec, t, camera_.matrix, camera_.distortion, out);
        return out[0];
    }

private:
    static constexpr int kSuper = 2;
    cv::Point to_picture(const cv::Point3d& p) const {
        const double off = margin_cells_ - family_.border_offset();
        return {static_cast<int>(std::lround((p.x / cell_m_ + off) * px_)), static_cast<int>(std::lround((p.y / cell_m_ + off) * px_))};
    }

    const chromatag::Board& board_;
    const chromatag::ChromaFamily& family_;
    const chromatag::Palette& palette_;
    chromatag::Camera camera_;
    int px_;
    double cell_m_ = 0;
    int margin_cells_ = 0;
    std::vector<cv::Point2f> rays_;
};

// The scene the calibration tests and the command-line tests share: a 4x6
// board of tag36h11 0-23, 3 cm tags 1.5 cm apart (a pitch of 12 cells: the
// picture is exact), a 960x720 camera with barrel distortion, and the
// board's placements for a calibration.
namespace scene {

inline std::vector<chromatag::TagSpec> ids(std::uint32_t first, int n) {
    std::vector<chromatag::TagSpec> v;
    for (int i = 0; i < n; ++i) v.push_back({first + static_cast<std::uint32_t>(i), first + static_cast<std::uint32_t>(i)});
    return v;
}

inline const chromatag::Board& board() {
    static const chromatag::Board b = chromatag::make_board(chromatag::ChromaFamily::get("tag36h11"), {4, 6}, 0.03, 0.5, ids(0, 24));
    return b;
}

inline const chromatag::Camera& camera() {
    static const chromatag::Camera c{cv::Matx33d(820, 0, 486.5, 0, 824, 355.25, 0, 0, 1), {-0.18, 0.09, 0.0012, -0.0008, 0}, {960, 720}};
    return c;
}

// The board centred `d` metres ahead, turned by (rx, ry, rz) degrees about its centre, moved by (dx, dy).
struct Placement {
    cv::Matx33d R;
    cv::Vec3d t;
};
inline Placement place(double rx, double ry, double rz, double d, double dx = 0, double dy = 0) {
    const cv::Size2d s = board().size_m();
    const cv::Matx33d R = rotation_xyz(rx, ry, rz);
    const cv::Vec3d centre(s.width / 2, s.height / 2, 0);
    return {R, cv::Vec3d(dx, dy, d) - R * centre};
}

// Turned up to 35 degrees, 0.34 to 0.5 m away.
inline const std::vector<Placement>& calibration_placements() {
    static const std::vector<Placement> p = {
        place(0, 0, 0, 0.42),            place(25, 0, 0, 0.42),            place(-25, 0, 5, 0.42),
        place(0, 28, 0, 0.42),           place(0, -28, -5, 0.42),          place(20, 20, 10, 0.45, 0.02, 0.01),
        place(-20, 22, -10, 0.45),       place(18, -22, 90, 0.40),         place(-15, -25, 80, 0.40, -0.02, 0),
        place(30, 10, 0, 0.48, 0, 0.02), place(-10, 32, 0, 0.46, 0.03, 0), place(10, -8, 3, 0.34),
        place(0, 35, 0, 0.5, 0, 0.03),   place(35, -5, 0, 0.5),
    };
    return p;
}

}  // namespace scene
