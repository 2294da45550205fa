#include "core/image.h"

#include <cstdlib>
#include <cstring>
#include <new>

namespace st {
namespace {

uint8_t* allocateAligned(size_t bytes) {
    // One extra row of slack lets SIMD kernels over-read the last row safely.
    const size_t total = (bytes + kRowAlignment + kRowAlignment - 1) / kRowAlignment * kRowAlignment;
    void* p = std::aligned_alloc(kRowAlignment, total);
    if (!p) throw std::bad_alloc();
    std::memset(p, 0, total);
    return static_cast<uint8_t*>(p);
}

}  // namespace

void Image::FreeDeleter::operator()(uint8_t* p) const { std::free(p); }
void Plane::FreeDeleter::operator()(uint8_t* p) const { std::free(p); }

Image::Image(int width, int height, PixelFormat format)
    : width_(width), height_(height), format_(format) {
    stride_ = alignedStride(width * bytesPerPixel(format));
    const size_t plane0 = size_t(stride_) * height;
    size_t bytes = plane0;
    if (format == PixelFormat::kNv12) {
        plane1Offset_ = plane0;
        bytes += size_t(stride_) * ((height + 1) / 2);
    }
    storage_.reset(allocateAligned(bytes));
}

ImageView Image::view() const {
    ImageView v{storage_.get(), width_, height_, stride_, format_, nullptr, 0};
    if (format_ == PixelFormat::kNv12) {
        v.plane1 = storage_.get() + plane1Offset_;
        v.stride1 = stride_;
    }
    return v;
}

Plane::Plane(int width, int height) : width_(width), height_(height) {
    stride_ = alignedStride(width);
    storage_.reset(allocateAligned(size_t(stride_) * height));
}

}  // namespace st
