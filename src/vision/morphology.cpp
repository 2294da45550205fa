#include "vision/morphology.h"

#include <algorithm>
#include <cassert>

namespace st {
namespace {

// One pass of a (2r+1)-wide erosion (kAnd) or dilation along rows: word-parallel, each
// word holding 64 pixels, neighbours brought in by shifting across word boundaries.
// Pixels outside the row are neutral: ones for erosion, zeros for dilation.
template <bool kAnd>
void horizontal(const ClassMask& src, ClassMask& dst, int cls, int r) {
    const int n = src.words();
    const uint64_t last = src.lastWordMask();
    const uint64_t outside = kAnd ? ~uint64_t(0) : 0;
    // The row with one neutral guard word on each side and its padding bits neutral, so
    // the loop below has no edge cases (and the compiler can vectorise it).
    constexpr int kChunk = 256;  // words per pass: 16384 pixels
    uint64_t buf[kChunk + 2];
    for (int y = 0; y < src.height(); ++y) {
        const uint64_t* s = src.row(cls, y);
        uint64_t* d = dst.row(cls, y);
        for (int c0 = 0; c0 < n; c0 += kChunk) {
            const int m = std::min(kChunk, n - c0);
            buf[0] = c0 > 0 ? s[c0 - 1] : outside;
            for (int i = 0; i < m; ++i) buf[i + 1] = s[c0 + i];
            buf[m + 1] = c0 + m < n ? s[c0 + m] : outside;
            if (c0 + m == n) buf[m] = (buf[m] & last) | (outside & ~last);
            if (r == 1) {
                for (int i = 1; i <= m; ++i) {
                    const uint64_t cur = buf[i];
                    const uint64_t left = (cur << 1) | (buf[i - 1] >> 63);
                    const uint64_t right = (cur >> 1) | (buf[i + 1] << 63);
                    d[c0 + i - 1] = kAnd ? (cur & left & right) : (cur | left | right);
                }
            } else {
                for (int i = 1; i <= m; ++i) {
                    const uint64_t cur = buf[i];
                    uint64_t acc = cur;
                    for (int k = 1; k <= r; ++k) {
                        const uint64_t left = (cur << k) | (buf[i - 1] >> (64 - k));
                        const uint64_t right = (cur >> k) | (buf[i + 1] << (64 - k));
                        acc = kAnd ? (acc & left & right) : (acc | left | right);
                    }
                    d[c0 + i - 1] = acc;
                }
            }
        }
        d[n - 1] &= last;
    }
}

template <bool kAnd>
void vertical(const ClassMask& src, ClassMask& dst, int cls, int r) {
    const int n = src.words(), h = src.height();
    for (int y = 0; y < h; ++y) {
        uint64_t* __restrict d = dst.row(cls, y);
        // Rows outside the mask are neutral, so the window is simply clipped.
        const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
        const uint64_t* __restrict first = src.row(cls, y0);
        for (int i = 0; i < n; ++i) d[i] = first[i];
        for (int yy = y0 + 1; yy <= y1; ++yy) {
            const uint64_t* __restrict t = src.row(cls, yy);
            if (kAnd)
                for (int i = 0; i < n; ++i) d[i] &= t[i];
            else
                for (int i = 0; i < n; ++i) d[i] |= t[i];
        }
    }
}

template <bool kAnd>
void pass(const ClassMask& src, ClassMask& dst, ClassMask& scratch, int r) {
    for (int k = 0; k < src.classes(); ++k) {
        horizontal<kAnd>(src, scratch, k, r);
        vertical<kAnd>(scratch, dst, k, r);
    }
}

}  // namespace

void morphology(MorphOp op, int kernelSize, const ClassMask& src, ClassMask& dst,
                ClassMask& scratch) {
    assert(kernelSize >= 1 && kernelSize % 2 == 1 && kernelSize < 128);
    assert(dst.classes() >= src.classes() && scratch.classes() >= src.classes());
    dst.setSize(src.width(), src.height());
    scratch.setSize(src.width(), src.height());
    const int r = kernelSize / 2;
    if (src.width() == 0 || src.height() == 0) return;
    if (r == 0) {
        if (&dst != &src)
            for (int k = 0; k < src.classes(); ++k)
                for (int y = 0; y < src.height(); ++y)
                    for (int i = 0; i < src.words(); ++i) dst.row(k, y)[i] = src.row(k, y)[i];
        return;
    }
    switch (op) {
        case MorphOp::kErode: pass<true>(src, dst, scratch, r); break;
        case MorphOp::kDilate: pass<false>(src, dst, scratch, r); break;
        case MorphOp::kOpen:
            pass<true>(src, dst, scratch, r);
            pass<false>(dst, dst, scratch, r);
            break;
        case MorphOp::kClose:
            pass<false>(src, dst, scratch, r);
            pass<true>(dst, dst, scratch, r);
            break;
    }
}

}  // namespace st
