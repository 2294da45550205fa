#include "vision/subpixel.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "vision/pixel_colour.h"

namespace st {
namespace {

// 3-wide horizontal OR / AND of a row's word i (pixels outside the mask are clear).
uint64_t horizontalOr(const uint64_t* r, int i, int words) {
    const uint64_t w = r[i], prev = i > 0 ? r[i - 1] : 0, next = i + 1 < words ? r[i + 1] : 0;
    return w | (w << 1) | (prev >> 63) | (w >> 1) | (next << 63);
}
uint64_t horizontalAnd(const uint64_t* r, int i, int words) {
    const uint64_t w = r[i], prev = i > 0 ? r[i - 1] : 0, next = i + 1 < words ? r[i + 1] : 0;
    return w & ((w << 1) | (prev >> 63)) & ((w >> 1) | (next << 63));
}

struct ColourSum {
    int64_t c[3] = {0, 0, 0};
    int64_t n = 0;
    void add(Rgb p) { c[0] += p.r, c[1] += p.g, c[2] += p.b, ++n; }
};

constexpr int kSamples = 16;  // colour samples for each of C_in and C_out

template <PixelFormat F>
bool refine(const ImageView& image, const ClassMask& mask, int cls, int dx, int dy, Blob& blob) {
    auto colour = [&](int x, int y) { return pixelColourOf<F>(image, x, y); };
    const Rect bounds{0, 0, mask.width(), mask.height()};
    const Rect box{blob.bbox.x - dx, blob.bbox.y - dy, blob.bbox.width, blob.bbox.height};
    const Rect ring = intersect(inflate(box, 1), bounds);
    auto set = [&](int x, int y) { return bounds.contains(x, y) && mask.test(cls, x, y); };
    auto nearSet = [&](int x, int y) {  // any pixel of the 3x3 set
        for (int j = -1; j <= 1; ++j)
            for (int i = -1; i <= 1; ++i)
                if (set(x + i, y + j)) return true;
        return false;
    };
    // Another blob of the class within a pixel would mix its edge in.
    for (int x = ring.x; x < ring.right(); ++x)
        if ((ring.y < box.y && set(x, ring.y)) || (ring.bottom() > box.bottom() && set(x, ring.bottom() - 1)))
            return false;
    for (int y = ring.y; y < ring.bottom(); ++y)
        if ((ring.x < box.x && set(ring.x, y)) || (ring.right() > box.right() && set(ring.right() - 1, y)))
            return false;

    // C_in: a grid of interior pixels (all 9 set); C_out: the rectangle two pixels
    // outside the box, where nothing of the blob is within a pixel.
    ColourSum in, out;
    const int step = std::max(1, int(std::sqrt(double(blob.area) / kSamples)));
    for (int y = box.y + 1; y < box.bottom() - 1; y += step)
        for (int x = box.x + 1; x < box.right() - 1; x += step) {
            bool interior = true;
            for (int j = -1; j <= 1 && interior; ++j)
                for (int i = -1; i <= 1 && interior; ++i) interior = set(x + i, y + j);
            if (interior && hasColour(image, x, y)) in.add(colour(x, y));
        }
    const Rect far = inflate(box, 2);
    const int perimeter = 2 * (far.width + far.height);
    const int stride = std::max(1, perimeter / kSamples);
    for (int k = 0; k < perimeter; k += stride) {
        int x, y;
        if (k < far.width) x = far.x + k, y = far.y;
        else if (k < 2 * far.width) x = far.x + k - far.width, y = far.bottom() - 1;
        else if (k < 2 * far.width + far.height) x = far.x, y = far.y + k - 2 * far.width;
        else x = far.right() - 1, y = far.y + k - 2 * far.width - far.height;
        if (bounds.contains(x, y) && !nearSet(x, y) && hasColour(image, x, y))
            out.add(colour(x, y));
    }
    if (in.n == 0 || out.n == 0) return false;
    int cout[3], axis[3];
    int64_t den = 0;
    for (int i = 0; i < 3; ++i) {
        cout[i] = int(out.c[i] / out.n);
        axis[i] = int(in.c[i] / in.n) - cout[i];
        den += int64_t(axis[i]) * axis[i];
    }
    if (den < 64) return false;  // under 8 levels of contrast the coverage is noise
    // Bayer: a cell's colour mixes four sites (R at one corner, B at the opposite one),
    // so coverage from it is biased towards the corner of the dominant channel (~0.4 px
    // on a red disc). Each pixel's own sample instead gives its own coverage along that
    // channel, alpha = (v - C_out) / (C_in - C_out), in units of den: den / axis is a
    // per-channel constant. Channels under 16 levels of contrast fall back to the cell.
    [[maybe_unused]] int64_t siteScale[3] = {0, 0, 0};  // den / axis[ch], 0: use the cell
    if constexpr (isBayer(F))
        for (int i = 0; i < 3; ++i)
            if (std::abs(axis[i]) >= 16) siteScale[i] = den / axis[i];

    // Start from every set pixel at full weight (the blob's own moments), then correct
    // the edge band: set pixels there weigh alpha instead of 1, clear ones alpha.
    const int64_t area = blob.area;
    const double sx0 = (blob.cx - dx) * double(area), sy0 = (blob.cy - dy) * double(area);
    int64_t dw = 0, dwx = 0, dwy = 0;  // corrections, in units of 1/den
    const int words = mask.words();
    const int w0 = ring.x >> 6, w1 = (ring.right() - 1) >> 6;
    for (int y = ring.y; y < ring.bottom(); ++y) {
        const uint64_t* rows[3];
        for (int j = 0; j < 3; ++j) rows[j] = bounds.contains(0, y + j - 1) ? mask.row(cls, y + j - 1) : nullptr;
        for (int i = w0; i <= w1; ++i) {
            uint64_t dil = 0, ero = ~uint64_t(0);
            for (const uint64_t* r : rows) {
                dil |= r ? horizontalOr(r, i, words) : 0;
                ero &= r ? horizontalAnd(r, i, words) : 0;
            }
            uint64_t band = dil & ~ero;
            // Only the ring's columns (and never the padding past the width).
            const int lo = std::max(ring.x - 64 * i, 0), hi = std::min(ring.right() - 64 * i, 64);
            band &= (hi == 64 ? ~uint64_t(0) : (uint64_t(1) << hi) - 1) & ~((uint64_t(1) << lo) - 1);
            const uint64_t self = rows[1][i];
            while (band) {
                const int b = std::countr_zero(band);
                band &= band - 1;
                const int x = 64 * i + b;
                if (!hasColour(image, x, y)) continue;
                int64_t dot;
                int ch = -1;
                if constexpr (isBayer(F)) {
                    const int site = (y & 1) * 2 + (x & 1);
                    ch = site == bayerRedSite(F) ? 0 : site == bayerBlueSite(F) ? 2 : 1;
                    if (!siteScale[ch]) ch = -1;
                }
                if (ch >= 0) {
                    dot = int64_t(image.row(y)[x] - cout[ch]) * siteScale[ch];
                } else {
                    const Rgb c = colour(x, y);
                    dot = int64_t(c.r - cout[0]) * axis[0] + int64_t(c.g - cout[1]) * axis[1] +
                          int64_t(c.b - cout[2]) * axis[2];
                }
                const int64_t alpha = std::clamp<int64_t>(dot, 0, den);
                const int64_t delta = alpha - ((self >> b & 1) ? den : 0);
                dw += delta, dwx += delta * x, dwy += delta * y;
            }
        }
    }
    const double d = double(den);
    const double sw = double(area) * d + double(dw);
    if (sw <= 0) return false;
    blob.cx = (sx0 * d + double(dwx)) / sw + dx;
    blob.cy = (sy0 * d + double(dwy)) / sw + dy;
    return true;
}

}  // namespace

bool refineCentroid(const ImageView& image, const ClassMask& mask, int cls, int dx, int dy,
                    Blob& blob) {
    return withFormat(image.format,
                      [&](auto f) { return refine<decltype(f)::value>(image, mask, cls, dx, dy, blob); });
}

}  // namespace st
