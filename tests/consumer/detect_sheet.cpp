// Detects the ChromaTags in an image with an installed libchromatag and
// prints the library's version, then one line a tag: "A B" (B "-" when
// code B was not read), sorted.
//   detect_sheet IMAGE [FAMILY]
#include <cstdio>
#include <exception>

#include <opencv2/imgcodecs.hpp>

#include "chromatag/detect.hpp"
#include "chromatag/version.hpp"

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::fprintf(stderr, "usage: detect_sheet IMAGE [FAMILY]\n");
        return 2;
    }
    try {
        const cv::Mat frame = cv::imread(argv[1], cv::IMREAD_COLOR);
        if (frame.empty()) {
            std::fprintf(stderr, "detect_sheet: cannot read %s\n", argv[1]);
            return 1;
        }
        chromatag::Detector detector(chromatag::ChromaFamily::get(argc > 2 ? argv[2] : "tag36h11"));
        std::printf("chromatag %s\n", chromatag::kVersion);
        for (const chromatag::Detection& d : detector.detect(frame)) {
            if (d.b) std::printf("%d %d\n", d.a.id, d.b->id);
            else std::printf("%d -\n", d.a.id);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "detect_sheet: %s\n", e.what());
        return 2;
    }
    return 0;
}
