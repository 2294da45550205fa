#pragma once

#include <cstdint>
#include <memory>

#include "core/image.h"

namespace st {

inline constexpr int kMaxClasses = 8;

// Per-class binary masks, bit-packed: one plane per colour class, each row a run of
// 64-bit words, pixel x at bit (x % 64) of word (x / 64). Bits past the width are zero.
// Packing is why morphology and run extraction are cheap: one word covers 64 pixels of
// a class, so one class costs 1/8 of a byte mask and eight classes cost the same.
// Storage is allocated once for the largest window; setSize() never allocates.
class ClassMask {
public:
    ClassMask() = default;
    ClassMask(int maxWidth, int maxHeight, int classes);

    // Current extent (<= the maximum). Contents are unspecified until written.
    void setSize(int width, int height);
    void clear();  // all bits of the current extent to zero

    int width() const { return width_; }
    int height() const { return height_; }
    int classes() const { return classes_; }
    int maxWidth() const { return maxWidth_; }
    int maxHeight() const { return maxHeight_; }
    int words() const { return (width_ + 63) / 64; }  // words per row in use
    int wordStride() const { return wordStride_; }

    uint64_t* row(int cls, int y) { return data_.get() + offset(cls, y); }
    const uint64_t* row(int cls, int y) const { return data_.get() + offset(cls, y); }
    bool test(int cls, int x, int y) const { return row(cls, y)[x >> 6] >> (x & 63) & 1; }
    void set(int cls, int x, int y) { row(cls, y)[x >> 6] |= uint64_t(1) << (x & 63); }
    // Mask of the valid bits in the last word of a row.
    uint64_t lastWordMask() const {
        return (width_ & 63) ? (uint64_t(1) << (width_ & 63)) - 1 : ~uint64_t(0);
    }

    // Byte mask with bit k set where class k is (for display, tests, OpenCV).
    void toBytes(const PlaneView& out) const;
    // The reverse; bits of classes >= classes() are ignored. Sets the size to out's.
    void fromBytes(const PlaneView& in);

private:
    size_t offset(int cls, int y) const {
        return (size_t(cls) * maxHeight_ + size_t(y)) * size_t(wordStride_);
    }
    std::unique_ptr<uint64_t[]> data_;
    int maxWidth_ = 0, maxHeight_ = 0, classes_ = 0, wordStride_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace st
