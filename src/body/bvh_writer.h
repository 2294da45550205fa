#pragma once

#include <array>
#include <cstdio>
#include <string>

#include "body/body_solver.h"

namespace st::body {

// BVH (Biovision hierarchy) export of the solved skeleton, the usual input of
// animation tools (paper 1: "3D character can be visualized").
// Conventions: the rest pose is the T-pose facing +Z with +Y up and the actor's left
// on +X; the camera frame (x right, y down, z forward) maps to BVH world by a 180
// degree turn about X, so an actor facing the camera faces +Z. Every joint has
// rotation channels "Zrotation Xrotation Yrotation" (degrees, applied in that order),
// the root also "Xposition Yposition Zposition" first.
struct BvhOptions {
    double unitsPerMetre = 100;        // BVH files are conventionally in centimetres
    double frameTimeS = 1.0 / 30.0;
};

inline constexpr int kBvhChannelCount = 6 + 3 * (kJointCount - 1);

// Joint order in the file (depth first) and their channel offsets follow Joint order,
// which is already depth first.
std::string bvhHierarchy(const SkeletonModel& m, const BvhOptions& o);

// One MOTION line's values, in channel order.
void bvhFrameValues(const BodyPose& pose, const BvhOptions& o,
                    std::array<double, kBvhChannelCount>& values);

// Streams a BVH file: the hierarchy at open(), a line per frame, the frame count
// patched in at close(). Each call returns 0 or a negative errno.
class BvhWriter {
public:
    BvhWriter() = default;
    BvhWriter(const BvhWriter&) = delete;
    BvhWriter& operator=(const BvhWriter&) = delete;
    ~BvhWriter() { (void)close(); }

    [[nodiscard]] int open(const std::string& path, const SkeletonModel& m, const BvhOptions& o);
    [[nodiscard]] int writeFrame(const BodyPose& pose);
    [[nodiscard]] int close();
    long frames() const { return frames_; }

private:
    FILE* file_ = nullptr;
    long countOffset_ = 0;
    long frames_ = 0;
    BvhOptions options_{};
};

// Rotation matrix -> Z, X, Y Euler angles in degrees with R = Rz(z) Rx(x) Ry(y).
std::array<double, 3> eulerZXYDeg(const Mat3& r);
Mat3 rotationZXYDeg(double z, double x, double y);

// One JSON object (one line, no newline) for the pose: timestamp, connected, flags,
// joint positions (metres, camera frame), flexion angles, residuals. Writes into `buf`
// (no allocation); returns the length, or -ENOSPC if `capacity` is too small.
int formatPoseJson(const BodyPose& pose, char* buf, size_t capacity);

}  // namespace st::body
