#include "servo/homography.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace st::servo {

namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Vec8 = Eigen::Matrix<double, 8, 1>;

// Similarity taking the points to centroid 0, mean distance sqrt(2) (Hartley).
Mat3 normalisingTransform(const Point2* p, int n) {
    double cx = 0, cy = 0;
    for (int i = 0; i < n; ++i) {
        cx += p[i].x;
        cy += p[i].y;
    }
    cx /= n;
    cy /= n;
    double d = 0;
    for (int i = 0; i < n; ++i) d += std::hypot(p[i].x - cx, p[i].y - cy);
    d /= n;
    const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
    Mat3 t;
    t << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
    return t;
}

Point2 transform(const Mat3& t, const Point2& p) {
    return {t(0, 0) * p.x + t(0, 2), t(1, 1) * p.y + t(1, 2)};
}

// DLT on already-normalised points: the eigenvector of A^T A with the smallest
// eigenvalue (the 9x9 normal matrix keeps the solve fixed-size, allocation-free).
bool dlt(const Point2* s, const Point2* d, int n, Mat3& h) {
    Mat9 ata = Mat9::Zero();
    for (int i = 0; i < n; ++i) {
        const double x = s[i].x, y = s[i].y, u = d[i].x, v = d[i].y;
        const double r1[9] = {0, 0, 0, -x, -y, -1, v * x, v * y, v};
        const double r2[9] = {x, y, 1, 0, 0, 0, -u * x, -u * y, -u};
        for (int a = 0; a < 9; ++a)
            for (int b = a; b < 9; ++b) ata(a, b) += r1[a] * r1[b] + r2[a] * r2[b];
    }
    ata = ata.selfadjointView<Eigen::Upper>();
    const Eigen::SelfAdjointEigenSolver<Mat9> es(ata);
    if (es.info() != Eigen::Success) return false;
    const auto v = es.eigenvectors().col(0);
    h << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
    return std::isfinite(h.norm()) && h.norm() > 0;
}

