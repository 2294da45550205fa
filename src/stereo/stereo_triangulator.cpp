#include "stereo/stereo_triangulator.h"

#include <cmath>
#include <stdexcept>

#include "stereo/triangulation.h"

namespace st {

const char* name(MatchStatus s) {
    switch (s) {
        case MatchStatus::kOk: return "ok";
        case MatchStatus::kNoPartner: return "no-partner";
        case MatchStatus::kEpipolarGate: return "epipolar-gate";
        case MatchStatus::kDisparityRange: return "disparity-range";
        case MatchStatus::kOutsideLensModel: return "outside-lens-model";
        case MatchStatus::kDuplicateId: return "duplicate-id";
    }
    return "?";
}

namespace {

Rectification checkedRectification(const StereoCalibration& c) {
    validateStereoCalibration(c, c.source.empty() ? "calibration" : c.source);
    return c.rectificationOrComputed();
}

void checkOptions(const StereoOptions& o) {
    if (!(o.maxRowErrorPx > 0)) throw std::invalid_argument("StereoOptions: maxRowErrorPx must be > 0");
    if (!(o.minDepthM > 0) || !(o.maxDepthM > o.minDepthM))
        throw std::invalid_argument("StereoOptions: need 0 < minDepthM < maxDepthM");
    if (o.baseFromCamera) {
        const auto& R = o.baseFromCamera->R;
        if (orthonormalityError(R) > 1e-6 || determinant(R) < 0)
            throw std::invalid_argument("StereoOptions: baseFromCamera.R is not a rotation");
        for (double v : o.baseFromCamera->T)
            if (!std::isfinite(v)) throw std::invalid_argument("StereoOptions: baseFromCamera.T not finite");
    }
}

}  // namespace

StereoTriangulator::StereoTriangulator(const StereoCalibration& calibration, const StereoOptions& options)
    : calibration_(calibration),
      options_((checkOptions(options), options)),
      rectifier_(calibration.rig, checkedRectification(calibration), options.undistort),
      health_(options.healthWindow, options.driftThresholdPx) {}

double StereoTriangulator::disparityAtDepth(double z) const {
    const RectifiedGeometry& g = rectifier_.geometry();
    return g.fx * g.baseline / z;
}

size_t StereoTriangulator::process(std::span<const TargetObservation> left,
                                   std::span<const TargetObservation> right,
                                   std::span<StereoTarget> out) {
    ++counters_.framePairs;
    size_t n = 0;
    auto emit = [&](const StereoTarget& t) {
        if (n < out.size())
            out[n++] = t;
        else
            ++counters_.truncated;
    };
    auto countIn = [](std::span<const TargetObservation> v, uint32_t id) {
        size_t c = 0;
        for (const auto& o : v) c += o.id == id;
        return c;
    };
    auto firstIn = [](std::span<const TargetObservation> v, uint32_t id) -> const TargetObservation* {
        for (const auto& o : v)
            if (o.id == id) return &o;
        return nullptr;
    };
    // Target counts are small (tens), so quadratic search beats any index structure.
    for (size_t i = 0; i < left.size(); ++i) {
        const TargetObservation& l = left[i];
        if (firstIn(left.first(i), l.id)) continue;  // reported at its first occurrence
        StereoTarget t;
        t.id = l.id;
        const TargetObservation* r = firstIn(right, l.id);
        if (countIn(left, l.id) > 1 || (r && countIn(right, l.id) > 1)) {
            t.status = MatchStatus::kDuplicateId;
            ++counters_.duplicateIds;
        } else if (!r) {
            t.status = MatchStatus::kNoPartner;
            ++counters_.noPartner;
        } else {
            triangulatePair(l, *r, t);
        }
        emit(t);
    }
    for (size_t i = 0; i < right.size(); ++i) {
        const TargetObservation& r = right[i];
        if (firstIn(left, r.id) || firstIn(right.first(i), r.id)) continue;
        StereoTarget t;
        t.id = r.id;
        if (countIn(right, r.id) > 1) {
            t.status = MatchStatus::kDuplicateId;
            ++counters_.duplicateIds;
        } else {
            t.status = MatchStatus::kNoPartner;
            ++counters_.noPartner;
        }
        emit(t);
    }
    return n;
}

void StereoTriangulator::triangulatePair(const TargetObservation& l, const TargetObservation& r,
                                         StereoTarget& t) {
    std::array<double, 4> jl, jr;
    const bool okL = rectifier_.rectify(0, l.pixel, t.rectifiedLeft, &jl);
    const bool okR = rectifier_.rectify(1, r.pixel, t.rectifiedRight, &jr);
    if (!okL || !okR) {
        t.status = MatchStatus::kOutsideLensModel;
        ++counters_.lensRejected;
        return;
    }
    const RectifiedGeometry& g = rectifier_.geometry();
    t.rowErrorPx = t.rectifiedLeft.y - t.rectifiedRight.y;
    t.disparityPx = (t.rectifiedLeft.x - g.cxLeft) - (t.rectifiedRight.x - g.cxRight);
    const double dMin = disparityAtDepth(options_.maxDepthM), dMax = disparityAtDepth(options_.minDepthM);
    if (!(t.disparityPx >= dMin && t.disparityPx <= dMax)) {
        t.status = MatchStatus::kDisparityRange;
        ++counters_.disparityRejected;
        return;
    }
    // Every identity-matched pair at a plausible depth feeds the drift indicator, also the
    // ones the gate rejects: a moved camera must show up, not be filtered away.
    health_.add(t.rowErrorPx);
    if (std::fabs(t.rowErrorPx) > options_.maxRowErrorPx) {
        t.status = MatchStatus::kEpipolarGate;
        ++counters_.epipolarRejected;
        return;
    }
    if (options_.method == TriangulationMethod::kRectified) {
        // Raw centroid covariance sigma^2 * I through the rectification Jacobian: J J^T s^2.
        auto cov = [](const std::array<double, 4>& J, double s) {
            const double s2 = s * s;
            return std::array<double, 4>{(J[0] * J[0] + J[1] * J[1]) * s2, (J[0] * J[2] + J[1] * J[3]) * s2,
                                         (J[0] * J[2] + J[1] * J[3]) * s2, (J[2] * J[2] + J[3] * J[3]) * s2};
        };
        const Triangulated tri =
            triangulateRectified(g, t.rectifiedLeft, t.rectifiedRight, cov(jl, l.sigmaPx), cov(jr, r.sigmaPx));
        // Rectified left frame → left camera frame.
        const Mat3 back = transpose(g.R1);
        t.position = multiply(back, tri.position);
        t.covariance = congruence(back, tri.covariance);
    } else {
        triangulateUnrectified(l, r, t);
        if (t.status != MatchStatus::kOk) {
            ++(t.status == MatchStatus::kOutsideLensModel ? counters_.lensRejected
                                                          : counters_.disparityRejected);
            return;
        }
    }
    if (options_.baseFromCamera) {
        const RigidTransform& b = *options_.baseFromCamera;
        const auto p = b.apply({t.position[0], t.position[1], t.position[2]});
        t.position = {p[0], p[1], p[2]};
        t.covariance = congruence(b.R, t.covariance);
    }
    t.status = MatchStatus::kOk;
    ++counters_.triangulated;
}

bool StereoTriangulator::unrectifiedPoint(Point2 rawLeft, Point2 rawRight, Vec3& p, double* gap) const {
    const StereoRig& rig = rectifier_.rig();
    const UndistortResult ul = undistortExact(rig.left, rawLeft);
    const UndistortResult ur = undistortExact(rig.right, rawRight);
    if (!ul.converged || !ur.converged) return false;
    if (options_.method == TriangulationMethod::kMidpoint) {
        const MidpointResult m = triangulateMidpoint(rig.leftToRight, ul.normalized, ur.normalized);
        p = m.position;
        if (gap) *gap = m.gap;
        return m.valid;
    }
    const auto& R = rig.leftToRight.R;
    const auto& T = rig.leftToRight.T;
    const std::array<double, 12> P1{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const std::array<double, 12> P2{R[0], R[1], R[2], T[0], R[3], R[4], R[5], T[1], R[6], R[7], R[8], T[2]};
    const auto X = triangulateLinear(P1, P2, ul.normalized, ur.normalized);
    if (!(X[3] > 0)) return false;
    p = {X[0] / X[3], X[1] / X[3], X[2] / X[3]};
    return p[2] > 0;
}

void StereoTriangulator::triangulateUnrectified(const TargetObservation& l, const TargetObservation& r,
                                                StereoTarget& t) const {
    Vec3 p;
    if (!unrectifiedPoint(l.pixel, r.pixel, p, &t.rayGapM)) {
        t.status = MatchStatus::kDisparityRange;
        return;
    }
    t.position = p;
    // Covariance by central differences over the four raw coordinates.
    constexpr double h = 1e-3;  // px
    const double sigma[4] = {l.sigmaPx, l.sigmaPx, r.sigmaPx, r.sigmaPx};
    double J[3][4];
    for (int k = 0; k < 4; ++k) {
        Point2 lp = l.pixel, rp = r.pixel, lm = l.pixel, rm = r.pixel;
        double* plus = k == 0 ? &lp.x : k == 1 ? &lp.y : k == 2 ? &rp.x : &rp.y;
        double* minus = k == 0 ? &lm.x : k == 1 ? &lm.y : k == 2 ? &rm.x : &rm.y;
        *plus += h;
        *minus -= h;
        Vec3 a, b;
        if (!unrectifiedPoint(lp, rp, a, nullptr) || !unrectifiedPoint(lm, rm, b, nullptr)) {
            t.status = MatchStatus::kOutsideLensModel;
            return;
        }
        for (int i = 0; i < 3; ++i) J[i][k] = (a[i] - b[i]) / (2 * h);
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double acc = 0;
            for (int k = 0; k < 4; ++k) acc += J[i][k] * J[j][k] * sigma[k] * sigma[k];
            t.covariance[i * 3 + j] = acc;
        }
    t.status = MatchStatus::kOk;
}

}  // namespace st
