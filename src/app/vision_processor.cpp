#include "app/vision_processor.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include "app/taught_colour.h"
#include "app/test_pattern_source.h"
#include "vision/segmenter.h"
#include "vision/teach.h"
#ifdef STEREOTRACK_HAVE_TRACK
#include "track/tracker.h"
#endif
#ifdef STEREOTRACK_HAVE_STEREO
#include "stereo/calibration_file.h"
#include "stereo/stereo_triangulator.h"
#endif

namespace st {
namespace {

#ifdef STEREOTRACK_HAVE_STEREO
// The ideal rig the test pattern renders (no file: the built-in demo sequence).
StereoCalibration testPatternRig(int width, int height) {
    StereoCalibration c;
    for (CameraIntrinsics* k : {&c.rig.left, &c.rig.right}) {
        k->fx = k->fy = width * TestPatternSource::kFocalFactor;
        k->cx = width / 2.0;
        k->cy = height / 2.0;
        k->width = width;
        k->height = height;
    }
    c.rig.leftToRight.T = {-TestPatternSource::kBaselineM, 0, 0};
    c.source = "(built-in test-pattern rig)";
    return c;
}
#endif

constexpr int kMaxLabels = 4096;

class VisionProcessor : public PairProcessor {
public:
    explicit VisionProcessor(const Config& config) : config_(config) {
        width_ = std::max(config.cameras[0].width, config.cameras[1].width);
        height_ = std::max(config.cameras[0].height, config.cameras[1].height);
        for (size_t i = 0; i < config.targets.size(); ++i) {
            TargetPose p;
            p.id = uint8_t(i);
            strncpy(p.name.data(), config.targets[i].name.c_str(), p.name.size() - 1);
            poses_.push_back(p);
        }
        tracks_.resize(config.targets.size());
        clipped_.resize(config.targets.size());
        use_.resize(config.targets.size());
#ifdef STEREOTRACK_HAVE_STEREO
        CalibrationLoadOptions load;
        load.imageWidth = config.cameras[0].width;
        load.imageHeight = config.cameras[0].height;
        triangulator_ = std::make_unique<StereoTriangulator>(
            config.calibrationFile.empty() ? testPatternRig(load.imageWidth, load.imageHeight)
                                           : loadStereoCalibration(config.calibrationFile, load));
        left_.reserve(config.targets.size());
        right_.reserve(config.targets.size());
        stereo_.resize(config.targets.size() * 2);
#endif
        bool needsClick = false;
        for (const auto& t : config.targets) needsClick |= t.colour.kind == ColourTeach::Kind::kClick;
        if (!needsClick) build(nullptr);
    }

    void process(const Frame& left, const Frame& right, PoseBatch& out) override {
        // Click-taught colours need the first left frame: taught once, here.
        if (groups_.empty()) build(&left.image);
        out.count = int(poses_.size());
        for (size_t i = 0; i < poses_.size(); ++i) {
            TargetPose& p = out.targets[i];
            p = poses_[i];
            p.seenLeft = p.seenRight = false;
            clipped_[i] = {false, false};
        }
#ifdef STEREOTRACK_HAVE_TRACK
        if (trackers_[0]) {
            trackPair(left.image, right.image, out);
            triangulate(out);
            return;
        }
#endif
        for (int side = 0; side < 2; ++side) {
            const ImageView& image = side == 0 ? left.image : right.image;
            for (auto& g : groups_) segmentGroup(g, side, image, out);
        }
        for (int i = 0; i < out.count; ++i) {
            TargetPose& p = out.targets[size_t(i)];
            const int seen = int(p.seenLeft) + int(p.seenRight);
            p.state = seen == 2 ? PoseState::kTracked : seen == 1 ? PoseState::kAcquiring : PoseState::kLost;
            p.confidence = float(seen) / 2.0f;
            p.hasPosition = false;
            use_[size_t(i)] = {p.seenLeft, p.seenRight};
        }
        triangulate(out);
    }

private:
    // The stereo stage: rectify both centroids of each target, gate on the epipolar
    // line and depth range, triangulate (metres, left camera frame).
    void triangulate(PoseBatch& out) {
#ifdef STEREOTRACK_HAVE_STEREO
        left_.clear();
        right_.clear();
        for (int i = 0; i < out.count; ++i) {
            const TargetPose& p = out.targets[size_t(i)];
            // A blob cut by the image border has its centroid pulled inwards: a depth
            // from it would be wrong by up to metres (a near target half out of view), so
            // such a target is reported seen but without a 3-D fix.
            if (clipped_[size_t(i)][0] || clipped_[size_t(i)][1]) continue;
            if (use_[size_t(i)][0]) left_.push_back({uint32_t(i), {p.left[0], p.left[1]}, 0.1});
            if (use_[size_t(i)][1]) right_.push_back({uint32_t(i), {p.right[0], p.right[1]}, 0.1});
        }
        const size_t n = triangulator_->process(left_, right_, stereo_);
        // The window's median and spread take two selections over it (~5 us): not every pair.
        if (pairsSinceCheck_++ % kEpipolarCheckEvery == 0) {
            const EpipolarStats e = triangulator_->health().stats();
            epipolar_.checked = e.window >= triangulator_->health().minSamples();
            epipolar_.drift = e.drift;
            epipolar_.medianPx = e.window ? float(e.median) : 0.0f;
            epipolar_.sigmaPx = e.window ? float(e.sigma) : 0.0f;
        }
        out.epipolar = epipolar_;
        for (size_t k = 0; k < n; ++k) {
            const StereoTarget& s = stereo_[k];
            if (s.status != MatchStatus::kOk || s.id >= uint32_t(out.count)) continue;
            TargetPose& p = out.targets[s.id];
            p.hasPosition = true;
            p.position = {float(s.position[0]), float(s.position[1]), float(s.position[2])};
            p.uncertainty = float(std::sqrt(std::max(0.0, s.covariance[8])));
        }
        for (int i = 0; i < out.count; ++i) {
            TargetPose& p = out.targets[size_t(i)];
            // seen in both images but refused by the epipolar/depth gate: not a fix
            if (p.state == PoseState::kTracked && !p.hasPosition) p.confidence = 0.5f;
        }
#else
        (void)out;
#endif
    }

