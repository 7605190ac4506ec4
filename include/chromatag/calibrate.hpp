#pragma once
// A board's pose in a frame, and a camera calibrated from views of a board.
// The detections are matched to the board's tags by code A; their corners
// and the board's give 2D-3D pairs, which OpenCV's calib3d solves:
// solvePnP (IPPE, the board being planar) refined by Levenberg-Marquardt
// for a pose, calibrateCamera over many views for the camera.
// docs/calibration.md describes the method, the minimums and the camera file.
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "chromatag/board.hpp"
#include "chromatag/camera.hpp"
#include "chromatag/detect.hpp"
#include "chromatag/export.hpp"

namespace chromatag {

// A frame's detections matched to a board: the tags used, and their corners
// paired with the board's.
struct BoardView {
    std::vector<int> tags;                   // index into Board::tags of each tag used, in detection order
    std::vector<cv::Point3f> object_points;  // 4 a tag, in the board's frame (metres, z = 0)
    // The same corners in the frame, as Detection::corners has them (OpenCV's
    // pixel convention), so that the camera calibrated from them is OpenCV's
    // too (cv::undistort, ...).
    std::vector<cv::Point2f> image_points;
    int not_on_board = 0;     // detections whose code A is none of the board's
    int code_b_mismatch = 0;  // code A on the board, code B read and not the board's: not used
    int repeated = 0;         // detections of a board tag seen more than once in the frame: none used
    int tag_count() const { return static_cast<int>(tags.size()); }
};

// Matches by code A; when code B was read it must be the board's code B
// too. A board tag detected twice in one frame (a second board, a
// reflection) is ambiguous, and neither detection is used.
CHROMATAG_EXPORT BoardView match_board(const Board& board, const std::vector<Detection>& detections);

// The board frame's pose in the camera's: x_camera = R x_board + tvec.
struct BoardPose {
    cv::Vec3d rvec, tvec;  // Rodrigues vector and translation, metres
    cv::Matx33d R;
    double rms_px = 0;     // reprojection error over the corners used
    int tags = 0;          // tags the pose is from
    double distance_m() const { return cv::norm(tvec); }
};

// solvePnP on every corner of the view (IPPE; SQPNP, then the iterative
// solver, should it fail) refined by solvePnPRefineLM. One tag's four
// corners are enough. Nothing when the view has no tags or every solver fails.
// Throws std::invalid_argument when the camera fails check_camera.
CHROMATAG_EXPORT std::optional<BoardPose> estimate_board_pose(const BoardView& view, const Camera& camera);

// What calibrate_camera asks of its views. A view with fewer tags than
// min_tags is left out; fewer usable views than min_views is an error.
// Four tags give sixteen corners spread over the board (a homography needs
// four points, the intrinsics a spread); four views constrain the five
// distortion coefficients and four intrinsics with room for error.
inline constexpr int kMinCalibrationTags = 4;
inline constexpr int kMinCalibrationViews = 4;
// When cv::calibrateCamera stops: 100 iterations or a step of 1e-12
// (OpenCV's default is 30 or DBL_EPSILON; more iterations let the
// distortion settle).
inline const cv::TermCriteria kCalibrationCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
struct CalibrationOptions {
    int min_tags = kMinCalibrationTags;    // at least 1
    int min_views = kMinCalibrationViews;  // at least 3
    int flags = 0;  // cv::calibrateCamera's CALIB_* flags (CALIB_FIX_K3, CALIB_ZERO_TANGENT_DIST, ...)
};

struct CalibrationView {
    int tags = 0;
    bool used = false;
    std::string skipped;    // why not, when not used
    double rms_px = 0;      // used: its corners' reprojection error under the calibration
    cv::Vec3d rvec, tvec;   // used: the board's pose in it
};

struct CHROMATAG_EXPORT Calibration {
    Camera camera;
    double rms_px = 0;  // calibrateCamera's RMS reprojection error over every corner used
    int flags = 0;
    std::vector<CalibrationView> views;  // one per input view, in order
    int used_views() const;
};

// Too few usable views: the counts, for a caller that names its options.
class CHROMATAG_EXPORT CalibrationError : public std::invalid_argument {
public:
    CalibrationError(const std::string& what, int usable, int total, int needed)
        : std::invalid_argument(what), usable_(usable), total_(total), needed_(needed) {}
    int usable() const noexcept { return usable_; }
    int total() const noexcept { return total_; }
    int needed() const noexcept { return needed_; }

private:
    int usable_, total_, needed_;
};

// Views that cannot give a camera: all one view again, or a calibration
// whose camera check_camera refuses or whose principal point lies outside
// the frame (what chromatag-detect could not use).
class CHROMATAG_EXPORT DegenerateCalibration : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// cv::calibrateCamera on the views with at least min_tags tags. Throws
// CalibrationError ("N usable frames of M, calibration needs K") when too
// few are; DegenerateCalibration when the views cannot give a camera;
// std::invalid_argument for options out of range or an empty size.
CHROMATAG_EXPORT Calibration calibrate_camera(const std::vector<BoardView>& views, cv::Size image_size,
                             const CalibrationOptions& options = {});

// The camera file: OpenCV's calibration sample layout (cv::FileStorage
// YAML): nr_of_frames, image_width, image_height, board_width (columns),
// board_height (rows), square_size (the tag size, metres), flags,
// fisheye_model, camera_matrix, distortion_coefficients,
// avg_reprojection_error, per_view_reprojection_errors, and
// extrinsic_parameters (a row of rvec, tvec a used view).
// calibration_time goes first when given (empty: left out, so that the same
// calibration gives the same bytes).
CHROMATAG_EXPORT std::string camera_yaml(const Calibration& calibration, const Board& board, const std::string& calibration_time = "");

// Reads a camera file (ours, or OpenCV's sample's): camera_matrix,
// distortion_coefficients, image_width and image_height are needed, the
// other fields are checked when present (counts whole and positive, errors
// finite and not negative, per-view errors nr_of_frames of them). Throws
// ReadError (io.hpp) prefixed `where` and naming the field.
CHROMATAG_EXPORT Camera parse_camera(const std::string& text, const std::string& where);
CHROMATAG_EXPORT Camera read_camera(const std::filesystem::path& path);

// Tag sizes (metres) by code A id, for each tag's pose
// (DetectorOptions::tag_sizes_m), as apriltag_ros's config/tags.yaml gives
// them: `standalone_tags: [{id: 10, size: 0.15}, {id: 20, size: 0.1, name:
// a}]`, and the ids and sizes of `tag_bundles`' layouts (their places are
// not read). The %YAML header is optional. Throws ReadError prefixed
// `where`: an id twice, negative or not whole, a size not 0.1 mm to 100 m,
// no list.
CHROMATAG_EXPORT std::map<int, double> parse_tag_sizes(const std::string& text, const std::string& where);
CHROMATAG_EXPORT std::map<int, double> read_tag_sizes(const std::filesystem::path& path);

}  // namespace chromatag
