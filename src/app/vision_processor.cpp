#include "app/vision_processor.h"

#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include "vision/segmenter.h"
#include "vision/teach.h"

namespace st {
namespace {

ColourModel modelOf(const ColourTeach& c) {
    switch (c.kind) {
        case ColourTeach::Kind::kHsi: {
            // config: degrees and 0..1; vision: OpenCV's HSV_FULL scale (hue 0..255)
            HueWindow w;
            w.hueLo = uint8_t(int(c.hue[0] * 256.0 / 360.0) & 255);
            w.hueHi = uint8_t(int(c.hue[1] * 256.0 / 360.0) & 255);
            w.satMin = uint8_t(std::max(1.0, c.saturation[0] * 255.0));
            w.valMin = uint8_t(c.intensity[0] * 255.0);
            w.valMax = uint8_t(c.intensity[1] * 255.0);
            return w;
        }
        default: {
            RgbDistance d;
            d.centre = Rgb{uint8_t(c.rgb[0]), uint8_t(c.rgb[1]), uint8_t(c.rgb[2])};
            d.radius = uint16_t(c.tolerance);
            return d;
        }
    }
}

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
        }
        for (int side = 0; side < 2; ++side) {
            const ImageView& image = side == 0 ? left.image : right.image;
            for (auto& g : groups_) {
                blobs_.clear();
                if (g.segmenter[size_t(side)]->process(image, Rect{}, blobs_) != 0) continue;
                for (const Blob& b : blobs_) {
                    TargetPose& p = out.targets[size_t(g.firstTarget + b.cls)];
                    (side == 0 ? p.seenLeft : p.seenRight) = true;
                    (side == 0 ? p.left : p.right) = {float(b.cx), float(b.cy)};
                }
            }
        }
        for (int i = 0; i < out.count; ++i) {
            TargetPose& p = out.targets[size_t(i)];
            const int seen = int(p.seenLeft) + int(p.seenRight);
            p.state = seen == 2 ? PoseState::kTracked : seen == 1 ? PoseState::kAcquiring : PoseState::kLost;
            p.confidence = float(seen) / 2.0f;
            p.hasPosition = false;
        }
    }

private:
    struct Group {
        int firstTarget = 0;
        std::array<std::unique_ptr<Segmenter>, 2> segmenter;
    };

    void build(const ImageView* firstLeft) {
        for (size_t first = 0; first < config_.targets.size(); first += kMaxClasses) {
            SegmenterConfig sc;
            sc.maxWidth = width_;
            sc.maxHeight = height_;
            for (size_t i = first; i < std::min(config_.targets.size(), first + kMaxClasses); ++i) {
                const TargetConfig& t = config_.targets[i];
                ColourClass cls;
                if (t.colour.kind == ColourTeach::Kind::kClick && firstLeft)
                    cls.model = teachFromClick(*firstLeft, t.colour.click[0], t.colour.click[1]).model;
                else
                    cls.model = modelOf(t.colour);
                cls.filter.minArea = t.minArea;
                cls.filter.largestOnly = true;
                sc.classes.push_back(cls);
            }
            Group g;
            g.firstTarget = int(first);
            for (auto& s : g.segmenter) s = std::make_unique<Segmenter>(sc);
            groups_.push_back(std::move(g));
        }
    }

    Config config_;
    int width_ = 0, height_ = 0;
    std::vector<TargetPose> poses_;
    std::vector<Group> groups_;
    BlobList blobs_{256};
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
