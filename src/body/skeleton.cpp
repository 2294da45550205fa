#include "body/skeleton.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

namespace st::body {

namespace {

constexpr std::array<Joint, kJointCount> kParent = {
    Joint::kPelvis,        // pelvis (root)
    Joint::kPelvis,        // neck
    Joint::kNeck,          // head
    Joint::kNeck,          // left shoulder
    Joint::kLeftShoulder,  // left elbow
    Joint::kLeftElbow,     // left hand
    Joint::kNeck,          // right shoulder
    Joint::kRightShoulder, // right elbow
    Joint::kRightElbow,    // right hand
    Joint::kPelvis,        // left hip
    Joint::kLeftHip,       // left knee
    Joint::kLeftKnee,      // left foot
    Joint::kPelvis,        // right hip
    Joint::kRightHip,      // right knee
    Joint::kRightKnee,     // right foot
};

constexpr std::array<std::string_view, kJointCount> kNames = {
    "Hips",     "Neck",        "Head",      "LeftArm",   "LeftForeArm",
    "LeftHand", "RightArm",    "RightForeArm", "RightHand", "LeftUpLeg",
    "LeftLeg",  "LeftFoot",    "RightUpLeg", "RightLeg",  "RightFoot",
};

[[noreturn]] void fail(std::string_view source, std::string_view what) {
    throw std::invalid_argument(std::string(source) + ": " + std::string(what));
}

}  // namespace

Joint parentOf(Joint j) { return kParent[index(j)]; }
std::string_view jointName(Joint j) { return kNames[index(j)]; }

Joint jointOf(Effector e) {
    switch (e) {
        case Effector::kHead: return Joint::kHead;
        case Effector::kLeftHand: return Joint::kLeftHand;
        case Effector::kRightHand: return Joint::kRightHand;
        case Effector::kLeftFoot: return Joint::kLeftFoot;
        case Effector::kRightFoot: return Joint::kRightFoot;
    }
    return Joint::kHead;
}

void SkeletonModel::validate(std::string_view source) const {
    const std::pair<const char*, double> lengths[] = {
        {"head_length", headLength},          {"spine_length", spineLength},
        {"shoulder_half_width", shoulderHalfWidth}, {"upper_arm_length", upperArmLength},
        {"forearm_length", forearmLength},    {"hip_half_width", hipHalfWidth},
        {"thigh_length", thighLength},        {"shin_length", shinLength},
    };
    for (const auto& [key, v] : lengths)
        if (!(std::isfinite(v) && v > 0 && v < 5))
            fail(source, std::string(key) + ": expected a length in metres in (0, 5), got " +
                             std::to_string(v));
    const std::pair<const char*, double> limits[] = {
        {"elbow_max_flexion_deg", elbowMaxFlexionDeg}, {"knee_max_flexion_deg", kneeMaxFlexionDeg}};
    for (const auto& [key, v] : limits)
        if (!(std::isfinite(v) && v > 0 && v < 180))
            fail(source, std::string(key) + ": expected degrees in (0, 180), got " +
                             std::to_string(v));
    if (!(std::isfinite(reachTolerance) && reachTolerance >= 0 && reachTolerance < 0.5))
        fail(source, "reach_tolerance: expected a fraction in [0, 0.5), got " +
                         std::to_string(reachTolerance));
    if (!up.allFinite() || std::abs(up.norm() - 1) > 1e-6)
        fail(source, "up: expected a unit vector [x, y, z]");
}

SkeletonModel calibrateFromTPose(const EndEffectors& t, const SkeletonModel& prior) {
    constexpr std::string_view kSrc = "T-pose calibration";
    if ((t.validMask & 0x1f) != 0x1f) fail(kSrc, "all five end effectors must be seen");
    for (const Vec3& p : t.position)
        if (!p.allFinite()) fail(kSrc, "an end effector position is not finite");
    const Vec3 footMid = 0.5 * (t[Effector::kLeftFoot] + t[Effector::kRightFoot]);
    const Vec3 headFromFeet = t[Effector::kHead] - footMid;
    const double height = headFromFeet.norm();  // ankle height to head centre
    if (height < 0.5) fail(kSrc, "head must be at least 0.5 m from the feet");
    const Vec3 up = headFromFeet / height;
    auto lateral = [&](const Vec3& v) -> Vec3 { return v - v.dot(up) * up; };

    const Vec3 hands = t[Effector::kLeftHand] - t[Effector::kRightHand];
    const double span = lateral(hands).norm();
    if (span < 0.6 * height)
        fail(kSrc, "arm span must be at least 0.6 x height (arms stretched sideways)");
    if (std::abs(hands.dot(up)) > 0.15 * span) fail(kSrc, "hands must be level");
    const Vec3 handMid = 0.5 * (t[Effector::kLeftHand] + t[Effector::kRightHand]);
    const double shoulderHeight = (handMid - footMid).dot(up);
    if (shoulderHeight < 0.6 * height || shoulderHeight > 0.95 * height)
        fail(kSrc, "hands must be at shoulder height (0.6..0.95 of the head height)");

    SkeletonModel m = prior;
    m.up = up;
    m.headLength = height - shoulderHeight;
    const double priorHeight = prior.headLength + prior.spineLength + prior.legReach();
    m.hipHalfWidth = prior.hipHalfWidth * height / priorHeight;
    // Shoulder height = spine + vertical extent of the straight legs; split by the prior.
    const double legVertical =
        shoulderHeight * prior.legReach() / (prior.spineLength + prior.legReach());
    m.spineLength = shoulderHeight - legVertical;
    const double footHalfApart =
        0.5 * lateral(t[Effector::kLeftFoot] - t[Effector::kRightFoot]).norm();
    const double legLength = std::hypot(legVertical, footHalfApart - m.hipHalfWidth);
    m.thighLength = legLength * prior.thighLength / prior.legReach();
    m.shinLength = legLength * prior.shinLength / prior.legReach();
    const double priorHalfSpan = prior.shoulderHalfWidth + prior.armReach();
    const double halfSpan = 0.5 * span;
    m.shoulderHalfWidth = halfSpan * prior.shoulderHalfWidth / priorHalfSpan;
    m.upperArmLength = halfSpan * prior.upperArmLength / priorHalfSpan;
    m.forearmLength = halfSpan * prior.forearmLength / priorHalfSpan;
    m.validate(kSrc);
    return m;
}

SkeletonModel parseSkeletonModel(std::string_view text, std::string_view sourceName) {
    toml::table doc;
    try {
        doc = toml::parse(text, sourceName);
    } catch (const toml::parse_error& e) {
        std::ostringstream msg;
        msg << sourceName << ":" << e.source().begin.line << ": " << e.description();
        throw std::invalid_argument(msg.str());
    }
    SkeletonModel m;
    const toml::table* sk = doc["skeleton"].as_table();
    if (!sk) return m;
    auto where = [&](const toml::node& n, std::string_view key) {
        return std::string(sourceName) + ":" + std::to_string(n.source().begin.line) + ": " +
               std::string(key);
    };
    struct Field {
        const char* key;
        double* value;
    };
    const Field fields[] = {
        {"head_length", &m.headLength},
        {"spine_length", &m.spineLength},
        {"shoulder_half_width", &m.shoulderHalfWidth},
        {"upper_arm_length", &m.upperArmLength},
        {"forearm_length", &m.forearmLength},
        {"hip_half_width", &m.hipHalfWidth},
        {"thigh_length", &m.thighLength},
        {"shin_length", &m.shinLength},
        {"elbow_max_flexion_deg", &m.elbowMaxFlexionDeg},
        {"knee_max_flexion_deg", &m.kneeMaxFlexionDeg},
        {"reach_tolerance", &m.reachTolerance},
    };
    for (const auto& [key, node] : *sk) {
        const std::string_view k = key.str();
        bool known = false;
        for (const Field& f : fields) {
            if (k != f.key) continue;
            known = true;
            const auto v = node.value<double>();  // accepts integers too
            if (!v) throw std::invalid_argument(where(node, k) + ": expected a number");
            *f.value = *v;
            SkeletonModel probe = m;  // validate this key alone, to name its line
            try {
                probe.validate("");
            } catch (const std::invalid_argument& e) {
                const std::string what = e.what();
                if (what.find(f.key) != std::string::npos)
                    throw std::invalid_argument(where(node, "") + what.substr(2));
            }
        }
        if (k == "up") {
            known = true;
            const toml::array* a = node.as_array();
            if (!a || a->size() != 3)
                throw std::invalid_argument(where(node, k) + ": expected an array of 3 numbers");
            Vec3 up;
            for (int i = 0; i < 3; ++i) {
                const auto v = (*a)[i].value<double>();
                if (!v) throw std::invalid_argument(where(node, k) + ": expected numbers");
                up[i] = *v;
            }
            if (!(up.norm() > 1e-9)) throw std::invalid_argument(where(node, k) + ": zero vector");
            m.up = up.normalized();
        }
        if (!known)
            throw std::invalid_argument(where(node, k) + ": unknown key in [skeleton]");
    }
    m.validate(sourceName);
    return m;
}

SkeletonModel loadSkeletonModel(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument(path + ": cannot open the skeleton model file");
    std::stringstream text;
    text << in.rdbuf();
    return parseSkeletonModel(text.str(), path);
}

}  // namespace st::body
