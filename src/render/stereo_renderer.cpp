#include "render/stereo_renderer.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <memory>
#include <cmath>
#include <random>
#include <stdexcept>

namespace st::render {
namespace {

uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

double radicalInverse(uint32_t k, uint32_t base) {
    double inv = 1.0 / base, f = inv, r = 0;
    while (k) {
        r += f * (k % base);
        k /= base;
        f *= inv;
    }
    return r;
}

// Inclusive pixel bounds; x1 < x0 means empty.
struct PixelBox {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    bool empty() const { return x1 < x0 || y1 < y0; }
    void add(const PixelBox& b) {
        if (b.empty()) return;
        if (empty()) {
            *this = b;
            return;
        }
        x0 = std::min(x0, b.x0);
        y0 = std::min(y0, b.y0);
        x1 = std::max(x1, b.x1);
        y1 = std::max(y1, b.y1);
    }
};

// Pixel bounds of a set of outline points (camera frame), plus a margin; points beyond
// every ray the image has push the bounds to that image border.
PixelBox boundsOfOutline(const Eigen::Vector3d* points, int count, const RayTable& table) {
    const CameraIntrinsics& cam = table.camera();
    double u0 = 1e300, v0 = 1e300, u1 = -1e300, v1 = -1e300;
    for (int j = 0; j < count; ++j) {
        const Eigen::Vector3d& p = points[j];
        const double x = p.x() / p.z(), y = p.y() / p.z(), r = std::hypot(x, y);
        double u = 0, v = 0;
        if (r > table.maxNormalisedRadius() * 1.02) {
            u = cam.cx + 1e5 * x / r;
            v = cam.cy + 1e5 * y / r;
        } else {
            cam.project({p.x(), p.y(), p.z()}, u, v);
        }
        u0 = std::min(u0, u), u1 = std::max(u1, u);
        v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    constexpr double kMargin = 2.0;
    PixelBox b;
    b.x0 = int(std::max(0.0, std::floor(u0 - kMargin)));
    b.y0 = int(std::max(0.0, std::floor(v0 - kMargin)));
    b.x1 = int(std::min(double(cam.width - 1), std::ceil(u1 + kMargin)));
    b.y1 = int(std::min(double(cam.height - 1), std::ceil(v1 + kMargin)));
    return b;
}

// Pixels that can see any part of the shape. A sphere's silhouette is the projection of
// its tangent circle; a box's image lies inside the projection of its edges (the map from
// rays to pixels is continuous and one-to-one where the table is valid). Both outlines
// are sampled densely enough that the margin covers the curvature between samples.
PixelBox projectedBounds(const PlacedShape& shape, const RigidTransform& leftToCamera,
                         const RayTable& table) {
    const CameraIntrinsics& cam = table.camera();
    const PixelBox full{0, 0, cam.width - 1, cam.height - 1};
    auto toCamera = [&](const Eigen::Vector3d& p) {
        const auto c = leftToCamera.apply({p.x(), p.y(), p.z()});
        return Eigen::Vector3d(c[0], c[1], c[2]);
    };
    const Eigen::Vector3d centre = toCamera(shape.centre);
    const double radius = shape.boundingRadius * 1.01;
    if (centre.z() + radius <= 1e-3) return PixelBox{};  // wholly behind the camera
    const double dist = centre.norm();
    if (dist <= radius * 1.001 || centre.z() - radius <= 1e-3) return full;
    constexpr int kOutline = 48;
    Eigen::Vector3d points[kOutline];
    if (shape.kind == ShapeKind::kBox) {
        // 12 edges, 4 points each (corners included).
        int count = 0;
        for (int axis = 0; axis < 3; ++axis) {
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            for (int corner = 0; corner < 4; ++corner) {
                Eigen::Vector3d local;
                local[a1] = (corner & 1 ? 1 : -1) * shape.halfSize[a1];
                local[a2] = (corner & 2 ? 1 : -1) * shape.halfSize[a2];
                for (int step = 0; step < 4; ++step) {
                    local[axis] = (-1 + 2.0 * step / 3) * shape.halfSize[axis];
                    points[count++] = toCamera(shape.centre + shape.rotation * local);
                }
            }
        }
        return boundsOfOutline(points, count, table);
    }
    const Eigen::Vector3d w = centre / dist;
    const Eigen::Vector3d q = centre - w * (radius * radius / dist);
    const double rho = radius * std::sqrt(dist * dist - radius * radius) / dist;
    Eigen::Vector3d e1 = w.cross(std::abs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX()
                                                       : Eigen::Vector3d::UnitY());
    e1.normalize();
    const Eigen::Vector3d e2 = w.cross(e1);
    for (int j = 0; j < kOutline; ++j) {
        const double a = 2 * M_PI * j / kOutline;
        points[j] = q + rho * (std::cos(a) * e1 + std::sin(a) * e2);
    }
    return boundsOfOutline(points, kOutline, table);
}

}  // namespace

StereoRenderer::StereoRenderer(Scenario scenario, RenderOptions options)
    : scenario_(std::move(scenario)), options_(options) {
    const StereoRig& rig = scenario_.rig;
    if (scenario_.scene.objects.size() > size_t(kMaxObjects))
        throw std::invalid_argument("scenario '" + scenario_.name + "': more than 32 objects");
    if (rig.left.width != rig.right.width || rig.left.height != rig.right.height ||
        rig.left.width <= 0 || rig.left.height <= 0)
        throw std::invalid_argument("scenario '" + scenario_.name +
                                    "': both cameras need the same non-empty image size");
    if (options_.samplesPerPixel < 1) options_.samplesPerPixel = 1;
    const std::vector<SceneObject>& objects = scenario_.scene.objects;
    for (size_t i = 0; i < objects.size(); ++i)
        for (size_t j = 0; j < objects.size(); ++j)
            if (!objects[j].attachedTo.empty() && objects[j].attachedTo == objects[i].name) attached_[i] |= 1u << j;
    tables_[0] = RayTable(rig.left);
    tables_[1] = RayTable(rig.right);
    poses_[1].leftToCamera = rig.leftToRight;
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = rig.leftToRight.R[i];
    const Eigen::Vector3d T(rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]);
    poses_[1].cameraToLeft = R.transpose();
    poses_[1].centreInLeft = -R.transpose() * T;