    struct Group {
        int firstTarget = 0;
        int count = 0;
        std::unique_ptr<Segmenter> segmenter;  // both images: they are processed in turn
    };

    // Where a target was last seen in one image, to segment only a search window
    // around its predicted position instead of the whole frame.
    struct ImageTrack {
        bool found = false;
        float cx = 0, cy = 0, vx = 0, vy = 0;  // centroid and its last step, pixels
        int size = 0;                          // larger side of its last bounding box
    };

    static Rect searchWindow(const ImageTrack& t, const ImageView& image) {
        const float px = t.cx + t.vx, py = t.cy + t.vy;
        const float half = float(t.size) + 12.0f + std::max(std::fabs(t.vx), std::fabs(t.vy));
        // even columns: a YUYV/UYVY window must not split a pixel pair
        const int x0 = std::max(0, int(px - half)) & ~1, y0 = std::max(0, int(py - half));
        const int x1 = std::min(image.width, (int(px + half) + 2) & ~1);
        const int y1 = std::min(image.height, int(py + half) + 1);
        return x1 > x0 && y1 > y0 ? Rect{x0, y0, x1 - x0, y1 - y0} : Rect{0, 0, image.width, image.height};
    }

    void found(int target, int side, const Blob& b, const ImageView& image, PoseBatch& out) {
        TargetPose& p = out.targets[size_t(target)];
        clipped_[size_t(target)][size_t(side)] = b.bbox.x <= 0 || b.bbox.y <= 0 ||
                                                 b.bbox.right() >= image.width || b.bbox.bottom() >= image.height;
        (side == 0 ? p.seenLeft : p.seenRight) = true;
        (side == 0 ? p.left : p.right) = {float(b.cx), float(b.cy)};
        ImageTrack& t = tracks_[size_t(target)][size_t(side)];
        t.vx = t.found ? float(b.cx) - t.cx : 0;
        t.vy = t.found ? float(b.cy) - t.cy : 0;
        t.cx = float(b.cx);
        t.cy = float(b.cy);
        t.size = std::max(b.bbox.width, b.bbox.height);
        t.found = true;
    }

