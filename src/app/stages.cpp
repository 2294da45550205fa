#include "app/stages.h"

#include <cstring>

#include "app/test_pattern_source.h"
#include "app/text_sinks.h"
#ifdef STEREOTRACK_HAVE_VISION
#include "app/vision_processor.h"
#endif

namespace st {

std::unique_ptr<FrameSource> makeSource(const Config& config, int side, std::string& error) {
    const CameraConfig& c = config.cameras[size_t(side)];
    const std::string key = "camera[" + std::to_string(side) + "]";
    switch (c.kind) {
        case CameraKind::kTestPattern: {
            TestPatternSource::Options o;
            o.name = c.name;
            o.right = side == 1;
            o.width = c.width;
            o.height = c.height;
            o.format = c.format;
            o.fps = c.fps;
            o.frames = c.frames;
            o.buffers = c.buffers;
            if (c.format != PixelFormat::kYuyv && c.format != PixelFormat::kRgb24 &&
                c.format != PixelFormat::kBgr24 && c.format != PixelFormat::kGrey) {
                error = config.file + ": " + key + ".format: the test pattern renders yuyv, rgb24, bgr24 or grey";
                return nullptr;
            }
            return std::make_unique<TestPatternSource>(o);
        }
        default:
            error = config.file + ": " + key + ".source: \"" + toString(c.kind) +
                    "\" cameras are not built into this stereotrackd";
            return nullptr;
    }
}

namespace {

// Until the vision, track and stereo stages are wired in, every target is reported
// with no fix, so outputs carry honest "lost" states rather than invented positions.
class NoDetectionProcessor : public PairProcessor {
public:
    explicit NoDetectionProcessor(const Config& config) {
        for (const auto& t : config.targets) {
            TargetPose p;
            p.id = uint8_t(names_.size());
            strncpy(p.name.data(), t.name.c_str(), p.name.size() - 1);
            names_.push_back(p);
        }
    }
    void process(const Frame&, const Frame&, PoseBatch& out) override {
        out.count = int(names_.size());
        for (size_t i = 0; i < names_.size(); ++i) out.targets[i] = names_[i];
    }

private:
    std::vector<TargetPose> names_;
};

}  // namespace

std::unique_ptr<PairProcessor> makeProcessor(const Config& config, std::string& error) {
#ifdef STEREOTRACK_HAVE_VISION
    return makeVisionProcessor(config, error);
#else
    (void)error;
    return std::make_unique<NoDetectionProcessor>(config);
#endif
}

std::vector<std::unique_ptr<PoseSink>> makeSinks(const Config& config, std::string& error) {
    std::vector<std::unique_ptr<PoseSink>> sinks;
    if (config.jsonl.enabled) {
        auto s = openTextSink(TextFormat::kJsonl, config.jsonl.path, error);
        if (!s) {
            error = config.file + ": output.jsonl.path: " + error;
            return {};
        }
        sinks.push_back(std::move(s));
    }
    if (config.can.enabled) {
        error = config.file + ": output.can: CAN output is not built into this stereotrackd";
        return {};
    }
    if (config.serial.enabled) {
        error = config.file + ": output.serial: serial output is not built into this stereotrackd";
        return {};
    }
    return sinks;
}

PipelineOptions pipelineOptions(const Config& config) {
    PipelineOptions o;
    o.queueDepth = config.queueDepth;
    o.realtimePriority = config.realtimePriority;
    o.captureCpu = {config.cameras[0].cpu, config.cameras[1].cpu};
    o.processingCpu = config.processingCpu;
    o.outputCpu = config.outputCpu;
    o.pairToleranceNs = config.pairToleranceNs;
    return o;
}

}  // namespace st