// Levenberg-Marquardt on the transfer error, 8 parameters with h22 = 1.
void refine(const Point2* s, const Point2* d, int n, Mat3& h, int iterations) {
    if (std::abs(h(2, 2)) < 1e-12) return;
    h /= h(2, 2);
    auto cost = [&](const Mat3& m) {
        double c = 0;
        for (int i = 0; i < n; ++i) {
            const double w = m(2, 0) * s[i].x + m(2, 1) * s[i].y + 1;
            const double u = (m(0, 0) * s[i].x + m(0, 1) * s[i].y + m(0, 2)) / w;
            const double v = (m(1, 0) * s[i].x + m(1, 1) * s[i].y + m(1, 2)) / w;
            c += (d[i].x - u) * (d[i].x - u) + (d[i].y - v) * (d[i].y - v);
        }
        return c;
    };
    double lambda = 1e-3, current = cost(h);
    for (int it = 0; it < iterations; ++it) {
        Mat8 jtj = Mat8::Zero();
        Vec8 jtr = Vec8::Zero();
        for (int i = 0; i < n; ++i) {
            const double x = s[i].x, y = s[i].y;
            const double w = h(2, 0) * x + h(2, 1) * y + 1;
            const double u = (h(0, 0) * x + h(0, 1) * y + h(0, 2)) / w;
            const double v = (h(1, 0) * x + h(1, 1) * y + h(1, 2)) / w;
            Vec8 ju, jv;
            ju << x / w, y / w, 1 / w, 0, 0, 0, -u * x / w, -u * y / w;
            jv << 0, 0, 0, x / w, y / w, 1 / w, -v * x / w, -v * y / w;
            jtj += ju * ju.transpose() + jv * jv.transpose();
            jtr += ju * (d[i].x - u) + jv * (d[i].y - v);
        }
        bool improved = false;
        for (int tries = 0; tries < 8 && !improved; ++tries) {
            Mat8 a = jtj;
            a.diagonal() *= 1 + lambda;
            const Vec8 delta = a.ldlt().solve(jtr);
            Mat3 cand = h;
            for (int k = 0; k < 8; ++k) cand(k / 3, k % 3) += delta(k);
            const double c = cost(cand);
            if (c < current) {
                h = cand;
                const double gain = current - c;
                current = c;
                lambda = std::max(lambda * 0.1, 1e-12);
                improved = true;
                if (gain < 1e-15 * (1 + current)) return;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) return;
    }
}

// Fit in normalised coordinates and map back: H = Td^-1 Hn Ts.
bool fitNormalised(const Point2* src, const Point2* dst, int n, Point2* ns, Point2* nd, bool lm,
                   Mat3& h) {
    const Mat3 ts = normalisingTransform(src, n), td = normalisingTransform(dst, n);
    for (int i = 0; i < n; ++i) {
        ns[i] = transform(ts, src[i]);
        nd[i] = transform(td, dst[i]);
    }
    Mat3 hn;
    if (!dlt(ns, nd, n, hn)) return false;
    // Isotropic scaling keeps the least-squares problem the same up to a constant.
    if (lm) refine(ns, nd, n, hn, 20);
    h = td.inverse() * hn * ts;
    if (!h.allFinite() || std::abs(h(2, 2)) < 1e-15) return false;
    h /= h(2, 2);
    return true;
}

double transferError2(const Mat3& h, const Point2& s, const Point2& d) {
    Point2 p;
    if (!applyHomography(h, s, p)) return INFINITY;
    return (p.x - d.x) * (p.x - d.x) + (p.y - d.y) * (p.y - d.y);
}

// Three of the four sample points on (nearly) one line make a degenerate homography.
bool collinearTriple(const Point2* p, const int* idx) {
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
            for (int c = b + 1; c < 4; ++c) {
                const Point2 &p0 = p[idx[a]], &p1 = p[idx[b]], &p2 = p[idx[c]];
                const double cross = (p1.x - p0.x) * (p2.y - p0.y) - (p1.y - p0.y) * (p2.x - p0.x);
                const double scale = std::hypot(p1.x - p0.x, p1.y - p0.y) * std::hypot(p2.x - p0.x, p2.y - p0.y);
                if (std::abs(cross) <= 1e-6 * scale || scale == 0) return true;
            }
    return false;
}

// A homography of a plane seen from one side keeps every triple's orientation, or
// flips all of them (a mirrored view); a sample mixing both has an outlier (OpenCV
// applies the same check).
bool orientationConsistent(const Point2* s, const Point2* d, const int* idx) {
    int flipped = 0;
    for (int a = 0; a < 4; ++a) {
        const int i0 = idx[a], i1 = idx[(a + 1) % 4], i2 = idx[(a + 2) % 4];
        auto orient = [&](const Point2* p) {
            return (p[i1].x - p[i0].x) * (p[i2].y - p[i0].y) - (p[i1].y - p[i0].y) * (p[i2].x - p[i0].x);
        };
        flipped += orient(s) * orient(d) < 0;
    }
    return flipped == 0 || flipped == 4;
}

}  // namespace

bool applyHomography(const Mat3& h, const Point2& s, Point2& d) {
    const double w = h(2, 0) * s.x + h(2, 1) * s.y + h(2, 2);
    if (std::abs(w) < 1e-15) return false;
    d.x = (h(0, 0) * s.x + h(0, 1) * s.y + h(0, 2)) / w;
    d.y = (h(1, 0) * s.x + h(1, 1) * s.y + h(1, 2)) / w;
    return true;
}

HomographyEstimator::HomographyEstimator(int maxPoints)
    : src_(std::max(maxPoints, 4)), dst_(std::max(maxPoints, 4)), mask_(std::max(maxPoints, 4)),
      bestMask_(std::max(maxPoints, 4)) {}

HomographyResult HomographyEstimator::fit(const Point2* src, const Point2* dst, int n) {
    HomographyResult r;
    if (n < 4 || n > int(src_.size())) return r;
    if (!fitNormalised(src, dst, n, src_.data(), dst_.data(), true, r.H)) return r;
    double e2 = 0;
    for (int i = 0; i < n; ++i) e2 += transferError2(r.H, src[i], dst[i]);
    r.inliers = n;
    r.rmsError = std::sqrt(e2 / n);
    r.ok = std::isfinite(r.rmsError);
    return r;
}

