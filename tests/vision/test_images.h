#pragma once

// Test scenes and naive references shared by the vision tests (no OpenCV).

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/image.h"
#include "vision/class_mask.h"
#include "vision/colour_model.h"

namespace st::test {

inline Image randomImage(int w, int h, PixelFormat f, uint32_t seed) {
    Image img(w, h, f);
    std::mt19937 rng(seed);
    const int rows = h + (f == PixelFormat::kNv12 ? (h + 1) / 2 : 0);
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < img.stride(); ++x) img.mutableRow(y)[x] = uint8_t(rng());
    return img;
}

// An RGB scene: width x height colours, row-major.
struct Scene {
    int width = 0, height = 0;
    std::vector<Rgb> px;
    Rgb& at(int x, int y) { return px[size_t(y) * size_t(width) + size_t(x)]; }
    Rgb at(int x, int y) const { return px[size_t(y) * size_t(width) + size_t(x)]; }
};

inline uint8_t clampByte(double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

// BT.601 limited-range encode (the inverse of the decoder the classifier uses).
inline void rgbToYuv(Rgb c, double& y, double& u, double& v) {
    y = 16 + 0.256788 * c.r + 0.504129 * c.g + 0.097906 * c.b;
    u = 128 - 0.148223 * c.r - 0.290993 * c.g + 0.439216 * c.b;
    v = 128 + 0.439216 * c.r - 0.367788 * c.g - 0.071427 * c.b;
}

// The scene in a native format (chroma averaged over each 4:2:2 pair / 4:2:0 quad,
// Bayer sampled with the pattern).
inline Image encode(const Scene& s, PixelFormat f) {
    Image img(s.width, s.height, f);
    for (int y = 0; y < s.height; ++y) {
        uint8_t* p = img.mutableRow(y);
        for (int x = 0; x < s.width; ++x) {
            const Rgb c = s.at(x, y);
            double Y, U, V;
            rgbToYuv(c, Y, U, V);
            switch (f) {
                case PixelFormat::kGrey: p[x] = clampByte(Y); break;
                case PixelFormat::kRgb24: p[3 * x] = c.r, p[3 * x + 1] = c.g, p[3 * x + 2] = c.b; break;
                case PixelFormat::kBgr24: p[3 * x] = c.b, p[3 * x + 1] = c.g, p[3 * x + 2] = c.r; break;
                case PixelFormat::kYuyv:
                case PixelFormat::kUyvy:
                case PixelFormat::kNv12: {
                    const int x0 = x & ~1, x1 = std::min(x0 + 1, s.width - 1);
                    const int y0 = f == PixelFormat::kNv12 ? y & ~1 : y;
                    const int y1 = f == PixelFormat::kNv12 ? std::min(y0 + 1, s.height - 1) : y;
                    double su = 0, sv = 0;
                    for (int yy : {y0, y1})
                        for (int xx : {x0, x1}) {
                            double a, b, cc;
                            rgbToYuv(s.at(xx, yy), a, b, cc);
                            su += b, sv += cc;
                        }
                    const uint8_t u = clampByte(su / 4), v = clampByte(sv / 4);
                    if (f == PixelFormat::kYuyv) {
                        p[2 * x] = clampByte(Y);
                        p[4 * (x / 2) + 1] = u, p[4 * (x / 2) + 3] = v;
                    } else if (f == PixelFormat::kUyvy) {
                        p[2 * x + 1] = clampByte(Y);
                        p[4 * (x / 2)] = u, p[4 * (x / 2) + 2] = v;
                    } else {
                        p[x] = clampByte(Y);
                        uint8_t* uv = img.mutablePlane1() + size_t(y / 2) * img.stride1() + 2 * (x / 2);
                        uv[0] = u, uv[1] = v;
                    }
                    break;
                }
                default: {
                    // Bayer: which colour this site samples.
                    const int site = (y & 1) * 2 + (x & 1);
                    int ri = 0, bi = 3;
                    if (f == PixelFormat::kBayerBggr) ri = 3, bi = 0;
                    if (f == PixelFormat::kBayerGrbg) ri = 1, bi = 2;
                    if (f == PixelFormat::kBayerGbrg) ri = 2, bi = 1;
                    p[x] = site == ri ? c.r : site == bi ? c.b : c.g;
                }
            }
        }
    }
    return img;
}

// Area-sampled disc of radius r at (cx, cy) (pixel centres at integers): each pixel
// blends fg over bg by the fraction of its unit square inside the disc (16x16 samples).
inline void renderDisc(Scene& s, double cx, double cy, double r, Rgb fg) {
    const int x0 = std::max(0, int(std::floor(cx - r - 1))), x1 = std::min(s.width - 1, int(std::ceil(cx + r + 1)));
    const int y0 = std::max(0, int(std::floor(cy - r - 1))), y1 = std::min(s.height - 1, int(std::ceil(cy + r + 1)));
    constexpr int kSub = 16;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            int inside = 0;
            for (int j = 0; j < kSub; ++j)
                for (int i = 0; i < kSub; ++i) {
                    const double px = x - 0.5 + (i + 0.5) / kSub, py = y - 0.5 + (j + 0.5) / kSub;
                    inside += (px - cx) * (px - cx) + (py - cy) * (py - cy) <= r * r;
                }
            if (!inside) continue;
            const double a = double(inside) / (kSub * kSub);
            Rgb& b = s.at(x, y);
            b = Rgb{clampByte(b.r + a * (fg.r - b.r)), clampByte(b.g + a * (fg.g - b.g)),
                    clampByte(b.b + a * (fg.b - b.b))};
        }
}