    const Background& bg = scenario_.scene.background;
    for (int cam = 0; cam < 2; ++cam) {
        std::vector<float>& out = background_[cam];
        out.assign(size_t(width()) * height() * 3, 0.f);
        for (int y = 0; y < height(); ++y) {
            for (int x = 0; x < width(); ++x) {
                double rx, ry;
                if (!tables_[cam].ray(x, y, rx, ry)) continue;
                const Eigen::Vector3d d = poses_[cam].cameraToLeft * Eigen::Vector3d(rx, ry, 1);
                const Eigen::Vector3d& o = poses_[cam].centreInLeft;
                if (d.z() <= 0) continue;
                const double s = (bg.depth - o.z()) / d.z();
                const auto rad = wallRadiance(bg, scenario_.scene.lighting, o.x() + s * d.x(),
                                              o.y() + s * d.y());
                float* p = &out[(size_t(y) * width() + x) * 3];
                p[0] = rad[0], p[1] = rad[1], p[2] = rad[2];
            }
        }
    }
    std::mt19937_64 rng(0x5EED);
    std::normal_distribution<float> normal(0.f, 1.f);
    noise_.resize(1 << 12);  // small enough to stay in L1
    for (float& g : noise_) g = float(options_.noiseSigma) * normal(rng) + 0.5f;
    const int n = options_.samplesPerPixel;
    for (int k = 0; k < n; ++k) {
        const double sx = (k + 0.5) / n;
        const double sy = std::fmod(radicalInverse(k, 2) + 0.5 / n, 1.0);
        const double st = std::fmod(radicalInverse(k, 3) + 0.5 / n, 1.0) - 0.5;
        samples_.push_back({float(sx), float(sy), float(st)});
    }
}

FrameTruth StereoRenderer::truth(int frame) const {
    FrameTruth t;
    for (int cam = 0; cam < 2; ++cam) renderCamera(cam, frame, nullptr, nullptr, t);
    return t;
}

void StereoRenderer::render(int frame, Image& left, Image& right, FrameTruth* truth,
                            Plane* leftLabels, Plane* rightLabels) const {
    for (Image* img : {&left, &right})
        if (img->width() != width() || img->height() != height() ||
            img->format() != PixelFormat::kRgb24)
            *img = Image(width(), height(), PixelFormat::kRgb24);  // set-up, not per frame
    FrameTruth local;
    FrameTruth& t = truth ? *truth : local;
    renderCamera(0, frame, &left, leftLabels, t);
    renderCamera(1, frame, &right, rightLabels, t);
}

void StereoRenderer::renderView(int camera, int frame, Image& image, FrameTruth* truth, Plane* labels) const {
    if (camera < 0 || camera > 1) throw std::out_of_range("renderView: camera must be 0 (left) or 1 (right)");
    if (image.width() != width() || image.height() != height() || image.format() != PixelFormat::kRgb24)
        image = Image(width(), height(), PixelFormat::kRgb24);  // set-up, not per frame
    FrameTruth local;
    renderCamera(camera, frame, &image, labels, truth ? *truth : local);
}

namespace {

// The work of rendering one camera's image of one frame, in passes over the pixels
// inside the objects' projected bounds.
class CameraFrame {
public:
    struct Inputs {
        const Scenario& scenario;
        const RayTable& table;
        Eigen::Matrix3d cameraToLeft;
        Eigen::Vector3d centreInLeft;
        RigidTransform leftToCamera;
        const std::vector<float>& background;
        const std::vector<float>& noise;
        const std::vector<std::array<float, 3>>& samples;
        const std::array<uint32_t, StereoRenderer::kMaxObjects>& attached;  // per object: props attached to it
        double exposure;
        bool cull;
        uint64_t noiseKey;
    };

