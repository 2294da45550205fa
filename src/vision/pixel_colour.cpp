#include "vision/pixel_colour.h"

#include <cassert>

namespace st {
namespace {

// Byte offsets of R and B inside a Bayer 2x2 cell: row (0/1) * 2 + column (0/1).
struct BayerLayout {
    int r, b;
};

constexpr BayerLayout bayerLayout(PixelFormat f) {
    switch (f) {
        case PixelFormat::kBayerRggb: return {0, 3};
        case PixelFormat::kBayerBggr: return {3, 0};
        case PixelFormat::kBayerGrbg: return {1, 2};
        default: return {2, 1};  // GBRG
    }
}

}  // namespace

Rgb pixelColour(const ImageView& image, int x, int y) {
    assert(x >= 0 && y >= 0 && x < image.width && y < image.height);
    const uint8_t* p = image.row(y);
    switch (image.format) {
        case PixelFormat::kGrey: return Rgb{p[x], p[x], p[x]};
        case PixelFormat::kRgb24: return Rgb{p[3 * x], p[3 * x + 1], p[3 * x + 2]};
        case PixelFormat::kBgr24: return Rgb{p[3 * x + 2], p[3 * x + 1], p[3 * x]};
        case PixelFormat::kYuyv: {
            const uint8_t* pair = p + 4 * (x / 2);
            return yuvToRgb(p[2 * x], pair[1], pair[3]);
        }
        case PixelFormat::kUyvy: {
            const uint8_t* pair = p + 4 * (x / 2);
            return yuvToRgb(p[2 * x + 1], pair[0], pair[2]);
        }
        case PixelFormat::kNv12: {
            const uint8_t* uv = image.row1(y / 2) + 2 * (x / 2);
            return yuvToRgb(p[x], uv[0], uv[1]);
        }
        default: {
            assert(hasColour(image, x, y));
            const uint8_t* r0 = image.row(y & ~1) + (x & ~1);
            const uint8_t* r1 = r0 + image.stride;
            const uint8_t cell[4] = {r0[0], r0[1], r1[0], r1[1]};
            const BayerLayout l = bayerLayout(image.format);
            // The two greens are the cell's other two samples.
            const int g = (cell[0] + cell[1] + cell[2] + cell[3] - cell[l.r] - cell[l.b] + 1) >> 1;
            return Rgb{cell[l.r], uint8_t(g), cell[l.b]};
        }
    }
}

}  // namespace st
