#include "vision/classifier.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "vision/classify_kernels.h"

namespace st {
namespace {

// Half-plane through the grey axis at hue t (real, HSV_FULL units), positive on the side
// of increasing hue: f = n . (R, G, B) with n = 128 * (grey x P(t)), P(t) the fully
// saturated colour of hue t on the HSV hexagon. Returned as (a, b) with
// f = a (R - B) + b (G - B), which holds because n sums to zero.
// The entry between P's maximum and minimum is exactly +-128; of the other two only one
// is rounded and the last is set so that the sum stays zero: |f| <= 128 * 255 fits int16,
// and the rounding error is below diff / 2, a sixth of a hue LSB.
void halfPlane(double t, int& a, int& b) {
    t = std::fmod(t, 256.0);
    if (t < 0) t += 256.0;
    const double x = t * 6.0 / 256.0;
    const int sector = std::min(int(x), 5);
    const double phi = x - sector;
    double p[3];  // R, G, B of the hexagon point
    switch (sector) {
        case 0: p[0] = 1, p[1] = phi, p[2] = 0; break;
        case 1: p[0] = 1 - phi, p[1] = 1, p[2] = 0; break;
        case 2: p[0] = 0, p[1] = 1, p[2] = phi; break;
        case 3: p[0] = 0, p[1] = 1 - phi, p[2] = 1; break;
        case 4: p[0] = phi, p[1] = 0, p[2] = 1; break;
        default: p[0] = 1, p[1] = 0, p[2] = 1 - phi; break;
    }
    const double n[3] = {128 * (p[2] - p[1]), 128 * (p[0] - p[2]), 128 * (p[1] - p[0])};
    int j = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(n[i]) > std::fabs(n[j])) j = i;
    const int k = (j + 1) % 3, l = (j + 2) % 3;
    int in[3];
    in[j] = int(std::lround(n[j]));  // +-128
    in[k] = int(std::lround(n[k]));
    in[l] = -in[j] - in[k];
    a = in[0];
    b = in[1];
}

struct Compile {
    CompiledClass operator()(const HueWindow& m) const {
        CompiledClass c;
        c.kind = CompiledClass::Kind::kHueWindow;
        const int width = ((m.hueHi - m.hueLo) & 255) + 1;  // arc length in LSB
        int a, b;
        halfPlane(m.hueLo - 0.5, a, b);
        c.a1 = int16_t(a), c.b1 = int16_t(b);
        halfPlane(m.hueHi + 0.5, a, b);
        c.a2 = int16_t(-a), c.b2 = int16_t(-b);
        c.anyOf = width > 128;
        c.satMin = m.satMin < 1 ? 1 : m.satMin;
        c.valMin = m.valMin, c.valMax = m.valMax;
        return c;
    }
    CompiledClass operator()(const HueSatRadius& m) const {
        CompiledClass c;
        c.kind = CompiledClass::Kind::kHueSatRadius;
        c.hue = m.hue, c.sat = m.sat;
        c.radius2 = uint16_t(std::min(int(m.radius) * m.radius, 65535));
        c.valMin = m.valMin, c.valMax = m.valMax;
        return c;
    }
    CompiledClass operator()(const RgbBox& m) const {
        CompiledClass c;
        c.kind = CompiledClass::Kind::kRgbBox;
        c.lo[0] = m.lo.r, c.lo[1] = m.lo.g, c.lo[2] = m.lo.b;
        c.hi[0] = m.hi.r, c.hi[1] = m.hi.g, c.hi[2] = m.hi.b;
        return c;
    }
    CompiledClass operator()(const RgbDistance& m) const {
        CompiledClass c;
        c.kind = CompiledClass::Kind::kRgbDistance;
        c.centre[0] = m.centre.r, c.centre[1] = m.centre.g, c.centre[2] = m.centre.b;
        c.radius2 = uint16_t(std::min(int(m.radius) * m.radius, 65535));
        return c;
    }
};

// Sets bits [offset, offset + count) of dst to the first `count` bits of src (whose bits
// past count are zero), ORing with what is there.
void orBits(uint64_t* dst, int offset, const uint64_t* src, int count) {
    const int shift = offset & 63;
    uint64_t* d = dst + (offset >> 6);
    const int words = (count + 63) / 64;
    for (int i = 0; i < words; ++i) {
        d[i] |= src[i] << shift;
        // Bits carried into the next word exist only if they are inside the range.
        if (shift && (src[i] >> (64 - shift))) d[i + 1] |= src[i] >> (64 - shift);
    }
}

// Rows of `image` (already the region to classify) fed to the row kernel, `chunk`
// pixels at a time; emit(y, x0, width, words) receives each chunk's bits.
template <class Emit>
void forEachChunk(const ImageView& image, int chunk, const CompiledClass* classes, int count,
                  uint64_t* const* out, Emit&& emit) {
    const bool bayer = isBayer(image.format);
    const int bpp = bytesPerPixel(image.format);
    for (int y = 0; y < image.height; y += bayer ? 2 : 1) {
        for (int x0 = 0; x0 < image.width; x0 += chunk) {
            kernels::RowInput in;
            in.format = image.format;
            in.width = std::min(chunk, image.width - x0);
            in.row = image.row(y) + ptrdiff_t(x0) * bpp;
            if (image.format == PixelFormat::kNv12) in.row1 = image.row1(y / 2) + x0;
            if (bayer) in.row1 = y + 1 < image.height ? in.row + image.stride : nullptr;
            if (bayer && !in.row1) {
                // An odd last row has no complete cells.
                for (int k = 0; k < count; ++k) std::memset(out[k], 0, size_t(in.width + 63) / 64 * 8);
            } else {
                kernels::classifyRowSimd(classes, count, in, out);
            }
            emit(y, x0, in.width);
            if (bayer && y + 1 < image.height) emit(y + 1, x0, in.width);
        }
    }
}

}  // namespace