    CameraFrame(const Inputs& in, int frame)
        : in_(in), objects_(in.scenario.scene.objects), light_(in.scenario.scene.lighting),
          n_(int(objects_.size())), ns_(int(in.samples.size())), W_(in.table.camera().width),
          H_(in.table.camera().height) {
        t0_ = in.scenario.frameTime(frame);
        i0_ = intensity(t0_);
        placeObjects();
    }

    void renderBackground(Image& out) const {
        const float gain = float(255.0 * i0_);
        for (int y = 0; y < H_; ++y) {
            uint8_t* row = out.mutableRow(y);
            const float* b = &in_.background[size_t(y) * W_ * 3];
            for (int x = 0; x < W_; ++x) {
                const uint64_t h = pixelHash(x, y);
                for (int c = 0; c < 3; ++c) row[3 * x + c] = noisyByte(b[3 * x + c] * gain, c, h);
            }
        }
    }

    void castCentres(uint8_t* labels, int labelStride, bool colour);
    void findTouches();
    void supersampleEdges(Image& out) const;
    void writeTruth(int cam, FrameTruth& truth) const;

private:
    double intensity(double t) const { return light_.intensity ? light_.intensity(t) : 1.0; }
    uint64_t pixelHash(int x, int y) const { return splitmix64(in_.noiseKey ^ (size_t(y) * W_ + x)); }
    // Noise values carry the +0.5 of rounding, so a byte is a clamp and a truncation.
    uint8_t noisyByte(float value, int channel, uint64_t h) const {
        const float v = value + in_.noise[(h >> (12 * channel)) & 0xFFF];
        return uint8_t(v <= 0 ? 0.f : (v >= 255.f ? 255.f : v));
    }
    uint8_t labelAt(int x, int y) const { return labels_[size_t(y) * labelStride_ + x]; }
    uint32_t candidatesAt(int x, int y) const {
        uint32_t m = 0;
        for (int i = 0; i < n_; ++i)
            if (x >= boxes_[i].x0 && x <= boxes_[i].x1 && y >= boxes_[i].y0 && y <= boxes_[i].y1)
                m |= 1u << i;
        return m;
    }
    float* centreAt(int x, int y) { return &centreRadiance_[(size_t(y - uy0_) * uw_ + (x - ux0_)) * 3]; }
    const float* centreAt(int x, int y) const {
        return &centreRadiance_[(size_t(y - uy0_) * uw_ + (x - ux0_)) * 3];
    }
    void shade(int object, const Eigen::Vector3d& normal, double gain, double* rad) const {
        const double s = light_.ambient + light_.diffuse * std::max(0.0, normal.dot(light_.towardsLight));
        for (int c = 0; c < 3; ++c) rad[c] += objects_[object].albedo[c] * s * gain;
    }
    // Nearest object along the ray through pixel position (u, v) among `candidates`;
    // `ownMask` gets the objects in front of the props attached to them.
    int nearest(const PlacedShape* shapes, uint32_t candidates, double u, double v,
                Eigen::Vector3d& normal, uint32_t* hitMask = nullptr, uint32_t* ownMask = nullptr) const {
        double rx, ry;
        if (!in_.table.ray(u, v, rx, ry)) return -1;
        const Eigen::Vector3d d = in_.cameraToLeft * Eigen::Vector3d(rx, ry, 1);
        int best = -1;
        double bestS = 1e300;
        std::array<double, 32> depth;
        uint32_t hits = 0;
        for (uint32_t m = candidates; m; m &= m - 1) {
            const int i = std::countr_zero(m);
            Eigen::Vector3d nrm;
            const double s = intersect(shapes[i], in_.centreInLeft, d, &nrm);
            if (s <= 0) continue;
            hits |= 1u << i;
            depth[size_t(i)] = s;
            if (s < bestS) bestS = s, best = i, normal = nrm;
        }
        if (hitMask) *hitMask |= hits;
        if (ownMask)
            for (uint32_t m = hits; m; m &= m - 1) {
                const int i = std::countr_zero(m);
                bool front = true;
                for (uint32_t o = hits & in_.attached[size_t(i)]; o && front; o &= o - 1)
                    front = depth[size_t(i)] < depth[size_t(std::countr_zero(o))];
                if (front) *ownMask |= 1u << i;
            }
        return best;
    }
    void placeObjects();
    void buildSpans();
    int blurBand() const;
    std::vector<uint8_t> uniformMask(int band) const;

