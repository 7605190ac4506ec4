#pragma once
// Owners for the handles of the C libraries the toolkit draws, converts
// and reads with (Cairo, Little CMS, libpng, librsvg), so that every way
// out of a function, an exception included, frees what it made.
#include <cairo.h>
#include <lcms2.h>
#include <librsvg/rsvg.h>
#include <png.h>

#include <memory>
#include <string>

namespace chromatag::io {

// Calls a library's free function; unique_ptr never passes it null.
template <auto Free>
struct Freer {
    template <typename Handle>
    void operator()(Handle handle) const noexcept {
        Free(handle);
    }
};

using CairoContext = std::unique_ptr<cairo_t, Freer<cairo_destroy>>;
using CairoSurface = std::unique_ptr<cairo_surface_t, Freer<cairo_surface_destroy>>;

// cmsHPROFILE and cmsHTRANSFORM are both void*: the free function is what
// tells the two apart.
using LcmsProfile = std::unique_ptr<void, Freer<cmsCloseProfile>>;
using LcmsTransform = std::unique_ptr<void, Freer<cmsDeleteTransform>>;

using SvgDocument = std::unique_ptr<RsvgHandle, Freer<g_object_unref>>;

// Where a GLib call reports its error (its GError** argument), freed here.
class GlibError {
public:
    GlibError() = default;
    ~GlibError() {
        if (error_) g_error_free(error_);
    }
    GlibError(const GlibError&) = delete;
    GlibError& operator=(const GlibError&) = delete;

    GError** out() { return &error_; }
    std::string message() const { return error_ ? error_->message : "unknown error"; }

private:
    GError* error_ = nullptr;
};

// libpng's struct and its info struct, freed together. libpng reports
// errors by longjmp: make the owner before setjmp and let it go when the
// function returns, so that no jump skips a destructor.
class PngStructs {
public:
    PngStructs(const PngStructs&) = delete;
    PngStructs& operator=(const PngStructs&) = delete;

    // False when libpng could not allocate them.
    explicit operator bool() const { return png_ && info_; }
    png_structp png() const { return png_; }
    png_infop info() const { return info_; }

protected:
    explicit PngStructs(png_structp png) : png_(png), info_(png ? png_create_info_struct(png) : nullptr) {}
    ~PngStructs() = default;
    png_structp png_;
    png_infop info_;
};

class PngReader : public PngStructs {
public:
    PngReader(png_error_ptr on_error, png_error_ptr on_warning)
        : PngStructs(png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning)) {}
    ~PngReader() { png_destroy_read_struct(&png_, &info_, nullptr); }
};

// With no handlers given, libpng's own print its messages on stderr.
class PngWriter : public PngStructs {
public:
    explicit PngWriter(png_error_ptr on_error = nullptr, png_error_ptr on_warning = nullptr)
        : PngStructs(png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning)) {}
    ~PngWriter() { png_destroy_write_struct(&png_, &info_); }
};

}  // namespace chromatag::io
