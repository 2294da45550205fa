#include "vision/morphology.h"

#include <algorithm>
#include <cassert>

namespace st {
namespace {

// The (2r+1)-wide erosion (kAnd) or dilation of word `cur` given its neighbours: 64
// pixels at once, neighbours shifted in across the word boundaries (r <= 63).
template <bool kAnd>
inline uint64_t rowWord(uint64_t prev, uint64_t cur, uint64_t next, int r) {
    if (r == 1) {
        const uint64_t left = (cur << 1) | (prev >> 63);
        const uint64_t right = (cur >> 1) | (next << 63);
        return kAnd ? (cur & left & right) : (cur | left | right);
    }
    uint64_t acc = cur;
    for (int k = 1; k <= r; ++k) {
        const uint64_t left = (cur << k) | (prev >> (64 - k));
        const uint64_t right = (cur >> k) | (next << (64 - k));
        acc = kAnd ? (acc & left & right) : (acc | left | right);
    }
    return acc;
}

// One pass along the rows. Pixels outside the row are neutral (ones for erosion, zeros
// for dilation): the words before the first and after the last are neutral, and so are
// the padding bits of the last word. The neighbours stay in registers, so `dst` may be
// `src`, and a one-word row (a 64-pixel search window) costs a handful of operations.
template <bool kAnd>
void horizontal(const ClassMask& src, ClassMask& dst, int cls, int r) {
    const int n = src.words();
    const uint64_t last = src.lastWordMask();
    const uint64_t outside = kAnd ? ~uint64_t(0) : 0;
    const uint64_t lastNeutral = outside & ~last;
    for (int y = 0; y < src.height(); ++y) {
        const uint64_t* s = src.row(cls, y);
        uint64_t* d = dst.row(cls, y);
        const uint64_t lastWord = (s[n - 1] & last) | lastNeutral;
        uint64_t prev = outside, cur = n > 1 ? s[0] : lastWord;
        for (int i = 0; i + 1 < n; ++i) {
            const uint64_t next = i + 2 < n ? s[i + 1] : lastWord;
            d[i] = rowWord<kAnd>(prev, cur, next, r);
            prev = cur;
            cur = next;
        }
        d[n - 1] = rowWord<kAnd>(prev, cur, outside, r) & last;
    }
}

// One pass along the columns; rows outside the mask are neutral, so the window of rows
// is simply clipped. `dst` must not be `src`.
template <bool kAnd>
void vertical(const ClassMask& src, ClassMask& dst, int cls, int r) {
    const int n = src.words(), h = src.height();
    for (int y = 0; y < h; ++y) {
        uint64_t* __restrict d = dst.row(cls, y);
        const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
        if (r == 1 && y0 + 2 == y1) {  // the common case: three rows in one sweep
            const uint64_t* __restrict a = src.row(cls, y0);
            const uint64_t* __restrict b = src.row(cls, y0 + 1);
            const uint64_t* __restrict c = src.row(cls, y1);
            for (int i = 0; i < n; ++i) d[i] = kAnd ? (a[i] & b[i] & c[i]) : (a[i] | b[i] | c[i]);
            continue;
        }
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