HomographyResult HomographyEstimator::fitRansac(const Point2* src, const Point2* dst, int n,
                                                const RansacParams& p, uint8_t* inlierMask) {
    HomographyResult best;
    if (n < 4 || n > int(src_.size())) return best;
    uint32_t state = p.seed ? p.seed : 1;
    auto next = [&] {  // xorshift32
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    };
    const double t2 = p.threshold * p.threshold;
    int iterations = p.maxIterations;
    int bestCount = 0;
    double bestErr = INFINITY;
    Point2 s4[4], d4[4], ns[4], nd[4];
    for (int it = 0; it < iterations; ++it) {
        int idx[4];
        for (int k = 0; k < 4; ++k) {
            bool fresh;
            do {
                idx[k] = int(next() % uint32_t(n));
                fresh = true;
                for (int j = 0; j < k; ++j) fresh &= idx[j] != idx[k];
            } while (!fresh);
        }
        if (collinearTriple(src, idx) || collinearTriple(dst, idx) || !orientationConsistent(src, dst, idx))
            continue;
        for (int k = 0; k < 4; ++k) {
            s4[k] = src[idx[k]];
            d4[k] = dst[idx[k]];
        }
        Mat3 h;
        if (!fitNormalised(s4, d4, 4, ns, nd, false, h)) continue;
        int count = 0;
        double err = 0;
        for (int i = 0; i < n; ++i) {
            const double e = transferError2(h, src[i], dst[i]);
            mask_[i] = e <= t2;
            if (mask_[i]) {
                ++count;
                err += e;
            }
        }
        if (count > bestCount || (count == bestCount && err < bestErr)) {
            bestCount = count;
            bestErr = err;
            std::copy(mask_.begin(), mask_.begin() + n, bestMask_.begin());
            // Iterations needed to draw one all-inlier sample with the confidence asked.
            const double w = double(count) / n;
            const double denom = std::log(1 - std::pow(w, 4));
            if (denom < 0) {
                const double need = std::log(1 - p.confidence) / denom;
                iterations = std::min(iterations, int(std::ceil(need)));
            }
        }
    }
    if (bestCount < 4) return best;
    // Refit on the inliers with the transfer-error refinement, re-select the inliers
    // with the refined model and repeat while that finds more (the minimal sample's
    // model is noisy; OpenCV stops after the first refit and keeps the sample's mask).
    Mat3 h;
    bool have = false;
    for (int round = 0; round < 4; ++round) {
        int m = 0;
        for (int i = 0; i < n; ++i)
            if (bestMask_[i]) {
                src_[m] = src[i];
                dst_[m] = dst[i];
                ++m;
            }
        Mat3 cand;
        // In place: the normalising transforms are computed before the points are moved.
        if (m < 4 || !fitNormalised(src_.data(), dst_.data(), m, src_.data(), dst_.data(), true, cand))
            break;
        h = cand;
        have = true;
        int count = 0;
        for (int i = 0; i < n; ++i) {
            mask_[i] = transferError2(h, src[i], dst[i]) <= t2;
            count += mask_[i];
        }
        if (count <= bestCount) break;
        bestCount = count;
        std::copy(mask_.begin(), mask_.begin() + n, bestMask_.begin());
    }
    if (!have) return best;
    best.H = h;
    double e2 = 0;
    int count = 0;
    for (int i = 0; i < n; ++i) {
        if (!bestMask_[i]) continue;
        e2 += transferError2(h, src[i], dst[i]);
        ++count;
    }
    best.inliers = count;
    best.rmsError = std::sqrt(e2 / std::max(count, 1));
    best.ok = true;
    if (inlierMask) std::copy(bestMask_.begin(), bestMask_.begin() + n, inlierMask);
    return best;
}

}  // namespace st::servo
