#include "render/scene.h"

#include <Eigen/Geometry>
#include <cmath>

namespace st::render {

PlacedShape place(const SceneObject& object, double timeSeconds) {
    const Pose pose = object.motion ? object.motion(timeSeconds) : Pose{};
    PlacedShape s;
    s.kind = object.shape.kind;
    s.centre = pose.position;
    s.rotation = pose.rotation;
    s.radius = object.shape.radius;
    s.halfSize = object.shape.halfSize.cwiseProduct(pose.scale);
    s.boundingRadius = s.kind == ShapeKind::kSphere ? s.radius : s.halfSize.norm();
    return s;
}

double intersect(const PlacedShape& shape, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, Eigen::Vector3d* normal) {
    if (shape.kind == ShapeKind::kSphere) {
        const Eigen::Vector3d oc = origin - shape.centre;
        const double a = direction.squaredNorm();
        const double b = oc.dot(direction);
        const double c = oc.squaredNorm() - shape.radius * shape.radius;
        const double disc = b * b - a * c;
        if (disc < 0) return -1;
        const double root = std::sqrt(disc);
        double s = (-b - root) / a;
        if (s <= 0) s = (-b + root) / a;  // origin inside the sphere
        if (s <= 0) return -1;
        if (normal) *normal = (oc + s * direction).normalized();
        return s;
    }
    // Oriented box: slab test in the box's own frame (rotation columns are its axes).
    const Eigen::Matrix3d& R = shape.rotation;
    const double ox = origin.x() - shape.centre.x(), oy = origin.y() - shape.centre.y(),
                 oz = origin.z() - shape.centre.z();
    double enter = -1e300, leave = 1e300;
    int enterAxis = 0;
    double enterSign = 1;
    for (int axis = 0; axis < 3; ++axis) {
        const double o = R(0, axis) * ox + R(1, axis) * oy + R(2, axis) * oz;
        const double d = R(0, axis) * direction.x() + R(1, axis) * direction.y() +
                         R(2, axis) * direction.z();
        const double h = shape.halfSize[axis];
        if (std::abs(d) < 1e-300) {
            if (std::abs(o) > h) return -1;
            continue;
        }
        const double inv = 1.0 / d;
        double s0 = (-h - o) * inv, s1 = (h - o) * inv;
        double sign = -1;  // entering through the -h face
        if (s0 > s1) {
            std::swap(s0, s1);
            sign = 1;
        }
        if (s0 > enter) {
            enter = s0;
            enterAxis = axis;
            enterSign = sign;
        }
        leave = std::min(leave, s1);
        if (enter > leave) return -1;
    }
    if (leave <= 0) return -1;
    if (enter <= 0) return -1;  // camera inside a box: treat as not visible
    if (normal) *normal = R.col(enterAxis) * enterSign;
    return enter;
}

namespace {

// Smooth value noise from an integer hash: the same wall point always gets the same
// texture, in both cameras (the wall is a real surface, so stereo sees it consistently).
double hashToUnit(int64_t ix, int64_t iy) {
    uint64_t h = uint64_t(ix) * 0x9E3779B97F4A7C15ull ^ uint64_t(iy) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return double(h >> 11) * (1.0 / 9007199254740992.0);
}

double valueNoise(double x, double y) {
    const double fx = std::floor(x), fy = std::floor(y);
    const int64_t ix = int64_t(fx), iy = int64_t(fy);
    const double tx = x - fx, ty = y - fy;
    const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
    const double a = hashToUnit(ix, iy), b = hashToUnit(ix + 1, iy);
    const double c = hashToUnit(ix, iy + 1), d = hashToUnit(ix + 1, iy + 1);
    return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
}

}  // namespace

std::array<float, 3> wallRadiance(const Background& background, const Lighting& lighting,
                                  double x, double y) {
    const double u = x / background.textureScale, v = y / background.textureScale;
    const double n = 0.6 * valueNoise(u, v) + 0.4 * valueNoise(2.7 * u + 13.1, 2.7 * v - 7.3);
    const double gain = 1 + background.textureContrast * (2 * n - 1);
    // The wall faces the camera: n = (0, 0, -1).
    const double shade = lighting.ambient + lighting.diffuse * std::max(0.0, -lighting.towardsLight.z());
    std::array<float, 3> out;
    for (int c = 0; c < 3; ++c) out[c] = float(background.albedo[c] * gain * shade);
    return out;
}

}  // namespace st::render
