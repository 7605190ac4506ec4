// Output files rendered as a viewer or a print RIP would render them.
#define POINTERHOLDER_TRANSITION 4
#include <cairo.h>
#include <lcms2.h>
#include <librsvg/rsvg.h>
#include <png.h>
#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFExc.hh>
#include <qpdf/QPDFPageDocumentHelper.hh>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "chromatag/units.hpp"
#include "chromatag/verify.hpp"
#include "verify/files.hpp"

extern char** environ;

namespace chromatag {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
    std::string e = p.extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

cv::Size page_pixels(const Manifest& m, double dpi) {
    const double ppm = dpi / kMmPerInch;
    return {static_cast<int>(std::lround(m.paper_width_mm * ppm)), static_cast<int>(std::lround(m.paper_height_mm * ppm))};
}

// PNG and SVG files hold one page each.
Manifest single_page_manifest(const std::string& json, const std::filesystem::path& path, const char* kind) {
    Manifest m = parse_manifest(json, path.string());
    if (m.pages.size() != 1) throw ReadError(path.string() + ": a " + kind + " manifest must describe one page");
    return m;
}

// ---- PNG: decoded with libpng, through its embedded profile to sRGB ----

struct DecodedPng {
    int width = 0, height = 0;
    bool indexed = false;             // palette indices, else RGB
    bool nibbles = false;             // indexed, two pixels a byte (what the generator writes)
    double px_per_mm = 0;             // from pHYs, 0 if absent
    std::vector<unsigned char> data;  // indices or RGB, row-major
    std::vector<cv::Vec3b> palette;   // RGB of each index
    std::vector<unsigned char> icc;
    std::string manifest;             // the manifest text chunk, if any
};

// libpng reports errors by longjmp, so nothing with a destructor is made
// here after setjmp; buffers are sized before it.
bool decode_png(std::FILE* file, DecodedPng* out) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, verify::quiet_png_error, verify::quiet_png_warning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    png_bytepp rows = nullptr;
    if (!info || setjmp(png_jmpbuf(png))) {
        std::free(rows);
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    png_init_io(png, file);
    png_read_info(png, info);
    // Palette images stay indices (a quarter of the bytes); the rest RGB.
    out->indexed = png_get_color_type(png, info) == PNG_COLOR_TYPE_PALETTE;
    out->nibbles = out->indexed && png_get_bit_depth(png, info) == 4;
    if (out->indexed) {
        if (!out->nibbles) png_set_packing(png);
        png_colorp plte = nullptr;
        int n = 0;
        png_get_PLTE(png, info, &plte, &n);
        out->palette.assign(256, cv::Vec3b(0, 0, 0));
        for (int i = 0; i < n; ++i) out->palette[static_cast<std::size_t>(i)] = {plte[i].red, plte[i].green, plte[i].blue};
    } else {
        png_set_expand(png);
        png_set_strip_16(png);
        png_set_strip_alpha(png);
        png_set_gray_to_rgb(png);
    }
    png_read_update_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const std::size_t row_bytes = out->nibbles ? (w + 1) / 2 : static_cast<std::size_t>(w) * (out->indexed ? 1 : 3);
    if (png_get_rowbytes(png, info) != row_bytes) png_error(png, "unexpected pixel layout");
    out->width = static_cast<int>(w);
    out->height = static_cast<int>(h);
    out->data.resize(row_bytes * h);
    rows = static_cast<png_bytepp>(std::malloc(sizeof(png_bytep) * h));
    if (!rows) png_error(png, "out of memory");
    png_set_check_for_invalid_index(png, 0);  // indices are checked against the palette below
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = out->data.data() + static_cast<std::size_t>(y) * row_bytes;
    png_read_image(png, rows);
    png_read_end(png, info);  // info gathers text chunks after the pixels too
    png_textp chunks = nullptr;
    int n_text = 0;
    png_get_text(png, info, &chunks, &n_text);
    for (int i = 0; i < n_text; ++i)
        if (std::strcmp(chunks[i].key, kManifestKey) == 0)
            out->manifest.assign(chunks[i].text, chunks[i].itxt_length ? chunks[i].itxt_length : chunks[i].text_length);
    png_charp name = nullptr;
    int comp = 0;
    png_bytep profile = nullptr;
    png_uint_32 len = 0;
    if (png_get_iCCP(png, info, &name, &comp, &profile, &len)) out->icc.assign(profile, profile + len);
    png_uint_32 rx = 0, ry = 0;
    int unit = 0;
    if (png_get_pHYs(png, info, &rx, &ry, &unit) && unit == PNG_RESOLUTION_METER && rx == ry && rx > 0)
        out->px_per_mm = rx / 1000.0;
    std::free(rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

// An indexed page straight to RGB at the target size: box-averaging k x k
// indices through the palette when the scale is a whole factor k (the usual
// 600 to 150 dpi), else the full image and an area resize.
// Palette index of pixel x in a row.
inline int index_at(const DecodedPng& png, const unsigned char* row, int x) {
    return png.nibbles ? (x & 1 ? row[x >> 1] & 0x0f : row[x >> 1] >> 4) : row[x];
}

cv::Mat indexed_to_rgb(const DecodedPng& png, cv::Size want) {
    const std::size_t row_bytes = png.nibbles ? static_cast<std::size_t>(png.width + 1) / 2 : static_cast<std::size_t>(png.width);
    // A whole factor, give or take the rounding of the page to pixels.
    const int k = static_cast<int>(std::lround(static_cast<double>(png.width) / want.width));
    if (k >= 1 && std::abs(png.width - want.width * k) < k && std::abs(png.height - want.height * k) < k) {
        cv::Mat out(want, CV_8UC3);
        const int area = k * k;
        std::vector<cv::Vec3i> acc(static_cast<std::size_t>(want.width));
        // Two pixels a byte and an even factor: sum whole bytes at once.
        std::array<cv::Vec3i, 256> pair{};
        for (int byte = 0; byte < 256; ++byte) {
            const cv::Vec3b &hi = png.palette[static_cast<std::size_t>(byte >> 4)], &lo = png.palette[static_cast<std::size_t>(byte & 15)];
            pair[static_cast<std::size_t>(byte)] = cv::Vec3i(hi[0] + lo[0], hi[1] + lo[1], hi[2] + lo[2]);
        }
        const bool by_bytes = png.nibbles && k % 2 == 0 && static_cast<std::size_t>(want.width * k / 2) <= row_bytes;
        for (int oy = 0; oy < want.height; ++oy) {
            std::fill(acc.begin(), acc.end(), cv::Vec3i(0, 0, 0));
            for (int dy = 0; by_bytes && dy < k; ++dy) {
                const int sy = std::min(oy * k + dy, png.height - 1);
                const unsigned char* row = png.data.data() + static_cast<std::size_t>(sy) * row_bytes;
                for (int ox = 0; ox < want.width; ++ox)
                    for (int j = 0; j < k / 2; ++j) acc[static_cast<std::size_t>(ox)] += pair[row[ox * k / 2 + j]];
            }
            for (int dy = 0; !by_bytes && dy < k; ++dy) {
                const int sy = std::min(oy * k + dy, png.height - 1);
                const unsigned char* row = png.data.data() + static_cast<std::size_t>(sy) * row_bytes;
                for (int ox = 0; ox < want.width; ++ox)
                    for (int dx = 0; dx < k; ++dx) {
                        const cv::Vec3b& c = png.palette[static_cast<std::size_t>(index_at(png, row, std::min(ox * k + dx, png.width - 1)))];
                        acc[static_cast<std::size_t>(ox)] += cv::Vec3i(c[0], c[1], c[2]);
                    }
            }
            auto* dst = out.ptr<cv::Vec3b>(oy);
            for (int ox = 0; ox < want.width; ++ox) {
                const cv::Vec3i& a = acc[static_cast<std::size_t>(ox)];
                dst[ox] = {static_cast<uchar>((a[0] + area / 2) / area), static_cast<uchar>((a[1] + area / 2) / area),
                           static_cast<uchar>((a[2] + area / 2) / area)};
            }
        }
        return out;
    }
    cv::Mat full(png.height, png.width, CV_8UC3);
    for (int y = 0; y < png.height; ++y) {
        const unsigned char* row = png.data.data() + static_cast<std::size_t>(y) * row_bytes;
        auto* dst = full.ptr<cv::Vec3b>(y);
        for (int x = 0; x < png.width; ++x) dst[x] = png.palette[static_cast<std::size_t>(index_at(png, row, x))];
    }
    if (full.size() == want) return full;
    cv::Mat out;
    cv::resize(full, out, want, 0, 0, cv::INTER_AREA);
    return out;
}

class PngFile : public OutputFile {
public:
    PngFile(const std::filesystem::path& path, double dpi) {
        path_ = path;
        kind_ = FileKind::png;
        dpi_ = dpi;
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) throw ReadError(path.string() + ": cannot open: " + std::strerror(errno));
        unsigned char sig[8] = {};
        const bool is_png = std::fread(sig, 1, 8, f) == 8 && png_sig_cmp(sig, 0, 8) == 0;
        std::rewind(f);
        DecodedPng png;
        const bool ok = is_png && decode_png(f, &png);
        std::fclose(f);
        if (!is_png) throw ReadError(path.string() + ": not a PNG file");
        if (!ok) throw ReadError(path.string() + ": truncated or corrupt PNG");
        if (png.manifest.empty()) throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
        manifest_ = single_page_manifest(png.manifest, path, "PNG");
        if (png.px_per_mm > 0) declared_w_ = png.width / png.px_per_mm, declared_h_ = png.height / png.px_per_mm;
        const cv::Size want = page_pixels(manifest_, dpi);
        cv::Mat rgb;
        if (png.indexed) {
            rgb = indexed_to_rgb(png, want);
        } else {
            cv::Mat full(png.height, png.width, CV_8UC3, png.data.data());
            if (full.size() == want) rgb = full.clone();
            else cv::resize(full, rgb, want, 0, 0, cv::INTER_AREA);
        }
        if (!png.icc.empty()) {
            embedded_md5_ = icc_md5(png.icc);
            // Through the embedded profile to sRGB, unless it is sRGB already.
            if (embedded_md5_ != verify::srgb_md5()) to_srgb(png.icc, rgb, path);
        }
        cv::cvtColor(rgb, image_, cv::COLOR_RGB2BGR);
    }
    cv::Mat page(std::size_t) const override { return image_; }

private:
    static void to_srgb(const std::vector<unsigned char>& icc, cv::Mat& rgb, const std::filesystem::path& path) {
        cmsHPROFILE src = cmsOpenProfileFromMem(icc.data(), static_cast<cmsUInt32Number>(icc.size()));
        cmsHPROFILE dst = cmsCreate_sRGBProfile();
        cmsHTRANSFORM t = src ? cmsCreateTransform(src, TYPE_RGB_8, dst, TYPE_RGB_8, INTENT_RELATIVE_COLORIMETRIC, 0) : nullptr;
        if (t) cmsDoTransform(t, rgb.data, rgb.data, static_cast<cmsUInt32Number>(rgb.total()));
        if (t) cmsDeleteTransform(t);
        if (src) cmsCloseProfile(src);
        cmsCloseProfile(dst);
        if (!t) throw ReadError(path.string() + ": its embedded ICC profile cannot be used");
    }
    cv::Mat image_;
};

// ---- SVG: librsvg onto a Cairo image surface ----

class SvgFile : public OutputFile {
public:
    SvgFile(const std::filesystem::path& path, double dpi) {
        path_ = path;
        kind_ = FileKind::svg;
        dpi_ = dpi;
        svg_ = verify::read_all(path);
        manifest_ = single_page_manifest(verify::svg_manifest(svg_, path), path, "SVG");
        GError* error = nullptr;
        RsvgHandle* handle = rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg_.data()), svg_.size(), &error);
        if (!handle) {
            const std::string why = error ? error->message : "unknown error";
            if (error) g_error_free(error);
            throw ReadError(path.string() + ": not a readable SVG (" + why + ")");
        }
        gboolean has_w = false, has_h = false, has_box = false;
        RsvgLength w{}, h{};
        RsvgRectangle box{};
        rsvg_handle_get_intrinsic_dimensions(handle, &has_w, &w, &has_h, &h, &has_box, &box);
        if (has_w && has_h) declared_w_ = to_mm(w), declared_h_ = to_mm(h);
        const cv::Size size = page_pixels(manifest_, dpi);
        cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height);
        cairo_t* cr = cairo_create(surface);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_paint(cr);
        const RsvgRectangle viewport{0, 0, static_cast<double>(size.width), static_cast<double>(size.height)};
        const bool ok = rsvg_handle_render_document(handle, cr, &viewport, &error);
        cairo_destroy(cr);
        g_object_unref(handle);
        if (!ok) {
            cairo_surface_destroy(surface);
            const std::string why = error ? error->message : "unknown error";
            if (error) g_error_free(error);
            throw ReadError(path.string() + ": librsvg cannot render it (" + why + ")");
        }
        cairo_surface_flush(surface);
        cv::Mat bgra(size.height, size.width, CV_8UC4, cairo_image_surface_get_data(surface),
                     static_cast<std::size_t>(cairo_image_surface_get_stride(surface)));
        cv::cvtColor(bgra, image_, cv::COLOR_BGRA2BGR);
        cairo_surface_destroy(surface);
    }
    cv::Mat page(std::size_t) const override { return image_; }

