// The verifier's PDF reader as far as it runs in-process (qpdf: pages,
// MediaBox, the document information's manifest, the OutputIntent's
// profile and its MD5) on any bytes. The run is cancelled before the first
// input, so the reader starts no Ghostscript (io.hpp: none starts after a
// cancel) and a file that gets that far fails as interrupted.
#include <cstddef>
#include <cstdint>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "opened.hpp"
#include "scratch.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    chromatag::request_cancel();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::open_and_verify(fuzz::scratch().write("input.pdf", data, size));
    return 0;
}