    // Targets seen in the last pair are looked for in their search windows only; when
    // one of the group was lost, the whole frame is segmented once to find it again.
    void segmentGroup(Group& g, int side, const ImageView& image, PoseBatch& out) {
        bool anyLost = false;
        for (int k = 0; k < g.count; ++k) anyLost |= !tracks_[size_t(g.firstTarget + k)][size_t(side)].found;
        Segmenter& seg = *g.segmenter;
        if (anyLost) {
            blobs_.clear();
            for (int k = 0; k < g.count; ++k) tracks_[size_t(g.firstTarget + k)][size_t(side)].found = false;
            if (seg.process(image, Rect{}, blobs_) != 0) return;
            for (const Blob& b : blobs_) found(g.firstTarget + b.cls, side, b, image, out);
            return;
        }
        for (int k = 0; k < g.count; ++k) {
            const int target = g.firstTarget + k;
            ImageTrack& t = tracks_[size_t(target)][size_t(side)];
            blobs_.clear();
            const Blob* best = nullptr;
            if (seg.process(image, searchWindow(t, image), blobs_) == 0)
                for (const Blob& b : blobs_)
                    if (b.cls == k && (!best || b.area > best->area)) best = &b;
            if (best) found(target, side, *best, image, out);
            else t.found = false;
        }
    }

    ColourModel taughtModel(const TargetConfig& t, const ImageView* firstLeft) const {
        if (t.colour.kind == ColourTeach::Kind::kClick && firstLeft)
            return teachFromClick(*firstLeft, t.colour.click[0], t.colour.click[1]).model;
        return colourModelOf(t.colour);
    }

#ifdef STEREOTRACK_HAVE_TRACK
    // The tracker (src/track), one per camera: it segments the search windows itself
    // and keeps identities through crossings of same-coloured targets. Targets of one
    // colour_class share a class; at most kMaxClasses classes (else the per-class
    // search of segmentGroup is used).
    bool buildTrackers(const ImageView* firstLeft) {
        std::vector<std::string> keys;
        std::vector<int> classOf;
        for (size_t i = 0; i < config_.targets.size(); ++i) {
            const TargetConfig& t = config_.targets[i];
            const std::string key = t.colourClass.empty() ? "#" + std::to_string(i) : t.colourClass;
            const auto it = std::find(keys.begin(), keys.end(), key);
            classOf.push_back(int(it - keys.begin()));
            if (it == keys.end()) keys.push_back(key);
        }
        if (keys.size() > size_t(kMaxClasses)) return false;
        for (int side = 0; side < 2; ++side) {
            track::TrackerConfig tc;
            tc.width = config_.cameras[size_t(side)].width;
            tc.height = config_.cameras[size_t(side)].height;
            tc.segmenter.maxWidth = tc.width;
            tc.segmenter.maxHeight = tc.height;
            tc.segmenter.maxLabels = kMaxLabels;
            std::vector<bool> done(keys.size(), false);
            tc.segmenter.classes.resize(keys.size());
            for (size_t i = 0; i < config_.targets.size(); ++i) {
                const TargetConfig& t = config_.targets[i];
                const int c = classOf[i];
                if (!done[size_t(c)]) {
                    tc.segmenter.classes[size_t(c)].model = taughtModel(t, firstLeft);
                    tc.segmenter.classes[size_t(c)].filter.minArea = t.minArea;
                    done[size_t(c)] = true;
                }
                track::TargetSpec spec;
                spec.name = t.name;
                spec.colourClass = c;
                // A click is where the target is in the first left frame: what tells
                // same-coloured targets apart at the start. A target alone in its class
                // is found by its colour in the whole frame instead (the tracker's taught
                // start assumes a small blob and misses a near, large one).
                const bool shared = std::count(classOf.begin(), classOf.end(), c) > 1;
                if (side == 0 && shared && t.colour.kind == ColourTeach::Kind::kClick)
                    spec.taught = track::Point2{double(t.colour.click[0]), double(t.colour.click[1])};
                tc.targets.push_back(spec);
            }
            trackers_[size_t(side)] = std::make_unique<track::Tracker>(tc);
        }
        return true;
    }