private:
    // An SVG length in millimetres (px at CSS's 96 a inch).
    static double to_mm(const RsvgLength& l) {
        switch (l.unit) {
        case RSVG_UNIT_MM: return l.length;
        case RSVG_UNIT_CM: return l.length * 10;
        case RSVG_UNIT_IN: return l.length * kMmPerInch;
        case RSVG_UNIT_PT: return l.length / kPtPerMm;
        case RSVG_UNIT_PC: return l.length * 12 / kPtPerMm;
        case RSVG_UNIT_PX: return l.length * kMmPerInch / 96;
        default: return 0;  // relative units: no size of its own
        }
    }
    std::string svg_;
    cv::Mat image_;
};

// ---- PDF: qpdf for the manifest and the output intent, Ghostscript to render ----

// Ghostscripts running now, for stop_renderers(): plain atomics, so a signal
// handler may read them.
constexpr int kMaxRenderers = 64;
std::atomic<pid_t> renderers[kMaxRenderers];
std::atomic<bool> stopping{false};

void track(pid_t pid, bool running) {
    for (auto& slot : renderers) {
        pid_t expected = running ? 0 : pid;
        if (slot.compare_exchange_strong(expected, running ? pid : 0)) return;
    }
}

// The temporary folders Ghostscripts render into, for remove_render_folders().
std::mutex folders_mutex;
std::set<std::filesystem::path> folders;

