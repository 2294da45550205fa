#include "vision/morphology.h"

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
    for (int y = 0; y < src.height(); ++y) {
        const uint64_t* s = src.row(cls, y);
        uint64_t* d = dst.row(cls, y);
        auto word = [&](int i) -> uint64_t {
            if (i < 0 || i >= n) return outside;
            return i == n - 1 ? (s[i] & last) | (outside & ~last) : s[i];
        };
        uint64_t prev = outside, cur = word(0);
        for (int i = 0; i < n; ++i) {
            const uint64_t next = word(i + 1);
            uint64_t acc = cur;
            for (int k = 1; k <= r; ++k) {
                const uint64_t left = (cur << k) | (prev >> (64 - k));   // pixel x - k
                const uint64_t right = (cur >> k) | (next << (64 - k));  // pixel x + k
                acc = kAnd ? (acc & left & right) : (acc | left | right);
            }
            d[i] = acc;
            prev = cur;
            cur = next;
        }
        d[n - 1] &= last;
    }
}

template <bool kAnd>
void vertical(const ClassMask& src, ClassMask& dst, int cls, int r) {
    const int n = src.words(), h = src.height();
    for (int y = 0; y < h; ++y) {
        uint64_t* d = dst.row(cls, y);
        const uint64_t* s = src.row(cls, y);
        for (int i = 0; i < n; ++i) d[i] = s[i];
        // Rows outside the mask are neutral, so the window is simply clipped.
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
            if (yy == y) continue;
            const uint64_t* t = src.row(cls, yy);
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
