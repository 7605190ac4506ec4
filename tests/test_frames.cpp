#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <tuple>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/frames.hpp"
#include "detect/image_size.hpp"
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

// Read whole, a FIFO blocks for ever and a device never ends: both are
// refused before anything opens them, as a frame or a folder's.
TEST(Frames, FifosAndDevicesAreRefused) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0600), 0);
    for (const std::filesystem::path& p : {dir / "fifo.png", std::filesystem::path("/dev/zero")}) {
        try {
            FrameSource::open(p);
            ADD_FAILURE() << p << " opened";
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()), p.string() + (p == "/dev/zero" ? ": is a device" : ": is a FIFO") + ", not a regular file");
        }
    }
}

// The sizes headers state, for every format a frame is read in.
TEST(Frames, HeaderSizesAsTheDecoderReadsThem) {
    TempDir dir;
    const cv::Mat frame(37, 53, CV_8UC3, cv::Scalar(10, 200, 30));
    for (const char* ext : {".png", ".jpg", ".bmp", ".tif", ".webp", ".ppm"}) {
        const std::filesystem::path p = dir / (std::string("f") + ext);
        ASSERT_TRUE(cv::imwrite(p.string(), frame)) << ext;
        const auto size = detect::header_image_size(p);
        ASSERT_TRUE(size) << ext;
        EXPECT_EQ(size->width, 53) << ext;
        EXPECT_EQ(size->height, 37) << ext;
    }
    std::ofstream(dir / "text.png") << "not an image";
    EXPECT_FALSE(detect::header_image_size(dir / "text.png"));
}

// A few bytes of header may promise billions of pixels: refused by the
// header, naming the file and the size, before anything is decoded.
TEST(Frames, AnImageOfTooManyPixelsIsRefusedByItsHeader) {
    TempDir dir;
    const auto write = [&](const char* name, const std::string& bytes) {
        std::ofstream(dir / name, std::ios::binary) << bytes;
        return dir / name;
    };
    const auto be32 = [](std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    // PNG: the signature and IHDR (its CRC is not looked at before the size).
    const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" + be32(100000) + be32(100000) +
                            std::string("\x08\x02\x00\x00\x00", 5) + be32(0);
    // JPEG: SOI, an APP0 segment, then SOF0 of 60000 x 50000.
    const std::string jpeg = std::string("\xFF\xD8\xFF\xE0\x00\x04" "ab" "\xFF\xC0\x00\x11\x08\xC3\x50\xEA\x60\x03", 18) + std::string(12, '\0');
    // PPM: text.
    const std::string ppm = "P6\n# a comment\n30000 30000\n255\n";
    for (const auto& [name, bytes, size] : {std::tuple{"huge.png", png, "100000x100000"}, std::tuple{"huge.jpg", jpeg, "60000x50000"},
                                           std::tuple{"huge.ppm", ppm, "30000x30000"}}) {
        const std::filesystem::path p = write(name, bytes);
        try {
            FrameSource::open(p);
            ADD_FAILURE() << name << " opened";
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()),
                      p.string() + ": an image of " + size + " pixels, more than the 100 million a frame may have");
        }
    }
}

// A playlist names the files a video is read from: a FIFO among them blocked
// the reader for ever.
TEST(Frames, APlaylistNamingAFifoIsRefused) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "seg.ts").c_str(), 0600), 0);
    std::ofstream(dir / "list.m3u8") << "#EXTM3U\n#EXT-X-TARGETDURATION:10\n#EXTINF:10.0,\nseg.ts\n#EXT-X-ENDLIST\n";
    std::ofstream(dir / "map.m3u8") << "#EXTM3U\n#EXT-X-MAP:URI=\"seg.ts\"\n";
    std::ofstream(dir / "nested.m3u") << "#EXTM3U\nlist.m3u8\n";
    std::ofstream(dir / "concat.txt") << "ffconcat version 1.0\nfile 'seg.ts'\n";
    for (const char* name : {"list.m3u8", "map.m3u8", "nested.m3u", "concat.txt"}) {
        try {
            FrameSource::open(dir / name);
            ADD_FAILURE() << name << " opened";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("seg.ts, which is a FIFO, not a regular file"), std::string::npos) << e.what();
        }
    }
}
