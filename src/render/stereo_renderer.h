#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/ray_table.h"
#include "render/scenario.h"

namespace st::render {

// Exact ground truth of one object in one camera at mid-exposure.
struct CameraTruth {
    double u = 0, v = 0;      // projection of the object's centre (distorted pixels)
    bool inFront = false;     // centre in front of the camera (u, v meaningful)
    bool inImage = false;     // projection inside the image
    int silhouettePx = 0;     // pixels whose centre ray hits the object at any depth
    int visiblePx = 0;        // of those, pixels where it is the nearest surface
    uint32_t overlaps = 0;    // bit j: silhouettes of this object and object j share a pixel
    uint32_t touches = 0;     // bit j: visible regions overlap or are 4-adjacent
    // The object's own region: its silhouette less what the props attached to it hide
    // (a foot's own leg, the gripper's body), i.e. what a perfect segmentation would see
    // of it if nothing else were there; its centroid is where a centroid tracker should
    // put it while it overlaps a look-alike or something passes in front of it.
    int ownPx = 0;
    double ownU = 0, ownV = 0;  // centroid of the own region (meaningful when ownPx > 0)
    double visibleFraction() const { return silhouettePx ? double(visiblePx) / silhouettePx : 0; }
    bool fullyOccluded() const { return visiblePx == 0; }
};

struct ObjectTruth {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // left camera frame, metres
    std::array<CameraTruth, 2> camera;                 // [0] left, [1] right
};

struct FrameTruth {
    int frame = 0;
    double time = 0;                  // seconds, mid-exposure
    double illumination = 1;          // lighting intensity at mid-exposure
    std::vector<ObjectTruth> objects; // scenario.scene.objects order
};

struct RenderOptions {
    double noiseSigma = 2.0;   // Gaussian sensor noise per channel, grey levels
    int samplesPerPixel = 4;   // stratified sub-pixel positions, each at its own exposure time
    double exposure = -1;      // <0: the scenario's; 0: no motion blur
    uint64_t seed = 1;
    bool cullToBounds = true;  // ray-cast only inside objects' projected bounds (tests turn off)
};

// Renders a scenario frame by frame. Frames are independent (noise is a hash of seed,
// frame, camera and pixel), so any frame can be rendered alone, in any order, on any
// thread: render() is const and thread-safe.
class StereoRenderer {
public:
    static constexpr int kMaxObjects = 32;  // overlap masks are 32-bit

    StereoRenderer(Scenario scenario, RenderOptions options = {});

    const Scenario& scenario() const { return scenario_; }
    const RenderOptions& options() const { return options_; }
    const RayTable& rayTable(int camera) const { return tables_[camera]; }
    int width() const { return scenario_.rig.left.width; }
    int height() const { return scenario_.rig.left.height; }

    // Renders frame `frame` into RGB24 images of the rig's size (allocated by the caller
    // once). Optional outputs: ground truth, and label planes holding 1 + the index of the
    // object visible at each pixel centre (0: background) - an ideal segmentation.
    void render(int frame, Image& left, Image& right, FrameTruth* truth = nullptr,
                Plane* leftLabels = nullptr, Plane* rightLabels = nullptr) const;

    // One camera's image (0 left, 1 right) of frame `frame`, identical to that camera's
    // image from render(), at half the cost when only one camera is needed. `truth`
    // gets the 3-D centres and this camera's entries; `labels` as render()'s.
    void renderView(int camera, int frame, Image& image, FrameTruth* truth = nullptr, Plane* labels = nullptr) const;

    // Ground truth alone (still ray-casts the objects' bounds for visibility counts).
    FrameTruth truth(int frame) const;

private:
    struct CameraPose {
        Eigen::Matrix3d cameraToLeft = Eigen::Matrix3d::Identity();  // rotation
        Eigen::Vector3d centreInLeft = Eigen::Vector3d::Zero();
        RigidTransform leftToCamera;
    };
    void renderCamera(int camera, int frame, Image* out, Plane* labels, FrameTruth& truth) const;

    Scenario scenario_;
    RenderOptions options_;
    std::array<RayTable, 2> tables_;
    std::array<CameraPose, 2> poses_;
    std::array<std::vector<float>, 2> background_;  // linear RGB per pixel at intensity 1
    std::vector<float> noise_;                      // Gaussian noise samples (+0.5 rounding)
    std::vector<std::array<float, 3>> samples_;     // sub-pixel x, y and time offset
    std::array<uint32_t, kMaxObjects> attached_{};  // per object: bit j, object j is attached to it
};

}  // namespace st::render
