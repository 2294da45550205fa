#include "body/bvh_writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <sstream>

namespace st::body {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// Each joint's rest frame: the columns are where the rest pose puts (bone direction,
// hinge axis, their cross product), in rest (BVH) axes. Arms lie along +-X with the
// elbow hinge along +-Y; legs point down -Y with the knee hinge along -X.
Mat3 restLimbFrame(int limb) {
    Mat3 f;
    switch (limb) {
        case 0: f = Mat3::Identity(); break;
        case 1: f = Vec3(-1, -1, 1).asDiagonal(); break;
        default: f << 0, -1, 0, -1, 0, 0, 0, 0, -1; break;
    }
    return f;
}

Mat3 boneFrame(const Vec3& dir, const Vec3& hinge) {
    const Vec3 d = dir.normalized();
    const Vec3 h = (hinge - hinge.dot(d) * d).normalized();
    Mat3 f;
    f.col(0) = d;
    f.col(1) = h;
    f.col(2) = d.cross(h);
    return f;
}

struct LimbJoints {
    Joint root, middle, end;
};
constexpr LimbJoints kLimbJoints[kLimbCount] = {
    {Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftHand},
    {Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightHand},
    {Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftFoot},
    {Joint::kRightHip, Joint::kRightKnee, Joint::kRightFoot},
};

// Rest offset of each joint from its parent, in metres (rest axes).
Vec3 restOffset(const SkeletonModel& m, Joint j) {
    switch (j) {
        case Joint::kPelvis: return Vec3::Zero();
        case Joint::kNeck: return {0, m.spineLength, 0};
        case Joint::kHead: return {0, m.headLength, 0};
        case Joint::kLeftShoulder: return {m.shoulderHalfWidth, 0, 0};
        case Joint::kLeftElbow: return {m.upperArmLength, 0, 0};
        case Joint::kLeftHand: return {m.forearmLength, 0, 0};
        case Joint::kRightShoulder: return {-m.shoulderHalfWidth, 0, 0};
        case Joint::kRightElbow: return {-m.upperArmLength, 0, 0};
        case Joint::kRightHand: return {-m.forearmLength, 0, 0};
        case Joint::kLeftHip: return {m.hipHalfWidth, 0, 0};
        case Joint::kLeftKnee: return {0, -m.thighLength, 0};
        case Joint::kLeftFoot: return {0, -m.shinLength, 0};
        case Joint::kRightHip: return {-m.hipHalfWidth, 0, 0};
        case Joint::kRightKnee: return {0, -m.thighLength, 0};
        case Joint::kRightFoot: return {0, -m.shinLength, 0};
    }
    return Vec3::Zero();
}

// End sites: where the head top, finger tips and toes are drawn.
Vec3 endSite(Joint j) {
    switch (j) {
        case Joint::kHead: return {0, 0.10, 0};
        case Joint::kLeftHand: return {0.08, 0, 0};
        case Joint::kRightHand: return {-0.08, 0, 0};
        case Joint::kLeftFoot:
        case Joint::kRightFoot: return {0, -0.05, 0.12};
        default: return Vec3::Zero();
    }
}

bool isLeaf(Joint j) {
    return j == Joint::kHead || j == Joint::kLeftHand || j == Joint::kRightHand ||
           j == Joint::kLeftFoot || j == Joint::kRightFoot;
}

void writeJoint(std::ostringstream& s, const SkeletonModel& m, const BvhOptions& o, Joint j,
                int depth) {
    const std::string pad(2 * depth, ' ');
    const Vec3 off = restOffset(m, j) * o.unitsPerMetre;
    s << pad << (j == Joint::kPelvis ? "ROOT " : "JOINT ") << jointName(j) << "\n"
      << pad << "{\n"
      << pad << "  OFFSET " << off.x() << " " << off.y() << " " << off.z() << "\n";
    if (j == Joint::kPelvis)
        s << pad << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    else
        s << pad << "  CHANNELS 3 Zrotation Xrotation Yrotation\n";
    if (isLeaf(j)) {
        const Vec3 e = endSite(j) * o.unitsPerMetre;
        s << pad << "  End Site\n" << pad << "  {\n"
          << pad << "    OFFSET " << e.x() << " " << e.y() << " " << e.z() << "\n"
          << pad << "  }\n";
    }
    for (int c = 1; c < kJointCount; ++c)
        if (parentOf(Joint(c)) == j) writeJoint(s, m, o, Joint(c), depth + 1);
    s << pad << "}\n";
}

}  // namespace

std::array<double, 3> eulerZXYDeg(const Mat3& r) {
    // R = Rz(a) Rx(b) Ry(c): R(2,1) = sin b, R(0,1) = -sin a cos b, R(1,1) = cos a cos b,
    // R(2,0) = -sin c cos b, R(2,2) = cos c cos b.
    const double sb = std::clamp(r(2, 1), -1.0, 1.0);
    const double b = std::asin(sb);
    double a, c;
    if (std::abs(sb) < 1 - 1e-9) {
        a = std::atan2(-r(0, 1), r(1, 1));
        c = std::atan2(-r(2, 0), r(2, 2));
    } else {  // gimbal lock: only a + c (or a - c) is defined; put it all in a
        a = std::atan2(r(1, 0), r(0, 0));
        c = 0;
    }
    return {a * kDeg, b * kDeg, c * kDeg};
}

