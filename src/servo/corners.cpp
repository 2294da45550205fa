#include "servo/corners.h"

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace st::servo {

namespace {

// OpenCV's BORDER_REFLECT_101: ... 2 1 | 0 1 2 ... n-1 | n-2 ...
inline int reflect101(int i, int n) {
    if (n == 1) return 0;
    while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
    return i;
}

// Where the luminance byte of pixel x lies in a row: step and offset per format.
bool lumaLayout(PixelFormat f, int& step, int& offset) {
    switch (f) {
        case PixelFormat::kGrey:
        case PixelFormat::kNv12: step = 1; offset = 0; return true;
        case PixelFormat::kYuyv: step = 2; offset = 0; return true;
        case PixelFormat::kUyvy: step = 2; offset = 1; return true;
        default: return false;
    }
}

}  // namespace

CornerDetector::CornerDetector(int maxRoiWidth, int maxRoiHeight, int blockSize)
    : maxW_(maxRoiWidth + 2), maxH_(maxRoiHeight + 2), blockSize_(blockSize) {
    // +2: goodFeatures() evaluates one pixel around the ROI for its 3x3 maximum test.
    if (blockSize < 3 || blockSize > 7 || blockSize % 2 == 0) blockSize_ = 3;
    const int b = blockSize_ / 2;
    const size_t out = size_t(maxW_) * maxH_;
    const size_t grad = size_t(maxW_ + 2 * b) * (maxH_ + 2 * b);
    sxx_.resize(out);
    sxy_.resize(out);
    syy_.resize(out);
    response_.resize(out);
    candidates_.resize(out);
    pxx_.resize(grad);
    pxy_.resize(grad);
    pyy_.resize(grad);
    colXX_.resize(maxW_ + 2 * b);
    colXY_.resize(maxW_ + 2 * b);
    colYY_.resize(maxW_ + 2 * b);
    colIndex_.resize(3 * size_t(maxW_ + 2 * b));
}

// Window sums of the gradient products at every pixel of `area` (inside the image).
int CornerDetector::computeSums(const ImageView& img, const Rect& area) {
    int step, offset;
    if (!lumaLayout(img.format, step, offset)) return -EINVAL;
    if (area.width > maxW_ || area.height > maxH_) return -EINVAL;
    const int b = blockSize_ / 2;
    const int gw = area.width + 2 * b, gh = area.height + 2 * b;
    // Gradients outside the image are those of the reflected position (the box filter's
    // border), and the Sobel kernel itself reads reflected pixels at the image edge.
    for (int i = 0; i < gw; ++i) {
        const int rx = reflect101(area.x - b + i, img.width);
        colIndex_[3 * i + 0] = reflect101(rx - 1, img.width) * step + offset;
        colIndex_[3 * i + 1] = rx * step + offset;
        colIndex_[3 * i + 2] = reflect101(rx + 1, img.width) * step + offset;
    }
    for (int j = 0; j < gh; ++j) {
        const int ry = reflect101(area.y - b + j, img.height);
        const uint8_t* r0 = img.row(reflect101(ry - 1, img.height));
        const uint8_t* r1 = img.row(ry);
        const uint8_t* r2 = img.row(reflect101(ry + 1, img.height));
        int32_t* xx = &pxx_[size_t(j) * gw];
        int32_t* xy = &pxy_[size_t(j) * gw];
        int32_t* yy = &pyy_[size_t(j) * gw];
        const int32_t* ci = colIndex_.data();
        for (int i = 0; i < gw; ++i, ci += 3) {
            const int c0 = ci[0], c1 = ci[1], c2 = ci[2];
            const int32_t ix = (r0[c2] - r0[c0]) + 2 * (r1[c2] - r1[c0]) + (r2[c2] - r2[c0]);
            const int32_t iy = (r2[c0] + 2 * r2[c1] + r2[c2]) - (r0[c0] + 2 * r0[c1] + r0[c2]);
            xx[i] = ix * ix;
            xy[i] = ix * iy;
            yy[i] = iy * iy;
        }
    }
    // Box sums: |Ix| <= 1020, so a 7x7 window of products stays below 2^26.
    const int bs = blockSize_;
    for (int oy = 0; oy < area.height; ++oy) {
        for (int i = 0; i < gw; ++i) {
            int32_t a = 0, c = 0, d = 0;
            for (int k = 0; k < bs; ++k) {
                const size_t at = size_t(oy + k) * gw + i;
                a += pxx_[at];
                c += pxy_[at];
                d += pyy_[at];
            }
            colXX_[i] = a;
            colXY_[i] = c;
            colYY_[i] = d;
        }
        int32_t* sxx = &sxx_[size_t(oy) * area.width];
        int32_t* sxy = &sxy_[size_t(oy) * area.width];
        int32_t* syy = &syy_[size_t(oy) * area.width];
        int32_t a = 0, c = 0, d = 0;
        for (int k = 0; k < bs - 1; ++k) {
            a += colXX_[k];
            c += colXY_[k];
            d += colYY_[k];
        }
        for (int ox = 0; ox < area.width; ++ox) {
            a += colXX_[ox + bs - 1];
            c += colXY_[ox + bs - 1];
            d += colYY_[ox + bs - 1];
            sxx[ox] = a;
            sxy[ox] = c;
            syy[ox] = d;
            a -= colXX_[ox];
            c -= colXY_[ox];
            d -= colYY_[ox];
        }
    }
    area_ = area;
    return 0;
}

int CornerDetector::response(const ImageView& img, const Rect& roiIn, CornerMeasure measure,
                             double k, float* out, int outStride) {
    const Rect roi = intersect(roiIn, img.bounds());
    if (roi.empty()) return 0;
    if (roi.width > maxW_ - 2 || roi.height > maxH_ - 2) return -EINVAL;
    if (int rc = computeSums(img, roi); rc < 0) return rc;
    // OpenCV scales the Sobel output by 1 / (4 * blockSize * 255) before squaring.
    const double scale = 1.0 / (4.0 * blockSize_ * 255.0);
    const double s2 = scale * scale, s4 = s2 * s2;
    for (int y = 0; y < roi.height; ++y) {
        const size_t row = size_t(y) * roi.width;
        float* o = out + size_t(y) * outStride;
        for (int x = 0; x < roi.width; ++x) {
            const int64_t a = sxx_[row + x], b = sxy_[row + x], c = syy_[row + x];
            if (measure == CornerMeasure::kHarris) {
                const int64_t det = a * c - b * b, tr = a + c;
                o[x] = float(s4 * (double(det) - k * double(tr) * double(tr)));
            } else {
                const double half = 0.5 * double(a - c);
                o[x] = float(s2 * (0.5 * double(a + c) - std::sqrt(half * half + double(b * b))));
            }
        }
    }
    return 0;
}

int CornerDetector::goodFeatures(const ImageView& img, const PlaneView& mask, const Rect& roiIn,
                                 const GoodFeaturesParams& p, Corner* corners, int maxOut) {
    const Rect roi = intersect(roiIn, img.bounds());
    if (roi.empty()) return 0;
    if (!mask.empty() && (mask.width != img.width || mask.height != img.height)) return -EINVAL;
    const Rect area = intersect(inflate(roi, 1), img.bounds());
    if (area.width > maxW_ || area.height > maxH_) return -EINVAL;
    // response() refuses areas beyond the configured ROI; here the +1 border is allowed.
    if (int rc = computeSums(img, area); rc < 0) return rc;
    const double scale = 1.0 / (4.0 * blockSize_ * 255.0);
    const double s2 = scale * scale, s4 = s2 * s2;
    const int w = area.width;
    for (size_t i = 0, n = size_t(area.width) * area.height; i < n; ++i) {
        const int64_t a = sxx_[i], b = sxy_[i], c = syy_[i];
        if (p.measure == CornerMeasure::kHarris) {
            const int64_t tr = a + c;
            response_[i] = float(s4 * (double(a * c - b * b) - p.harrisK * double(tr) * double(tr)));
        } else {
            const double half = 0.5 * double(a - c);
            response_[i] = float(s2 * (0.5 * double(a + c) - std::sqrt(half * half + double(b * b))));
        }
    }
    auto inMask = [&](int x, int y) { return mask.empty() || mask.row(y)[x] != 0; };
    auto at = [&](int x, int y) -> float& { return response_[size_t(y - area.y) * w + (x - area.x)]; };

    float maxVal = -INFINITY;
    for (int y = roi.y; y < roi.bottom(); ++y)
        for (int x = roi.x; x < roi.right(); ++x)
            if (inMask(x, y)) maxVal = std::max(maxVal, at(x, y));
    if (!(maxVal > 0)) return 0;
    const float thresh = float(double(maxVal) * p.qualityLevel);
    for (size_t i = 0, n = size_t(area.width) * area.height; i < n; ++i)
        if (!(response_[i] > thresh)) response_[i] = 0;

    // Local maxima of the thresholded response in a 3x3 neighbourhood, away from the
    // image's outermost pixels (as OpenCV).
    int count = 0;
    const int x0 = std::max(roi.x, 1), x1 = std::min(roi.right(), img.width - 1);
    const int y0 = std::max(roi.y, 1), y1 = std::min(roi.bottom(), img.height - 1);
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const float v = at(x, y);
            if (v == 0 || !inMask(x, y)) continue;
            bool isMax = true;
            for (int dy = -1; dy <= 1 && isMax; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (at(x + dx, y + dy) > v) {
                        isMax = false;
                        break;
                    }
            if (isMax) candidates_[count++] = {v, y * img.width + x};
        }
    }
    // Strongest first; equal responses: the later pixel first (OpenCV's pointer order).
    std::sort(candidates_.begin(), candidates_.begin() + count, [](const Candidate& a, const Candidate& b) {
        return a.value > b.value || (a.value == b.value && a.index > b.index);
    });
    const int limit = p.maxCorners > 0 ? std::min(p.maxCorners, maxOut) : maxOut;
    const double minD2 = p.minDistance * p.minDistance;
    int accepted = 0;
    for (int i = 0; i < count && accepted < limit; ++i) {
        const int x = candidates_[i].index % img.width, y = candidates_[i].index / img.width;
        bool good = true;
        if (p.minDistance >= 1) {
            for (int j = 0; j < accepted; ++j) {
                const double dx = x - corners[j].x, dy = y - corners[j].y;
                if (dx * dx + dy * dy < minD2) {
                    good = false;
                    break;
                }
            }
        }
        if (good) corners[accepted++] = {float(x), float(y), candidates_[i].value};
    }
    return accepted;
}

}  // namespace st::servo