// Naive byte morphology with OpenCV's default border (outside pixels neutral).
inline std::vector<uint8_t> naiveMorph(const std::vector<uint8_t>& m, int w, int h, int k,
                                       bool erode) {
    std::vector<uint8_t> out(m.size());
    const int r = k / 2;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t acc = erode ? 0xFF : 0;
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    const uint8_t v = m[size_t(yy) * w + xx];
                    acc = erode ? (acc & v) : (acc | v);
                }
            out[size_t(y) * w + x] = acc;
        }
    return out;
}

// Naive flood-fill labelling of the pixels where bit `cls` is set; components in raster
// order of their first pixel.
struct NaiveComponent {
    int64_t area = 0;
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
};

inline std::vector<NaiveComponent> naiveLabel(const std::vector<uint8_t>& m, int w, int h, int cls,
                                              bool eight) {
    std::vector<int> lab(m.size(), -1);
    std::vector<NaiveComponent> out;
    std::vector<int> stack;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (!(m[i] >> cls & 1) || lab[i] >= 0) continue;
            NaiveComponent c;
            const int id = int(out.size());
            stack.push_back(int(i));
            lab[i] = id;
            while (!stack.empty()) {
                const int p = stack.back();
                stack.pop_back();
                const int px = p % w, py = p / w;
                c.area++;
                c.x0 = std::min(c.x0, px), c.x1 = std::max(c.x1, px);
                c.y0 = std::min(c.y0, py), c.y1 = std::max(c.y1, py);
                c.sx += px, c.sy += py, c.sxx += double(px) * px, c.syy += double(py) * py;
                c.sxy += double(px) * py;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        if (!dx && !dy) continue;
                        if (!eight && dx && dy) continue;
                        const int xx = px + dx, yy = py + dy;
                        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                        const size_t j = size_t(yy) * w + xx;
                        if ((m[j] >> cls & 1) && lab[j] < 0) {
                            lab[j] = id;
                            stack.push_back(int(j));
                        }
                    }
            }
            out.push_back(c);
        }
    return out;
}

inline std::vector<uint8_t> randomMask(int w, int h, double density, int classes, uint32_t seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution bit(density);
    std::vector<uint8_t> m(size_t(w) * h);
    for (auto& v : m)
        for (int k = 0; k < classes; ++k) v |= uint8_t(bit(rng) << k);
    return m;
}

inline ClassMask toClassMask(const std::vector<uint8_t>& m, int w, int h, int classes) {
    ClassMask cm(w, h, classes);
    cm.fromBytes(PlaneView{const_cast<uint8_t*>(m.data()), w, h, w});
    return cm;
}

inline std::vector<uint8_t> toBytes(const ClassMask& cm) {
    std::vector<uint8_t> m(size_t(cm.width()) * cm.height());
    cm.toBytes(PlaneView{m.data(), cm.width(), cm.height(), cm.width()});
    return m;
}

}  // namespace st::test