    const Inputs& in_;
    const std::vector<SceneObject>& objects_;
    const Lighting& light_;
    const int n_, ns_, W_, H_;
    double t0_ = 0, i0_ = 1;
    std::vector<PlacedShape> mid_, placed_;  // at mid-exposure; per sample (sample-major)
    std::vector<double> sampleIntensity_;
    std::vector<PixelBox> boxes_;
    int ux0_ = 0, uy0_ = 0, ux1_ = -1, uy1_ = -1, uw_ = 0;  // union of the bounds, +1 px
    std::vector<std::pair<int, int>> spans_;                // per row: pixel spans to cast
    std::vector<int> rowFirst_;
    uint8_t* labels_ = nullptr;
    int labelStride_ = 0;
    std::unique_ptr<float[]> centreRadiance_;  // 255-scaled colour of the centre ray
    std::vector<int> silhouette_, visible_;
    std::vector<uint32_t> overlaps_, touches_;
    std::vector<int> ownPx_;
    std::vector<double> ownSumX_, ownSumY_;
};

void CameraFrame::placeObjects() {
    const double span = in_.exposure / in_.scenario.fps;
    mid_.resize(n_);
    placed_.resize(size_t(ns_) * n_);
    sampleIntensity_.resize(ns_);
    boxes_.resize(n_);
    for (int i = 0; i < n_; ++i) {
        mid_[i] = place(objects_[i], t0_);
        boxes_[i] = projectedBounds(mid_[i], in_.leftToCamera, in_.table);
    }
    for (int k = 0; k < ns_; ++k) {
        const double t = t0_ + span * in_.samples[k][2];
        sampleIntensity_[k] = intensity(t);
        for (int i = 0; i < n_; ++i) {
            placed_[size_t(k) * n_ + i] = place(objects_[i], t);
            boxes_[i].add(projectedBounds(placed_[size_t(k) * n_ + i], in_.leftToCamera, in_.table));
        }
    }
    if (!in_.cull)
        for (PixelBox& b : boxes_) b = PixelBox{0, 0, W_ - 1, H_ - 1};
    PixelBox all;
    for (const PixelBox& b : boxes_) all.add(b);
    if (!all.empty()) {
        ux0_ = std::max(0, all.x0 - 1), uy0_ = std::max(0, all.y0 - 1);
        ux1_ = std::min(W_ - 1, all.x1 + 1), uy1_ = std::min(H_ - 1, all.y1 + 1);
    }
    uw_ = ux1_ - ux0_ + 1;
    buildSpans();
}

void CameraFrame::buildSpans() {
    rowFirst_.assign(H_ + 1, 0);
    for (int y = 0; y < H_; ++y) {
        rowFirst_[y] = int(spans_.size());
        const size_t first = spans_.size();
        for (const PixelBox& b : boxes_)
            if (!b.empty() && y >= b.y0 && y <= b.y1) spans_.emplace_back(b.x0, b.x1);
        std::sort(spans_.begin() + first, spans_.end());
        size_t merged = first;
        for (size_t k = first + 1; k < spans_.size(); ++k) {
            if (spans_[k].first <= spans_[merged].second + 1)
                spans_[merged].second = std::max(spans_[merged].second, spans_[k].second);
            else
                spans_[++merged] = spans_[k];
        }
        if (spans_.size() > first) spans_.resize(merged + 1);
    }
    rowFirst_[H_] = int(spans_.size());
}

// One ray through each pixel centre at mid-exposure: labels, the ground-truth counts and
// the colour of pixels well inside one surface.
void CameraFrame::castCentres(uint8_t* labels, int labelStride, bool colour) {
    labels_ = labels;
    labelStride_ = labelStride;
    silhouette_.assign(n_, 0);
    visible_.assign(n_, 0);
    overlaps_.assign(n_, 0);
    touches_.assign(n_, 0);
    ownPx_.assign(n_, 0);
    ownSumX_.assign(n_, 0.0);
    ownSumY_.assign(n_, 0.0);
    if (colour && uw_ > 0) centreRadiance_.reset(new float[size_t(uw_) * (uy1_ - uy0_ + 1) * 3]);
    for (int y = 0; y < H_; ++y) {
        for (int k = rowFirst_[y]; k < rowFirst_[y + 1]; ++k) {
            for (int x = spans_[k].first; x <= spans_[k].second; ++x) {
                uint32_t hit = 0, own = 0;
                Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // set by nearest() on a hit; armhf GCC cannot see that
                const int best = nearest(mid_.data(), candidatesAt(x, y), x, y, normal, &hit, &own);
                for (uint32_t m = hit; m; m &= m - 1) ++silhouette_[std::countr_zero(m)];
                for (uint32_t m = own; m; m &= m - 1) {
                    const int i = std::countr_zero(m);
                    ++ownPx_[i];
                    ownSumX_[i] += x;
                    ownSumY_[i] += y;
                }
                if (std::popcount(hit) > 1)
                    for (uint32_t m = hit; m; m &= m - 1) overlaps_[std::countr_zero(m)] |= hit;
                if (best < 0) continue;
                ++visible_[best];
                labels_[size_t(y) * labelStride_ + x] = uint8_t(best + 1);
                if (colour) {
                    double rad[3] = {0, 0, 0};
                    shade(best, normal, i0_ * 255, rad);
                    float* c = centreAt(x, y);
                    c[0] = float(rad[0]), c[1] = float(rad[1]), c[2] = float(rad[2]);
                }
            }
        }
    }
}

// Visible regions that are 4-adjacent: what a connected-components pass would merge.
void CameraFrame::findTouches() {
    for (int y = uy0_; y <= uy1_; ++y)
        for (int x = ux0_; x <= ux1_; ++x) {
            const int a = labelAt(x, y);
            if (!a) continue;
            const int right = x + 1 < W_ ? labelAt(x + 1, y) : 0, down = y + 1 < H_ ? labelAt(x, y + 1) : 0;
            for (int b : {right, down})
                if (b && b != a) {
                    touches_[a - 1] |= 1u << (b - 1);
                    touches_[b - 1] |= 1u << (a - 1);
                }
        }
}

// How far (pixels) any object's outline moves during the exposure, plus a safety margin.
int CameraFrame::blurBand() const {
    int first = 0, last = 0;
    for (int k = 0; k < ns_; ++k) {
        if (in_.samples[k][2] < in_.samples[first][2]) first = k;
        if (in_.samples[k][2] > in_.samples[last][2]) last = k;
    }
    double blur = 0;
    const CameraIntrinsics& cam = in_.table.camera();
    for (int i = 0; i < n_; ++i) {
        const PlacedShape& a = placed_[size_t(first) * n_ + i];
        const PlacedShape& z = placed_[size_t(last) * n_ + i];
        for (int point = 0; point < 7; ++point) {  // centre and the six face centres
            Eigen::Vector3d offset = Eigen::Vector3d::Zero();
            if (point) offset[(point - 1) / 2] = (point % 2 ? 1 : -1);
            const Eigen::Vector3d pa = a.centre + a.rotation * offset.cwiseProduct(a.halfSize);
            const Eigen::Vector3d pz = z.centre + z.rotation * offset.cwiseProduct(z.halfSize);
            double ua, va, uz, vz;
            if (cam.project(in_.leftToCamera.apply({pa.x(), pa.y(), pa.z()}), ua, va) &&
                cam.project(in_.leftToCamera.apply({pz.x(), pz.y(), pz.z()}), uz, vz))
                blur = std::max(blur, std::hypot(uz - ua, vz - va));
            else if (a.centre != z.centre)
                blur = 1e9;
        }
    }
    // Capped: beyond this an object's interior is treated as seen at mid-exposure only.
    return int(std::min(64.0, std::ceil(blur))) + 2;
}

// Bit 4 set where the (2 band + 1)^2 neighbourhood holds one label: every sub-pixel sample
// at every exposure time sees that one surface. Computed separably: bit 1 for `band`
// equal labels left and right, bit 2 for `band` such pixels above, bit 4 also below.
// Image borders count as label changes.
std::vector<uint8_t> CameraFrame::uniformMask(int band) const {
    const int uh = uy1_ - uy0_ + 1;
    std::vector<uint8_t> mask(size_t(uw_) * uh, 0);
    auto at = [&](int x, int y) -> uint8_t& { return mask[size_t(y - uy0_) * uw_ + (x - ux0_)]; };
    for (int y = uy0_; y <= uy1_; ++y) {
        int run = 0;
        for (int x = ux0_; x <= ux1_; ++x) {
            run = (x > 0 && labelAt(x, y) == labelAt(x - 1, y)) ? run + 1 : 0;
            at(x, y) = run >= band;
        }
        run = 0;
        for (int x = ux1_; x >= ux0_; --x) {
            run = (x + 1 < W_ && labelAt(x, y) == labelAt(x + 1, y)) ? run + 1 : 0;
            at(x, y) = at(x, y) && run >= band;
        }
    }
    std::vector<int> count(uw_, 0);
    for (int y = uy0_; y <= uy1_; ++y)
        for (int x = ux0_; x <= ux1_; ++x) {
            int& c = count[x - ux0_];
            const bool same = y > uy0_ && (at(x, y - 1) & 1) && labelAt(x, y) == labelAt(x, y - 1);
            c = (at(x, y) & 1) ? (same ? c + 1 : 0) : -1;
            if (c >= band) at(x, y) |= 2;
        }
    std::fill(count.begin(), count.end(), 0);
    for (int y = uy1_; y >= uy0_; --y)
        for (int x = ux0_; x <= ux1_; ++x) {
            int& c = count[x - ux0_];
            uint8_t& m = at(x, y);
            const bool same = y < uy1_ && (at(x, y + 1) & 1) && labelAt(x, y) == labelAt(x, y + 1);
            c = (m & 1) ? (same ? c + 1 : 0) : -1;
            if ((m & 2) && c >= band) m |= 4;
        }
    return mask;
}

// Colour of every pixel inside the bounds: the centre ray's where one surface covers the
// whole neighbourhood, otherwise the mean of the stratified (position, time) samples.
void CameraFrame::supersampleEdges(Image& out) const {
    if (uw_ <= 0) return;
    const std::vector<uint8_t> uniform = uniformMask(blurBand());
    for (int y = 0; y < H_; ++y) {
        uint8_t* row = out.mutableRow(y);
        for (int k = rowFirst_[y]; k < rowFirst_[y + 1]; ++k) {
            for (int x = spans_[k].first; x <= spans_[k].second; ++x) {
                const uint64_t h = pixelHash(x, y);
                if (uniform[size_t(y - uy0_) * uw_ + (x - ux0_)] & 4) {
                    if (!labelAt(x, y)) continue;  // background: the first pass's value
                    const float* c = centreAt(x, y);
                    for (int ch = 0; ch < 3; ++ch) row[3 * x + ch] = noisyByte(c[ch], ch, h);
                    continue;
                }
                const uint32_t candidates = candidatesAt(x, y);
                if (!candidates) continue;
                const float* bg = &in_.background[(size_t(y) * W_ + x) * 3];
                double rad[3] = {0, 0, 0};
                int hits = 0;
                for (int s = 0; s < ns_; ++s) {
                    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // set by nearest() on a hit; armhf GCC cannot see that
                    const int best = nearest(&placed_[size_t(s) * n_], candidates, x - 0.5 + in_.samples[s][0],
                                             y - 0.5 + in_.samples[s][1], normal);
                    if (best >= 0) {
                        ++hits;
                        shade(best, normal, sampleIntensity_[s] * 255, rad);
                    } else {
                        for (int c = 0; c < 3; ++c) rad[c] += bg[c] * sampleIntensity_[s] * 255;
                    }
                }
                // A pixel no sample of which hit an object keeps the background pass's
                // value, so culled and full-frame rendering give identical images.
                if (hits)
                    for (int c = 0; c < 3; ++c) row[3 * x + c] = noisyByte(float(rad[c] / ns_), c, h);
            }
        }
    }
}

void CameraFrame::writeTruth(int cam, FrameTruth& truth) const {
    truth.time = t0_;
    truth.illumination = i0_;
    truth.objects.resize(n_);
    for (int i = 0; i < n_; ++i) {
        ObjectTruth& o = truth.objects[i];
        o.centre = mid_[i].centre;
        CameraTruth& ct = o.camera[cam];
        const auto p = in_.leftToCamera.apply({o.centre.x(), o.centre.y(), o.centre.z()});
        ct.inFront = in_.table.camera().project(p, ct.u, ct.v);
        ct.inImage = ct.inFront && ct.u >= -0.5 && ct.v >= -0.5 && ct.u < W_ - 0.5 && ct.v < H_ - 0.5;
        ct.silhouettePx = silhouette_[i];
        ct.visiblePx = visible_[i];
        ct.overlaps = overlaps_[i] & ~(1u << i);
        ct.touches = touches_[i];
        ct.ownPx = ownPx_[i];
        if (ct.ownPx) ct.ownU = ownSumX_[i] / ct.ownPx, ct.ownV = ownSumY_[i] / ct.ownPx;
    }
}

}  // namespace

void StereoRenderer::renderCamera(int cam, int frame, Image* out, Plane* labels,
                                  FrameTruth& truth) const {
    const CameraFrame::Inputs inputs{
        scenario_,
        tables_[cam],
        poses_[cam].cameraToLeft,
        poses_[cam].centreInLeft,
        poses_[cam].leftToCamera,
        background_[cam],
        noise_,
        samples_,
        attached_,
        options_.exposure < 0 ? scenario_.exposure : options_.exposure,
        options_.cullToBounds,
        splitmix64(options_.seed * 0x100000001B3ull + uint64_t(frame) * 2 + uint64_t(cam))};
    CameraFrame work(inputs, frame);
    std::vector<uint8_t> localLabels;
    uint8_t* labelData;
    int labelStride;
    if (labels) {
        if (labels->width() != width() || labels->height() != height()) *labels = Plane(width(), height());
        labelData = labels->view().data;
        labelStride = labels->stride();
        for (int y = 0; y < height(); ++y) std::fill_n(labelData + size_t(y) * labelStride, width(), uint8_t(0));
    } else {
        localLabels.assign(size_t(width()) * height(), 0);
        labelData = localLabels.data();
        labelStride = width();
    }
    if (out) work.renderBackground(*out);
    work.castCentres(labelData, labelStride, out != nullptr);
    work.findTouches();
    if (out) work.supersampleEdges(*out);
    truth.frame = frame;
    work.writeTruth(cam, truth);
}

}  // namespace st::render