void track_folder(const std::filesystem::path& dir, bool live) {
    std::lock_guard lock(folders_mutex);
    if (live) folders.insert(dir);
    else folders.erase(dir);
}

// Starts Ghostscript with its output in `log`; returns the pid, or -1 with
// `problem` set. It starts with no signal blocked and the default action for
// SIGINT and SIGTERM, whatever the calling thread has.
pid_t start_ghostscript(const std::vector<std::string>& args, const std::filesystem::path& log, std::string& problem) {
    if (stopping) {
        problem = "interrupted";
        return -1;
    }
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    pid_t pid = -1;
    const int rc = posix_spawnp(&pid, "gs", &actions, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        problem = std::string("cannot run Ghostscript (gs): ") + std::strerror(rc);
        return -1;
    }
    track(pid, true);
    return pid;
}

std::string wait_ghostscript(pid_t pid, const std::filesystem::path& log) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    track(pid, false);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
    std::ifstream in(log);
    std::string first;
    std::getline(in, first);
    return "Ghostscript failed" + (first.empty() ? std::string() : ": " + first);
}

class PdfFile : public OutputFile {
public:
    PdfFile(const std::filesystem::path& path, double dpi) {
        path_ = path;
        kind_ = FileKind::pdf;
        dpi_ = dpi;
        std::string json;
        std::size_t pdf_pages = 0;
        try {
            QPDF pdf;
            pdf.setSuppressWarnings(true);
            pdf.processFile(path.c_str());
            auto all = QPDFPageDocumentHelper(pdf).getAllPages();
            pdf_pages = all.size();
            if (!all.empty()) {
                QPDFObjectHandle box = all.front().getAttribute("/MediaBox", false);
                if (box.isRectangle()) {
                    const auto r = box.getArrayAsRectangle();
                    declared_w_ = (r.urx - r.llx) / kPtPerMm, declared_h_ = (r.ury - r.lly) / kPtPerMm;
                }
            }
            // A file qpdf had to repair (truncated, damaged xref) is not what was written.
            if (pdf.anyWarnings()) throw ReadError(path.string() + ": damaged or truncated PDF");
            QPDFObjectHandle info = pdf.getTrailer().getKey("/Info");
            if (!info.isDictionary() || !info.getKey("/ChromaTagManifest").isString())
                throw ReadError(path.string() + ": no ChromaTag manifest (not written by chromatag-gen?)");
            json = info.getKey("/ChromaTagManifest").getUTF8Value();
            QPDFObjectHandle intents = pdf.getRoot().getKey("/OutputIntents");
            if (intents.isArray() && intents.getArrayNItems() > 0) {
                QPDFObjectHandle icc = intents.getArrayItem(0).getKey("/DestOutputProfile");
                if (icc.isStream()) {
                    const auto data = icc.getStreamData();
                    embedded_md5_ = icc_md5({data->getBuffer(), data->getSize()});
                }
            }
        } catch (const QPDFExc& e) {
            throw ReadError(path.string() + ": not a readable PDF (" + e.getMessageDetail() + ")");
        } catch (const std::runtime_error& e) {
            if (dynamic_cast<const ReadError*>(&e)) throw;
            throw ReadError(path.string() + ": not a readable PDF (" + e.what() + ")");
        }
        manifest_ = parse_manifest(json, path.string());
        if (pdf_pages != manifest_.pages.size())
            throw ReadError(path.string() + ": has " + std::to_string(pdf_pages) + " pages, its manifest " +
                            std::to_string(manifest_.pages.size()));

        dir_.make(path);
        // DeviceCMYK through the file's output intent, relative colorimetric
        // without black point compensation: the transform the palette was
        // predicted with. Page size fixed to the manifest's, in points. Long
        // files are split between two Ghostscripts, one a core.
        const std::size_t n = manifest_.pages.size();
        const std::size_t parts = std::min<std::size_t>(n, std::max(1u, std::thread::hardware_concurrency()) > 1 ? 2 : 1);
        std::vector<pid_t> pids;
        std::string problem;
        for (std::size_t part = 0; part < parts; ++part) {
            const std::size_t first = part * n / parts, last = (part + 1) * n / parts;  // [first, last)
            first_page_.push_back(first);
            pids.push_back(start_ghostscript(
                {"gs", "-q", "-dSAFER", "-dBATCH", "-dNOPAUSE", "-sDEVICE=png16m", "-dUsePDFX3Profile",
                 "-dRenderIntent=1", "-dBlackPtComp=0", "-dTextAlphaBits=4", "-dGraphicsAlphaBits=4",
                 "-r" + std::to_string(dpi),
                 "-dDEVICEWIDTHPOINTS=" + std::to_string(manifest_.paper_width_mm * kPtPerMm),
                 "-dDEVICEHEIGHTPOINTS=" + std::to_string(manifest_.paper_height_mm * kPtPerMm), "-dFIXEDMEDIA",
                 "-dFirstPage=" + std::to_string(first + 1), "-dLastPage=" + std::to_string(last),
                 "-sOutputFile=" + (dir_ / ("part" + std::to_string(part) + "-%d.png")).string(),
                 std::filesystem::absolute(path).string()},  // never read as a switch
                dir_ / ("gs" + std::to_string(part) + ".log"), problem));
        }
        for (std::size_t part = 0; part < pids.size(); ++part) {
            if (pids[part] < 0) continue;
            const std::string p = wait_ghostscript(pids[part], dir_ / ("gs" + std::to_string(part) + ".log"));
            if (problem.empty()) problem = p;
        }
        if (!problem.empty()) throw ReadError(path.string() + ": " + problem);
    }

