#include "render/motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace st::render {
namespace {

void checkKeys(const std::vector<Keyframe>& keys) {
    if (keys.empty()) throw std::invalid_argument("motion needs at least one keyframe");
    for (size_t i = 1; i < keys.size(); ++i)
        if (!(keys[i].time > keys[i - 1].time))
            throw std::invalid_argument("keyframe times must increase");
}

// Index of the segment [i, i+1] holding t, or -1 before / size-1 after.
int segmentOf(const std::vector<Keyframe>& keys, double t) {
    if (t <= keys.front().time) return -1;
    if (t >= keys.back().time) return int(keys.size()) - 1;
    const auto it = std::upper_bound(keys.begin(), keys.end(), t,
                                     [](double v, const Keyframe& k) { return v < k.time; });
    return int(it - keys.begin()) - 1;
}

}  // namespace

Motion stopAndGo(std::vector<Keyframe> keys) {
    checkKeys(keys);
    return [keys = std::move(keys)](double t) {
        const int i = segmentOf(keys, t);
        Pose p;
        if (i < 0) {
            p.position = keys.front().position;
        } else if (i >= int(keys.size()) - 1) {
            p.position = keys.back().position;
        } else {
            const double s = (t - keys[i].time) / (keys[i + 1].time - keys[i].time);
            const double w = s * s * (3 - 2 * s);
            p.position = keys[i].position + w * (keys[i + 1].position - keys[i].position);
        }
        return p;
    };
}

Motion smoothPath(std::vector<Keyframe> keys) {
    checkKeys(keys);
    return [keys = std::move(keys)](double t) {
        const int i = segmentOf(keys, t);
        Pose p;
        const int last = int(keys.size()) - 1;
        if (i < 0 || last == 0) {
            p.position = keys.front().position;
            return p;
        }
        if (i >= last) {
            p.position = keys.back().position;
            return p;
        }
        auto tangent = [&](int k) -> Eigen::Vector3d {
            if (k == 0 || k == last) return Eigen::Vector3d::Zero();
            return (keys[k + 1].position - keys[k - 1].position) /
                   (keys[k + 1].time - keys[k - 1].time);
        };
        const double h = keys[i + 1].time - keys[i].time, s = (t - keys[i].time) / h;
        const double s2 = s * s, s3 = s2 * s;
        p.position = (2 * s3 - 3 * s2 + 1) * keys[i].position + (s3 - 2 * s2 + s) * h * tangent(i) +
                     (-2 * s3 + 3 * s2) * keys[i + 1].position + (s3 - s2) * h * tangent(i + 1);
        return p;
    };
}

Motion stationary(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
    return [position, rotation](double) { return Pose{position, rotation}; };
}

Motion swing(const Eigen::Vector3d& centre, const Eigen::Vector3d& amplitude, double frequencyHz,
             double phase, double startTime) {
    return [=](double t) {
        const double s = std::sin(2 * M_PI * frequencyHz * (t - startTime) + phase);
        return Pose{centre + amplitude * s, Eigen::Matrix3d::Identity()};
    };
}

Motion bounce(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed,
              double startTime) {
    const double length = (to - from).norm();
    if (!(length > 0 && speed > 0)) throw std::invalid_argument("bounce needs length and speed");
    return [=](double t) {
        const double travelled = std::max(0.0, t - startTime) * speed;
        const double phase = std::fmod(travelled, 2 * length);
        const double along = phase <= length ? phase : 2 * length - phase;
        return Pose{from + (to - from) * (along / length), Eigen::Matrix3d::Identity()};
    };
}

Motion limb(Motion start, Motion end, double endInset) {
    return [start = std::move(start), end = std::move(end), endInset](double t) {
        const Eigen::Vector3d a = start(t).position;
        const Eigen::Vector3d axis = (end(t).position - a).normalized();
        const Eigen::Vector3d b = end(t).position - endInset * axis;
        Pose p;
        p.position = 0.5 * (a + b);
        p.scale = Eigen::Vector3d(1, 1, std::max(1e-3, (b - a).norm()));
        p.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
        return p;
    };
}

Motion sequence(Motion first, double switchTime, Motion second) {
    return [first = std::move(first), second = std::move(second), switchTime](double t) {
        return t < switchTime ? first(t) : second(t);
    };
}

}  // namespace st::render