Mat3 rotationZXYDeg(double z, double x, double y) {
    using Eigen::AngleAxisd;
    return (AngleAxisd(z / kDeg, Vec3::UnitZ()) * AngleAxisd(x / kDeg, Vec3::UnitX()) *
            AngleAxisd(y / kDeg, Vec3::UnitY()))
        .toRotationMatrix();
}

std::string bvhHierarchy(const SkeletonModel& m, const BvhOptions& o) {
    std::ostringstream s;
    s.precision(6);
    s << std::fixed << "HIERARCHY\n";
    writeJoint(s, m, o, Joint::kPelvis, 0);
    return s.str();
}

void bvhFrameValues(const BodyPose& pose, const BvhOptions& o,
                    std::array<double, kBvhChannelCount>& values) {
    // Global rotation of each joint (rest axes -> camera frame).
    std::array<Mat3, kJointCount> global;
    global[index(Joint::kPelvis)] = pose.torso;
    global[index(Joint::kNeck)] = pose.torso;
    global[index(Joint::kHead)] = pose.torso;
    for (int limb = 0; limb < kLimbCount; ++limb) {
        const LimbJoints& lj = kLimbJoints[limb];
        const Mat3 restT = restLimbFrame(limb).transpose();
        const Vec3& root = pose[lj.root];
        const Vec3& mid = pose[lj.middle];
        const Vec3& end = pose[lj.end];
        global[index(lj.root)] = boneFrame(mid - root, pose.hinge[limb]) * restT;
        global[index(lj.middle)] = boneFrame(end - mid, pose.hinge[limb]) * restT;
        global[index(lj.end)] = global[index(lj.middle)];
    }
    const Mat3 cameraToBvh = Vec3(1, -1, -1).asDiagonal();
    const Vec3 root = cameraToBvh * pose[Joint::kPelvis] * o.unitsPerMetre;
    values[0] = root.x();
    values[1] = root.y();
    values[2] = root.z();
    const auto rootEuler = eulerZXYDeg(cameraToBvh * global[0]);
    for (int k = 0; k < 3; ++k) values[3 + k] = rootEuler[k];
    for (int j = 1; j < kJointCount; ++j) {
        const Mat3 local = global[index(parentOf(Joint(j)))].transpose() * global[j];
        const auto e = eulerZXYDeg(local);
        for (int k = 0; k < 3; ++k) values[6 + 3 * (j - 1) + k] = e[k];
    }
}

int BvhWriter::open(const std::string& path, const SkeletonModel& m, const BvhOptions& o) {
    if (int rc = close(); rc < 0) return rc;
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) return -errno;
    options_ = o;
    frames_ = 0;
    const std::string h = bvhHierarchy(m, o);
    if (std::fputs(h.c_str(), file_) < 0 || std::fputs("MOTION\nFrames: ", file_) < 0)
        return -EIO;
    countOffset_ = std::ftell(file_);
    // Fixed-width count, overwritten in place by close().
    if (std::fprintf(file_, "%10ld\nFrame Time: %.6f\n", 0L, o.frameTimeS) < 0) return -EIO;
    return 0;
}

int BvhWriter::writeFrame(const BodyPose& pose) {
    if (!file_) return -EBADF;
    std::array<double, kBvhChannelCount> v;
    bvhFrameValues(pose, options_, v);
    for (int i = 0; i < kBvhChannelCount; ++i)
        if (std::fprintf(file_, i ? " %.4f" : "%.4f", v[i]) < 0) return -EIO;
    if (std::fputc('\n', file_) == EOF) return -EIO;
    ++frames_;
    return 0;
}

int BvhWriter::close() {
    if (!file_) return 0;
    int rc = 0;
    if (std::fseek(file_, countOffset_, SEEK_SET) != 0 || std::fprintf(file_, "%10ld", frames_) < 0)
        rc = -EIO;
    if (std::fclose(file_) != 0 && rc == 0) rc = -errno;
    file_ = nullptr;
    return rc;
}

int formatPoseJson(const BodyPose& pose, char* buf, size_t capacity) {
    size_t used = 0;
    auto put = [&](const char* fmt, auto... args) {
        if (used >= capacity) return false;
        const int n = std::snprintf(buf + used, capacity - used, fmt, args...);
        if (n < 0 || size_t(n) >= capacity - used) {
            used = capacity;
            return false;
        }
        used += size_t(n);
        return true;
    };
    put("{\"t_ns\":%lld,\"connected\":%s,\"flags\":%u,\"joints\":{", (long long)pose.timestampNs,
        pose.connected() ? "true" : "false", pose.flags);
    for (int j = 0; j < kJointCount; ++j) {
        const std::string_view name = jointName(Joint(j));
        put("%s\"%.*s\":[%.5f,%.5f,%.5f]", j ? "," : "", int(name.size()), name.data(),
            pose.joint[j].x(), pose.joint[j].y(), pose.joint[j].z());
    }
    put("},\"flexion_deg\":[%.2f,%.2f,%.2f,%.2f]", pose.flexionDeg[0], pose.flexionDeg[1],
        pose.flexionDeg[2], pose.flexionDeg[3]);
    const bool ok = put(",\"residual_m\":[%.5f,%.5f,%.5f,%.5f]}", pose.residual[0],
                        pose.residual[1], pose.residual[2], pose.residual[3]);
    return ok ? int(used) : -ENOSPC;
}

}  // namespace st::body