    cv::Mat page(std::size_t i) const override {
        std::size_t part = first_page_.size() - 1;
        while (first_page_[part] > i) --part;
        const auto file = dir_ / ("part" + std::to_string(part) + "-" + std::to_string(i - first_page_[part] + 1) + ".png");
        cv::Mat img = cv::imread(file.string(), cv::IMREAD_COLOR);
        if (img.empty()) throw ReadError(path_.string() + ": Ghostscript rendered no page " + std::to_string(i + 1));
        const cv::Size want = page_pixels(manifest_, dpi_);
        if (img.size() != want) cv::resize(img, img, want, 0, 0, cv::INTER_AREA);
        return img;
    }

private:
    // Removed with everything in it however the constructor ends.
    struct Folder {
        std::filesystem::path path;
        void make(const std::filesystem::path& file) {
            std::string t = (std::filesystem::temp_directory_path() / "chromatag-verify-XXXXXX").string();
            if (!::mkdtemp(t.data())) throw ReadError(file.string() + ": cannot make a temporary folder");
            path = t;
            track_folder(path, true);
        }
        ~Folder() {
            if (path.empty()) return;
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
            track_folder(path, false);
        }
        std::filesystem::path operator/(const std::string& name) const { return path / name; }
    };
    Folder dir_;
    std::vector<std::size_t> first_page_;  // first page of each Ghostscript's part
};

}  // namespace