CompiledClass compileModel(const ColourModel& model) {
    CompiledClass c = std::visit(Compile{}, model);
    // On GREY, R = G = B = Y: every model is an interval of Y (hue windows are empty,
    // the (H, S) radius is all or nothing within its value limits, boxes and spheres are
    // convex), found once from the reference test.
    int lo = 256, hi = -1;
    for (int y = 0; y < 256; ++y) {
        const uint8_t v = uint8_t(y);
        if (kernels::classBits(&c, 1, Rgb{v, v, v})) {
            lo = std::min(lo, y);
            hi = y;
        }
    }
    c.greyLo = uint8_t(lo > 255 ? 1 : lo);
    c.greyHi = uint8_t(hi < 0 ? 0 : hi);
    return c;
}

Classifier::Classifier(std::span<const ColourModel> models) {
    if (models.size() > size_t(kMaxClasses))
        throw std::invalid_argument("classifier: " + std::to_string(models.size()) +
                                    " colour classes given, at most " +
                                    std::to_string(kMaxClasses) + " supported");
    for (const ColourModel& m : models) classes_[count_++] = compileModel(m);
}

uint8_t Classifier::classBits(Rgb c) const { return kernels::classBits(classes_, count_, c); }

int Classifier::classify(const ImageView& image, ClassMask& mask) const {
    if (image.empty() || mask.classes() < count_ || image.width > mask.maxWidth() ||
        image.height > mask.maxHeight())
        return -EINVAL;
    mask.setSize(image.width, image.height);
    uint64_t* out[kMaxClasses];
    const int words = mask.words();
    for (int y = 0; y < image.height; ++y) {
        for (int k = 0; k < count_; ++k) out[k] = mask.row(k, y);
        const bool bayer = isBayer(image.format);
        if (bayer && (y & 1)) continue;
        kernels::RowInput in;
        in.format = image.format;
        in.width = image.width;
        in.row = image.row(y);
        if (image.format == PixelFormat::kNv12) in.row1 = image.row1(y / 2);
        if (bayer) {
            if (y + 1 == image.height) {
                for (int k = 0; k < count_; ++k) std::memset(out[k], 0, size_t(words) * 8);
                continue;
            }
            in.row1 = image.row(y + 1);
        }
        kernels::classifyRowSimd(classes_, count_, in, out);
        if (bayer)
            for (int k = 0; k < count_; ++k)
                std::memcpy(mask.row(k, y + 1), out[k], size_t(words) * 8);
    }
    for (int k = count_; k < mask.classes(); ++k)
        for (int y = 0; y < image.height; ++y) std::memset(mask.row(k, y), 0, size_t(words) * 8);
    return 0;
}

int Classifier::classify(const ImageView& image, std::span<const Rect> windows,
                         ClassMask& mask) const {
    if (image.empty() || mask.classes() < count_ || image.width > mask.maxWidth() ||
        image.height > mask.maxHeight())
        return -EINVAL;
    mask.setSize(image.width, image.height);
    mask.clear();
    constexpr int kChunk = 1024;  // pixels per kernel call (stack buffer below)
    uint64_t bits[kMaxClasses][kChunk / 64];
    uint64_t* out[kMaxClasses];
    for (int k = 0; k < kMaxClasses; ++k) out[k] = bits[k];
    for (const Rect& w : windows) {
        const Rect r = clipWindow(image, w);
        if (r.empty()) continue;
        forEachChunk(image.roi(r), kChunk, classes_, count_, out, [&](int y, int x0, int n) {
            for (int k = 0; k < count_; ++k) orBits(mask.row(k, r.y + y), r.x + x0, bits[k], n);
        });
    }
    return 0;
}

Rect clipWindow(const ImageView& image, const Rect& window) {
    Rect r = intersect(window, image.bounds());
    if (r.empty()) return Rect{};
    r = intersect(alignOutwards(r, xAlignment(image.format), yAlignment(image.format)),
                  image.bounds());
    return r;
}

}  // namespace st
