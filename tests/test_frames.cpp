#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/frames.hpp"
#include "tag_image.hpp"
#include "temp_dir.hpp"

using namespace chromatag;

namespace {
cv::Mat tag_frame(std::uint32_t id) {
    return draw_grid(compose(ChromaFamily::get("tag36h11"), {id, id}), choose_palette(Profile::srgb()), 16, 48);
}
}  // namespace

TEST(Frames, AFolderInNameOrder) {
    TempDir dir;
    cv::imwrite((dir / "b.png").string(), tag_frame(2));
    cv::imwrite((dir / "a.png").string(), tag_frame(1));
    std::ofstream(dir / "notes.txt") << "not a frame";
    auto src = FrameSource::open(dir.path());
    EXPECT_TRUE(src->is_sequence());
    Detector det(ChromaFamily::get("tag36h11"));
    std::vector<int> ids;
    cv::Mat f;
    std::string name;
    while (src->next(f, name)) ids.push_back(det.detect(f).at(0).a.id);
    EXPECT_EQ(ids, (std::vector<int>{1, 2}));
}

TEST(Frames, AVideoFile) {
    TempDir dir;
    const cv::Mat frame = tag_frame(7);
    {
        cv::VideoWriter w((dir / "v.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, frame.size());
        ASSERT_TRUE(w.isOpened());
        for (int i = 0; i < 5; ++i) w.write(frame);
    }
    auto src = FrameSource::open(dir / "v.avi");
    EXPECT_TRUE(src->is_sequence());
    Detector det(ChromaFamily::get("tag36h11"));
    int frames = 0, found = 0;
    cv::Mat f;
    std::string name;
    while (src->next(f, name)) {
        ++frames;
        for (const Detection& d : det.detect(f)) found += d.a.id == 7 && d.b && d.b->id == 7;
    }
    EXPECT_EQ(frames, 5);
    EXPECT_EQ(found, 5);
}

TEST(Frames, BadInputsNameThePath) {
    TempDir dir;
    std::ofstream(dir / "empty.png").close();
    std::ofstream(dir / "text.png") << "hello";
    std::ofstream(dir / "clip.avi") << "not a video";
    std::filesystem::create_directory(dir / "nothing");
    for (const char* name : {"empty.png", "text.png", "clip.avi", "nothing", "missing.jpg"}) {
        try {
            FrameSource::open(dir / name);
            ADD_FAILURE() << name << " opened";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
}
