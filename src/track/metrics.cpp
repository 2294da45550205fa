#include "track/metrics.h"

#include <algorithm>
#include <cmath>

namespace st::track {

MetricsAccumulator::MetricsAccumulator(int targets, double tolerance)
    : tolerance_(tolerance), errorSum_(size_t(targets), 0), wrong_(size_t(targets), 0),
      hiddenFor_(size_t(targets), 0), reappearing_(size_t(targets), -1) {
    m_.targets.resize(size_t(targets));
}

void MetricsAccumulator::add(std::span<const TruthPoint> truth, std::span<const Observation> observations) {
    ++m_.frames;
    const size_t n = m_.targets.size();
    bool any = false, all = true;
    auto find = [&](size_t i) -> const Observation* {
        for (const Observation& o : observations)
            if (o.id == int(i)) return &o;
        return nullptr;
    };
    for (size_t i = 0; i < n && i < truth.size(); ++i) {
        TargetMetrics& t = m_.targets[i];
        const TruthPoint& tp = truth[i];
        if (!tp.evaluated) {
            ++hiddenFor_[i];
            reappearing_[i] = -1;
            continue;
        }
        if (hiddenFor_[i] > 0 && t.evaluatedFrames > 0) reappearing_[i] = 0;
        hiddenFor_[i] = 0;
        any = true;
        ++t.evaluatedFrames;
        const Observation* o = find(i);
        const bool reported = o && o->state != TargetState::kLost;
        double err = 1e9;
        if (reported) err = std::hypot(o->position.x - tp.position.x, o->position.y - tp.position.y);
        if (!reported) {
            ++t.framesLost;
            ++m_.framesLost;
        }
        const bool ok = err <= tolerance_;
        all &= ok;
        if (ok) ++t.withinTolerance;
        if (reported) {
            errorSum_[i] += err;
            t.maxError = std::max(t.maxError, err);
        }
        if (reappearing_[i] >= 0) {
            if (ok) {
                ++t.reacquisitions;
                t.worstReacquisition = std::max(t.worstReacquisition, reappearing_[i]);
                reappearing_[i] = -1;
            } else {
                ++reappearing_[i];
            }
        }
        // On another target: outside its own disc, inside another's of the same group.
        bool wrong = false;
        if (reported && err > std::max(tp.radius, tolerance_)) {
            for (size_t k = 0; k < n && k < truth.size(); ++k) {
                if (k == i || !truth[k].evaluated || truth[k].group != tp.group) continue;
                const double d = std::hypot(o->position.x - truth[k].position.x, o->position.y - truth[k].position.y);
                if (d < std::max(truth[k].radius, tolerance_)) wrong = true;
            }
        }
        if (wrong && !wrong_[i]) {
            ++t.swaps;
            ++m_.swaps;
        }
        wrong_[i] = wrong;
    }
    if (any) {
        ++m_.evaluatedFrames;
        if (all) ++m_.framesAllWithin;
    }
}

TrackingMetrics MetricsAccumulator::result() const {
    TrackingMetrics r = m_;
    for (size_t i = 0; i < r.targets.size(); ++i) {
        TargetMetrics& t = r.targets[i];
        const int reported = t.evaluatedFrames - t.framesLost;
        t.meanError = reported > 0 ? errorSum_[i] / reported : 0;
        r.worstReacquisition = std::max(r.worstReacquisition, t.worstReacquisition);
        // A reappearance never re-acquired counts as its whole remaining run.
        if (reappearing_[i] >= 0) r.worstReacquisition = std::max(r.worstReacquisition, reappearing_[i]);
    }
    return r;
}

}  // namespace st::track