void stop_renderers() noexcept {
    stopping = true;  // and none started after this
    for (auto& slot : renderers)
        if (const pid_t pid = slot.load(); pid > 0) ::kill(pid, SIGTERM);
}

void remove_render_folders() noexcept {
    // The Ghostscripts told to stop may write a page more: give them up to
    // two seconds to be gone (their waiting threads clear the slots).
    for (int i = 0; i < 200; ++i) {
        bool running = false;
        for (auto& slot : renderers) running = running || slot.load() > 0;
        if (!running) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::lock_guard lock(folders_mutex);
    for (const std::filesystem::path& dir : folders) {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    folders.clear();
}

std::unique_ptr<OutputFile> OutputFile::open(const std::filesystem::path& path, double dpi) {
    if (!(dpi >= 36 && dpi <= 1200)) throw ReadError(path.string() + ": DPI " + std::to_string(dpi) + " out of range (36-1200)");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw ReadError(path.string() + ": no such file");
    const std::string ext = lower_extension(path);
    if (ext == ".png") return std::make_unique<PngFile>(path, dpi);
    if (ext == ".svg") return std::make_unique<SvgFile>(path, dpi);
    if (ext == ".pdf") return std::make_unique<PdfFile>(path, dpi);
    throw ReadError(path.string() + ": not a PDF, SVG or PNG file (by its name)");
}

}  // namespace chromatag
