#include "chromatag/family.hpp"
#include "common/text.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace chromatag {
namespace {

struct Entry {
    const char* name;
    apriltag_family_t* (*create)();
    void (*destroy)(apriltag_family_t*);
};

// The families libapriltag 3.3 ships, by the names it gives them.
constexpr Entry kFamilies[] = {
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

}  // namespace

Family::Family(std::string name, apriltag_family* (*create)(), void (*destroy)(apriltag_family*))
    : name_(std::move(name)), create_(create), destroy_(destroy), raw_(create()) {}

Family::~Family() { destroy_(raw_); }

const Family& Family::get(std::string_view name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<Family>, std::less<>> loaded;
    std::lock_guard lock(mutex);
    if (auto it = loaded.find(name); it != loaded.end()) return *it->second;
    for (const Entry& e : kFamilies) {
        if (name == e.name) {
            auto family = std::unique_ptr<Family>(new Family(e.name, e.create, e.destroy));
            return *loaded.emplace(e.name, std::move(family)).first->second;
        }
    }
    throw std::invalid_argument("unknown family '" + std::string(name) + "' (known: " + text::joined(names()) + ")");
}

std::vector<std::string> Family::names() {
    std::vector<std::string> out;
    for (const Entry& e : kFamilies) out.emplace_back(e.name);
    return out;
}

std::uint32_t Family::size() const { return raw_->ncodes; }
int Family::total_width() const { return raw_->total_width; }
int Family::width_at_border() const { return raw_->width_at_border; }
bool Family::reversed_border() const { return raw_->reversed_border; }
int Family::bits() const { return static_cast<int>(raw_->nbits); }
int Family::hamming() const { return static_cast<int>(raw_->h); }
// libapriltag stores negative positions as wrapped unsigned values.
int Family::bit_x(int i) const { return static_cast<std::int32_t>(raw_->bit_x[i]); }
int Family::bit_y(int i) const { return static_cast<std::int32_t>(raw_->bit_y[i]); }

std::uint64_t Family::code(std::uint32_t id) const {
    if (id >= raw_->ncodes) throw std::out_of_range("id " + std::to_string(id) + " not in " + name_);
    return raw_->codes[id];
}

const CellGrid& Family::layout() const {
    std::call_once(layout_once_, [this] {
        layout_ = render(0);
        const int off = border_offset();
        for (int i = 0; i < bits(); ++i) layout_.at(bit_x(i) + off, bit_y(i) + off) = kDataCell;
    });
    return layout_;
}

CellGrid Family::render(std::uint32_t id) const {
    if (id >= raw_->ncodes) throw std::out_of_range("id " + std::to_string(id) + " not in " + name_);
    image_u8_t* im = apriltag_to_image(raw_, static_cast<int>(id));
    CellGrid grid{im->width, std::vector<std::uint8_t>(static_cast<std::size_t>(im->width * im->height))};
    for (int y = 0; y < im->height; ++y)
        for (int x = 0; x < im->width; ++x) grid.at(x, y) = im->buf[y * im->stride + x] ? 1 : 0;
    // libapriltag 3.3 does not export image_u8_destroy; the image is two
    // plain allocations.
    std::free(im->buf);
    std::free(im);
    return grid;
}

}  // namespace chromatag
