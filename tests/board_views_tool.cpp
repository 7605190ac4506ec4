// Writes the shared scene (board_views.hpp) for the command-line tests:
// OUT/board.json, OUT/board.yml, OUT/board-tag25h9.json (a board of another
// family) and OUT/views/view-NN.png, the board as the test camera sees it
// at each calibration placement; and OUT/views.avi, the same views as a
// Motion JPEG video (OpenCV's own encoder, as a webcam's stream would be).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "board_views.hpp"

using namespace chromatag;

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
        return 2;
    }
    const std::filesystem::path out = argv[1];
    std::filesystem::create_directories(out / "views");
    std::ofstream(out / "board.json") << board_json(scene::board());
    std::ofstream(out / "board.yml") << board_yaml(scene::board());
    std::ofstream(out / "board-tag25h9.json") << board_json(make_board(ChromaFamily::get("tag25h9"), {2, 2}, 0.03, 0.5, scene::ids(0, 4)));
    const Palette palette = choose_palette(Profile::srgb());
    const BoardViews views(scene::board(), ChromaFamily::get("tag36h11"), palette, scene::camera());
    const cv::Mat picture = views.picture();
    cv::VideoWriter video;
    int i = 0;
    for (const scene::Placement& p : scene::calibration_placements()) {
        char name[32];
        std::snprintf(name, sizeof name, "view-%02d.png", i++);
        const cv::Mat frame = views.render(p.R, p.t, picture);
        if (!cv::imwrite((out / "views" / name).string(), frame)) return 1;
        if (!video.isOpened() &&
            !video.open((out / "views.avi").string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                        frame.size()))
            return 1;
        video.write(frame);
    }
    return 0;
}
