#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/pixel_format.h"
#include "core/rect.h"

namespace st {

// A borrowed, read-only camera image: pixels stay owned by whoever produced them
// (a driver buffer, a decoded file). Rows are `stride` bytes apart; NV12 has a second
// plane (interleaved UV, half height) at `plane1` with its own stride.
struct ImageView {
    const uint8_t* data = nullptr;
    int width = 0;
    int height = 0;
    int stride = 0;  // bytes between the starts of consecutive rows of plane 0
    PixelFormat format = PixelFormat::kGrey;
    const uint8_t* plane1 = nullptr;  // NV12 only
    int stride1 = 0;

    bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
    Rect bounds() const { return Rect{0, 0, width, height}; }
    const uint8_t* row(int y) const { return data + ptrdiff_t(y) * stride; }
    const uint8_t* row1(int y) const { return plane1 + ptrdiff_t(y) * stride1; }

    // Sub-image without copying. `r` must lie inside the image and keep the format's
    // macropixel alignment (see xAlignment/yAlignment); use alignOutwards first.
    ImageView roi(const Rect& r) const {
        assert(r.x >= 0 && r.y >= 0 && r.right() <= width && r.bottom() <= height);
        assert(r.x % xAlignment(format) == 0 && r.y % yAlignment(format) == 0);
        ImageView v = *this;
        v.data = data + ptrdiff_t(r.y) * stride + ptrdiff_t(r.x) * bytesPerPixel(format);
        v.width = r.width;
        v.height = r.height;
        if (format == PixelFormat::kNv12)
            v.plane1 = plane1 + ptrdiff_t(r.y / 2) * stride1 + r.x;
        return v;
    }
};

// A writable single-channel 8-bit plane, e.g. a class mask (one bit per colour class).
struct PlaneView {
    uint8_t* data = nullptr;
    int width = 0;
    int height = 0;
    int stride = 0;

    bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
    Rect bounds() const { return Rect{0, 0, width, height}; }
    uint8_t* row(int y) const { return data + ptrdiff_t(y) * stride; }
    uint8_t& at(int x, int y) const { return row(y)[x]; }
    PlaneView roi(const Rect& r) const {
        assert(r.x >= 0 && r.y >= 0 && r.right() <= width && r.bottom() <= height);
        return PlaneView{row(r.y) + r.x, r.width, r.height, stride};
    }
};

// Rows of owned images are padded to this many bytes so that every row starts on a
// cache line and SIMD kernels may read a whole vector past the last pixel.
inline constexpr int kRowAlignment = 64;

// Owned, aligned pixel storage, allocated once at configuration time (never per frame).
class Image {
public:
    Image() = default;
    Image(int width, int height, PixelFormat format);

    ImageView view() const;
    uint8_t* mutableData() { return storage_.get(); }
    uint8_t* mutableRow(int y) { return storage_.get() + ptrdiff_t(y) * stride_; }
    uint8_t* mutablePlane1() { return storage_.get() + plane1Offset_; }
    int width() const { return width_; }
    int height() const { return height_; }
    int stride() const { return stride_; }
    int stride1() const { return stride_; }
    PixelFormat format() const { return format_; }
    bool empty() const { return !storage_; }

private:
    struct FreeDeleter {
        void operator()(uint8_t* p) const;
    };
    std::unique_ptr<uint8_t[], FreeDeleter> storage_;
    int width_ = 0;
    int height_ = 0;
    int stride_ = 0;
    size_t plane1Offset_ = 0;
    PixelFormat format_ = PixelFormat::kGrey;
};

// Owned 8-bit plane with aligned, padded rows (masks, labels, work buffers).
class Plane {
public:
    Plane() = default;
    Plane(int width, int height);

    PlaneView view() const { return PlaneView{storage_.get(), width_, height_, stride_}; }
    int width() const { return width_; }
    int height() const { return height_; }
    int stride() const { return stride_; }
    bool empty() const { return !storage_; }

private:
    struct FreeDeleter {
        void operator()(uint8_t* p) const;
    };
    std::unique_ptr<uint8_t[], FreeDeleter> storage_;
    int width_ = 0;
    int height_ = 0;
    int stride_ = 0;
};

constexpr int alignedStride(int bytes) {
    return (bytes + kRowAlignment - 1) / kRowAlignment * kRowAlignment;
}

}  // namespace st
