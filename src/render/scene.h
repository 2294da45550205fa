#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace st::render {

// Where an object is at a time: centre (metres, left-camera optical frame: x right,
// y down, z forward) and orientation (columns are the object's axes in that frame).
struct Pose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // multiplies a box's half size (limbs)
};
using Motion = std::function<Pose(double timeSeconds)>;

enum class ShapeKind : uint8_t { kSphere, kBox };

struct Shape {
    ShapeKind kind = ShapeKind::kSphere;
    double radius = 0.05;                                        // sphere
    Eigen::Vector3d halfSize = Eigen::Vector3d::Constant(0.05);  // box, along its own axes

    double boundingRadius() const { return kind == ShapeKind::kSphere ? radius : halfSize.norm(); }
};

// What an object is for: targets are what a tracker must follow (ground truth is kept
// for every object anyway); distractors share a target's colour on purpose; props
// (torso, arms, occluding boards) have other colours and only occlude.
enum class Role : uint8_t { kTarget, kDistractor, kProp };

struct SceneObject {
    std::string name;
    Shape shape;
    std::array<float, 3> albedo{0.5f, 0.5f, 0.5f};  // linear RGB reflectance, 0..1
    Role role = Role::kTarget;
    // Objects of one colour class are indistinguishable by colour (the tracker's
    // overlap problem): e.g. "skin" for head and hands, "shoe" for feet.
    std::string colourClass;
    Motion motion;
    // A prop that moves with a target and is part of how it looks (a foot's own leg, a
    // hand's arm, the gripper's body): the name of that target, else empty.
    std::string attachedTo;
};

// One directional light plus ambient; `intensity(t)` scales everything (illumination
// change). Lambertian shading: radiance = albedo * (ambient + diffuse * max(0, n.l)).
struct Lighting {
    Eigen::Vector3d towardsLight = Eigen::Vector3d(-0.3, -0.6, -0.75).normalized();
    double ambient = 0.45;
    double diffuse = 0.6;
    std::function<double(double)> intensity;  // empty: constant 1
};

// A textured back wall (plane z = depth) behind everything: low-saturation grey blotches
// so that no background pixel falls into a target's colour class.
struct Background {
    double depth = 6.0;
    std::array<float, 3> albedo{0.42f, 0.42f, 0.40f};
    float textureContrast = 0.25f;  // relative amplitude of the blotches
    double textureScale = 0.15;     // metres per blotch
};

struct Scene {
    std::vector<SceneObject> objects;
    Lighting lighting;
    Background background;
};

// Geometry of one object at one instant, ready for ray casting.
struct PlacedShape {
    ShapeKind kind = ShapeKind::kSphere;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    double radius = 0;
    Eigen::Vector3d halfSize = Eigen::Vector3d::Zero();
    double boundingRadius = 0;
};

PlacedShape place(const SceneObject& object, double timeSeconds);

// Ray o + s*d (d need not be unit length). Returns the smallest s > 0 where the ray
// enters the shape, or a negative number for a miss; `normal` is the outward unit normal.
double intersect(const PlacedShape& shape, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, Eigen::Vector3d* normal);

// Radiance of the back wall's texture at a wall point (before lighting intensity).
std::array<float, 3> wallRadiance(const Background& background, const Lighting& lighting,
                                  double x, double y);

}  // namespace st::render
