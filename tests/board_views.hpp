#pragma once
// A board seen by a known camera (intrinsics and distortion) at a known
// pose: ground truth for board pose and calibration. Each frame pixel's
// ray (cv::undistortPoints) meets the board's plane at a point of the
// board's picture, sampled with cv::remap at twice the frame's resolution
// and averaged down. Frame coordinates are OpenCV's (pixel centres on whole
// numbers), as the camera model's.
#include <set>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/board.hpp"
#include "chromatag/palette.hpp"
#include "chromatag/tag.hpp"
#include "tag_image.hpp"

struct ViewCamera {
    cv::Matx33d K;
    std::vector<double> distortion;  // OpenCV's order
    cv::Size size;
};

class BoardViews {
public:
    // `px` picture pixels a cell. Tags are placed on whole picture pixels:
    // a board whose pitch is a whole number of cells is drawn exactly.
    BoardViews(const chromatag::Board& board, const chromatag::ChromaFamily& family, const chromatag::Palette& palette,
               const ViewCamera& camera, int px = 16)
        : board_(board), family_(family), palette_(palette), camera_(camera), px_(px) {
        cell_m_ = board.tag_size_m / family.width_at_border();
        margin_cells_ = 2 * family.border_offset() + 2;  // the grids beyond the size squares, then paper
        // The ray through every sample, once: it depends on the camera only.
        const cv::Size big = camera.size * kSuper;
        std::vector<cv::Point2f> pixels;
        pixels.reserve(static_cast<std::size_t>(big.area()));
        for (int y = 0; y < big.height; ++y)
            for (int x = 0; x < big.width; ++x)
                pixels.emplace_back((static_cast<float>(x) + 0.5f) / kSuper - 0.5f, (static_cast<float>(y) + 0.5f) / kSuper - 0.5f);
        cv::undistortPoints(pixels, rays_, camera.K, camera.distortion, cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 1e-10));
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
        const cv::Size big = camera_.size * kSuper;
        cv::Mat mx(big, CV_32F), my(big, CV_32F);
        for (int y = 0; y < big.height; ++y)
            for (int x = 0; x < big.width; ++x) {
                const cv::Point2f& r = rays_[static_cast<std::size_t>(y * big.width + x)];
                const cv::Vec3d b = Gi * cv::Vec3d(r.x, r.y, 1);
                const bool front = b[2] > 0;  // the ray meets the plane ahead of the camera (G x_board = ray / b[2])
                mx.at<float>(y, x) = front ? static_cast<float>(b[0] / b[2] * scale + off - 0.5) : -1e6f;
                my.at<float>(y, x) = front ? static_cast<float>(b[1] / b[2] * scale + off - 0.5) : -1e6f;
            }
        cv::Mat sampled, frame;
        cv::remap(pic, sampled, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90, 100, 95));
        cv::resize(sampled, frame, camera_.size, 0, 0, cv::INTER_AREA);
        return frame;
    }

    // Where a board point (metres) projects in the frame.
    cv::Point2d project(const cv::Point3d& p, const cv::Matx33d& R, const cv::Vec3d& t) const {
        cv::Vec3d rvec;
        cv::Rodrigues(R, rvec);
        std::vector<cv::Point2d> out;
        cv::projectPoints(std::vector<cv::Point3d>{p}, rvec, t, camera_.K, camera_.distortion, out);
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
    ViewCamera camera_;
    int px_;
    double cell_m_ = 0;
    int margin_cells_ = 0;
    std::vector<cv::Point2f> rays_;
};