    void trackPair(const ImageView& left, const ImageView& right, PoseBatch& out) {
        // a target the tracker says nothing about this frame counts as lost
        std::array<PoseState, 2> stateOf[kMaxTargets];
        std::array<float, 2> confidenceOf[kMaxTargets];
        for (int i = 0; i < out.count; ++i) {
            stateOf[i] = {PoseState::kLost, PoseState::kLost};
            confidenceOf[i] = {0.0f, 0.0f};
        }
        for (int side = 0; side < 2; ++side) {
            const ImageView& image = side == 0 ? left : right;
            for (const track::Observation& o : trackers_[size_t(side)]->update(image)) {
                if (o.id < 0 || o.id >= out.count) continue;
                TargetPose& p = out.targets[size_t(o.id)];
                const bool measured = o.state == track::TargetState::kTracked;
                const bool predicted = o.state == track::TargetState::kPredicted;
                stateOf[o.id][size_t(side)] = measured ? (o.merged ? PoseState::kMerged : PoseState::kTracked)
                                              : predicted ? PoseState::kPredicted : PoseState::kLost;
                confidenceOf[o.id][size_t(side)] = o.confidence;
                if (!measured && !predicted) continue;
                (side == 0 ? p.seenLeft : p.seenRight) = measured;
                (side == 0 ? p.left : p.right) = {float(o.position.x), float(o.position.y)};
                // a blob cut by the border (radius from its expected area) has a biased centroid
                const double r = std::sqrt(double(std::max<int64_t>(o.area, 1)) / M_PI);
                clipped_[size_t(o.id)][size_t(side)] = o.position.x - r < 1 || o.position.y - r < 1 ||
                                                        o.position.x + r > image.width - 2 ||
                                                        o.position.y + r > image.height - 2;
                ImageTrack& t = tracks_[size_t(o.id)][size_t(side)];
                t.found = true;
                t.cx = float(o.position.x);
                t.cy = float(o.position.y);
            }
        }
        for (int i = 0; i < out.count; ++i) {
            TargetPose& p = out.targets[size_t(i)];
            const auto& st = stateOf[i];
            const bool l = st[0] != PoseState::kLost, r = st[1] != PoseState::kLost;
            if (p.seenLeft && p.seenRight)
                p.state = st[0] == PoseState::kMerged || st[1] == PoseState::kMerged ? PoseState::kMerged : PoseState::kTracked;
            else if (l && r)
                p.state = PoseState::kPredicted;
            else if (p.seenLeft || p.seenRight)
                p.state = PoseState::kAcquiring;
            else
                p.state = PoseState::kLost;
            p.confidence = l && r ? std::min(confidenceOf[i][0], confidenceOf[i][1]) : 0.0f;
            p.hasPosition = false;
            // triangulated from measured or predicted centroids alike (state says which)
            use_[size_t(i)] = {l, r};
        }
    }
#endif

    void build(const ImageView* firstLeft) {
#ifdef STEREOTRACK_HAVE_TRACK
        if (buildTrackers(firstLeft)) {
            groups_.push_back(Group{});  // marks "built"
            return;
        }
#endif
        for (size_t first = 0; first < config_.targets.size(); first += kMaxClasses) {
            SegmenterConfig sc;
            sc.maxWidth = width_;
            sc.maxHeight = height_;
            // The labeler's worst case (a label per two pixels, ~10 MiB at VGA, zeroed
            // and so resident) is for arbitrary masks; a colour class after the opening
            // has a few dozen components, and one that overflows this is noise anyway
            // (the overflow is counted, not fatal).
            sc.maxLabels = kMaxLabels;
            for (size_t i = first; i < std::min(config_.targets.size(), first + kMaxClasses); ++i) {
                const TargetConfig& t = config_.targets[i];
                ColourClass cls;
                cls.model = taughtModel(t, firstLeft);
                cls.filter.minArea = t.minArea;
                cls.filter.largestOnly = true;
                sc.classes.push_back(cls);
            }
            Group g;
            g.firstTarget = int(first);
            g.count = int(sc.classes.size());
            g.segmenter = std::make_unique<Segmenter>(sc);
            groups_.push_back(std::move(g));
        }
    }

    Config config_;
    int width_ = 0, height_ = 0;
    std::vector<TargetPose> poses_;
    std::vector<Group> groups_;
    std::vector<std::array<ImageTrack, 2>> tracks_;
    std::vector<std::array<bool, 2>> clipped_;  // blob touches the image border, per side
    std::vector<std::array<bool, 2>> use_;      // centroid to triangulate from, per side
#ifdef STEREOTRACK_HAVE_TRACK
    std::array<std::unique_ptr<track::Tracker>, 2> trackers_;
#endif
    BlobList blobs_{256};
#ifdef STEREOTRACK_HAVE_STEREO
    std::unique_ptr<StereoTriangulator> triangulator_;
    std::vector<TargetObservation> left_, right_;
    std::vector<StereoTarget> stereo_;
    static constexpr uint64_t kEpipolarCheckEvery = 15;
    uint64_t pairsSinceCheck_ = 0;
    PoseBatch::Epipolar epipolar_;
#endif
};

}  // namespace

std::unique_ptr<PairProcessor> makeVisionProcessor(const Config& config, std::string& error) {
    try {
        return std::make_unique<VisionProcessor>(config);
    } catch (const std::exception& e) {
        error = config.file + ": target: " + e.what();
        return nullptr;
    }
}

}  // namespace st
