#include "vision/class_mask.h"

#include <cassert>
#include <cstring>

namespace st {

ClassMask::ClassMask(int maxWidth, int maxHeight, int classes)
    : maxWidth_(maxWidth), maxHeight_(maxHeight), classes_(classes) {
    assert(maxWidth > 0 && maxHeight > 0 && classes > 0 && classes <= kMaxClasses);
    wordStride_ = (maxWidth + 63) / 64;
    const size_t words = size_t(wordStride_) * size_t(maxHeight) * size_t(classes);
    data_ = std::make_unique<uint64_t[]>(words);  // zeroed
    width_ = maxWidth;
    height_ = maxHeight;
}

void ClassMask::setSize(int width, int height) {
    assert(width >= 0 && height >= 0 && width <= maxWidth_ && height <= maxHeight_);
    width_ = width;
    height_ = height;
}

void ClassMask::clear() {
    for (int k = 0; k < classes_; ++k)
        for (int y = 0; y < height_; ++y) std::memset(row(k, y), 0, size_t(words()) * 8);
}

void ClassMask::toBytes(const PlaneView& out) const {
    assert(out.width == width_ && out.height == height_);
    for (int y = 0; y < height_; ++y) {
        uint8_t* o = out.row(y);
        std::memset(o, 0, size_t(width_));
        for (int k = 0; k < classes_; ++k) {
            const uint64_t* r = row(k, y);
            for (int x = 0; x < width_; ++x) o[x] |= uint8_t((r[x >> 6] >> (x & 63) & 1) << k);
        }
    }
}

void ClassMask::fromBytes(const PlaneView& in) {
    setSize(in.width, in.height);
    for (int k = 0; k < classes_; ++k)
        for (int y = 0; y < height_; ++y) {
            uint64_t* r = row(k, y);
            std::memset(r, 0, size_t(words()) * 8);
            const uint8_t* p = in.row(y);
            for (int x = 0; x < width_; ++x)
                r[x >> 6] |= uint64_t(p[x] >> k & 1) << (x & 63);
        }
}

}  // namespace st
