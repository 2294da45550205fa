// The scalar reference of the classification kernels: plain integer C++, the definition
// every SIMD target is tested against bit for bit.
#include <algorithm>
#include <cstring>

#include "vision/classify_kernels.h"
#include "vision/hsv.h"
#include "vision/pixel_colour.h"

namespace st::kernels {
namespace {

bool matches(const CompiledClass& c, Rgb px) {
    const int r = px.r, g = px.g, b = px.b;
    const int v = std::max({r, g, b});
    switch (c.kind) {
        case CompiledClass::Kind::kHueWindow: {
            const int diff = v - std::min({r, g, b});
            const int dr = r - b, dg = g - b;
            const bool f1 = c.a1 * dr + c.b1 * dg >= 0;
            const bool f2 = c.a2 * dr + c.b2 * dg >= 0;
            const bool hue = c.anyOf ? (f1 || f2) : (f1 && f2);
            const bool sat = 255 * diff >= std::max(int(c.satMin) * v, 1);
            return hue && sat && v >= c.valMin && v <= c.valMax;
        }
        case CompiledClass::Kind::kHueSatRadius: {
            const Hsv hsv = toHsv(px);
            const int dh = hueDifference(hsv.h, c.hue), ds = hsv.s - c.sat;
            const int d2 = std::min(dh * dh + ds * ds, 65535);
            return d2 <= c.radius2 && v >= c.valMin && v <= c.valMax;
        }
        case CompiledClass::Kind::kRgbBox:
            return r >= c.lo[0] && r <= c.hi[0] && g >= c.lo[1] && g <= c.hi[1] &&
                   b >= c.lo[2] && b <= c.hi[2];
        case CompiledClass::Kind::kRgbDistance: {
            const int d0 = r - c.centre[0], d1 = g - c.centre[1], d2 = b - c.centre[2];
            return std::min(d0 * d0 + d1 * d1 + d2 * d2, 65535) <= c.radius2;
        }
    }
    return false;
}

}  // namespace

uint8_t classBits(const CompiledClass* classes, int count, Rgb c) {
    uint8_t bits = 0;
    for (int k = 0; k < count; ++k) bits |= uint8_t(matches(classes[k], c) << k);
    return bits;
}

void classifyRowScalar(const CompiledClass* classes, int count, const RowInput& in,
                       RowOutput out) {
    const int words = (in.width + 63) / 64;
    for (int k = 0; k < count; ++k) std::memset(out[k], 0, size_t(words) * 8);
    auto put = [&](int x, uint8_t bits) {
        for (int k = 0; k < count; ++k) out[k][x >> 6] |= uint64_t(bits >> k & 1) << (x & 63);
    };
    const uint8_t* p = in.row;
    switch (in.format) {
        case PixelFormat::kGrey:
            for (int x = 0; x < in.width; ++x) put(x, classBits(classes, count, {p[x], p[x], p[x]}));
            break;
        case PixelFormat::kRgb24:
        case PixelFormat::kBgr24: {
            const int ri = in.format == PixelFormat::kRgb24 ? 0 : 2;
            for (int x = 0; x < in.width; ++x) {
                const uint8_t* q = p + 3 * x;
                put(x, classBits(classes, count, {q[ri], q[1], q[2 - ri]}));
            }
            break;
        }
        case PixelFormat::kYuyv:
        case PixelFormat::kUyvy: {
            const int yi = in.format == PixelFormat::kYuyv ? 0 : 1;
            const int ui = in.format == PixelFormat::kYuyv ? 1 : 0;
            for (int x = 0; x < in.width; ++x) {
                const uint8_t* pair = p + 4 * (x / 2);
                put(x, classBits(classes, count,
                                 yuvToRgb(p[2 * x + yi], pair[ui], pair[ui + 2])));
            }
            break;
        }
        case PixelFormat::kNv12:
            for (int x = 0; x < in.width; ++x) {
                const uint8_t* uv = in.row1 + 2 * (x / 2);
                put(x, classBits(classes, count, yuvToRgb(p[x], uv[0], uv[1])));
            }
            break;
        default: {  // Bayer: one decision per complete 2x2 cell
            const int ri = bayerRedSite(in.format), bi = bayerBlueSite(in.format);
            for (int x = 0; x + 1 < in.width; x += 2) {
                const uint8_t cell[4] = {p[x], p[x + 1], in.row1[x], in.row1[x + 1]};
                const int g = (cell[0] + cell[1] + cell[2] + cell[3] - cell[ri] - cell[bi] + 1) >> 1;
                const uint8_t bits = classBits(classes, count, {cell[ri], uint8_t(g), cell[bi]});
                put(x, bits);
                put(x + 1, bits);
            }
            break;
        }
    }
}

}  // namespace st::kernels
