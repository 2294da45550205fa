#include "app/stages.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "app/test_pattern_source.h"
#include "app/text_sinks.h"
#ifdef STEREOTRACK_HAVE_VISION
#include "app/vision_processor.h"
#endif
#ifdef STEREOTRACK_HAVE_LINK
#include "app/link_sinks.h"
#endif
#ifdef STEREOTRACK_HAVE_REPLAY
#include "capture/stereo_replay.h"
#endif
#ifdef STEREOTRACK_HAVE_V4L2
#include "capture/v4l2_source.h"
#endif
#ifdef STEREOTRACK_HAVE_LIBCAMERA
#include "capture/libcamera_source.h"
#endif
#ifdef STEREOTRACK_HAVE_ARAVIS
#include "capture/aravis_source.h"
#endif

namespace st {

namespace {

std::unique_ptr<FrameSource> makeTestPattern(const CameraConfig& c, int side, const std::string& key,
                                             const Config& config, std::string& error) {
    TestPatternSource::Options o;
    o.name = c.name;
    o.right = side == 1;
    o.width = c.width;
    o.height = c.height;
    o.format = c.format;
    o.fps = c.paced ? c.fps : 0;
    o.frames = c.frames;
    o.buffers = c.buffers;
    o.discs = c.discs;
    if (c.format != PixelFormat::kYuyv && c.format != PixelFormat::kRgb24 &&
        c.format != PixelFormat::kBgr24 && c.format != PixelFormat::kGrey) {
        error = config.file + ": " + key + ".format: the test pattern renders yuyv, rgb24, bgr24 or grey";
        return nullptr;
    }
    return std::make_unique<TestPatternSource>(o);
}

#ifdef STEREOTRACK_HAVE_REPLAY
// A recorded or rendered sequence: a folder of images (optionally matching `pattern`) or
// a video file. Both sides share one time origin so that their frames pair exactly.
std::unique_ptr<FrameSource> makeReplay(const CameraConfig& c, const std::shared_ptr<ReplayEpoch>& epoch) {
    ReplayOptions o;
    o.fps = c.fps;
    o.realTime = c.paced;
    o.loop = c.loop;
    o.buffers = c.buffers;
    o.preload = c.preload;
    o.epoch = epoch;
    if (std::filesystem::is_directory(c.device)) return openImageFolder(c.device, c.pattern, o);
    return openVideoFile(c.device, o);
}
#endif

#ifdef STEREOTRACK_HAVE_V4L2
std::unique_ptr<FrameSource> makeV4l2(const CameraConfig& c, const std::string& key, const Config& config,
                                      std::string& error) {
    V4l2Config v;
    v.device = c.device;
    v.width = c.width;
    v.height = c.height;
    v.fps = c.fps;
    v.buffers = std::min(c.buffers, V4l2Source::kMaxBuffers);
    switch (c.format) {
        case PixelFormat::kYuyv: v.format = V4l2Format::kYuyv; break;
        case PixelFormat::kGrey: v.format = V4l2Format::kGrey; break;
        case PixelFormat::kRgb24: v.format = V4l2Format::kRgb24; break;
        case PixelFormat::kNv12: v.format = V4l2Format::kNv12; break;
        default:
            error = config.file + ": " + key + ".format: V4L2 cameras deliver yuyv, grey, rgb24 or nv12, got " +
                    std::string(name(c.format));
            return nullptr;
    }
    return std::make_unique<V4l2Source>(v);
}
#endif

#ifdef STEREOTRACK_HAVE_LIBCAMERA
std::unique_ptr<FrameSource> makeLibcamera(const CameraConfig& c) {
    LibcameraConfig l;
    l.cameraId = c.device;
    l.format = c.format;
    l.width = c.width;
    l.height = c.height;
    l.fps = c.fps;
    l.buffers = std::min(c.buffers, LibcameraSource::kMaxBuffers);
    return std::make_unique<LibcameraSource>(l);
}
#endif

#ifdef STEREOTRACK_HAVE_ARAVIS
std::unique_ptr<FrameSource> makeAravis(const CameraConfig& c) {
    AravisConfig a;
    a.camera = c.device;
    a.format = c.format;
    a.width = c.width;
    a.height = c.height;
    a.frameRate = c.fps;
    a.buffers = c.buffers;
    return std::make_unique<AravisSource>(a);
}
#endif

}  // namespace

std::array<std::unique_ptr<FrameSource>, 2> makeSources(const Config& config, std::string& error) {
    std::array<std::unique_ptr<FrameSource>, 2> sources;
#ifdef STEREOTRACK_HAVE_REPLAY
    auto epoch = std::make_shared<ReplayEpoch>();
#endif
    for (int side = 0; side < 2; ++side) {
        const CameraConfig& c = config.cameras[size_t(side)];
        const std::string key = "camera[" + std::to_string(side) + "]";
        std::unique_ptr<FrameSource> s;
        switch (c.kind) {
            case CameraKind::kTestPattern: s = makeTestPattern(c, side, key, config, error); break;
#ifdef STEREOTRACK_HAVE_REPLAY
            case CameraKind::kReplay: s = makeReplay(c, epoch); break;
#endif
#ifdef STEREOTRACK_HAVE_V4L2
            case CameraKind::kV4l2: s = makeV4l2(c, key, config, error); break;
#endif
#ifdef STEREOTRACK_HAVE_LIBCAMERA
            case CameraKind::kLibcamera: s = makeLibcamera(c); break;
#endif
#ifdef STEREOTRACK_HAVE_ARAVIS
            case CameraKind::kAravis: s = makeAravis(c); break;
#endif
            default:
                error = config.file + ": " + key + ".source: \"" + toString(c.kind) +
                        "\" cameras are not built into this stereotrack";
        }
        if (!s) return {};
        sources[size_t(side)] = std::move(s);
    }
    return sources;
}

std::string startError(const FrameSource& source) {
#ifdef STEREOTRACK_HAVE_REPLAY
    if (const auto* r = dynamic_cast<const ReplaySource*>(&source); r && !r->error().empty()) return r->error();
#endif
#ifdef STEREOTRACK_HAVE_V4L2
    if (const auto* v = dynamic_cast<const V4l2Source*>(&source); v && !v->lastError().empty()) return v->lastError();
#endif
#ifdef STEREOTRACK_HAVE_ARAVIS
    if (const auto* a = dynamic_cast<const AravisSource*>(&source); a && !a->error().empty()) return a->error();
#endif
    (void)source;
    return {};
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
#ifdef STEREOTRACK_HAVE_LINK
    if (config.can.enabled) {
        auto s = openCanSink(config.can, error);
        if (!s) {
            error = config.file + ": " + error;
            return {};
        }
        sinks.push_back(std::move(s));
    }
    if (config.serial.enabled) {
        auto s = openSerialSink(config.serial, error);
        if (!s) {
            error = config.file + ": " + error;
            return {};
        }
        sinks.push_back(std::move(s));
    }
#else
    if (config.can.enabled || config.serial.enabled) {
        error = config.file + ": output.can/output.serial: the link library is not built into this stereotrack";
        return {};
    }
#endif
    return sinks;
}

PipelineOptions pipelineOptions(const Config& config) {
    PipelineOptions o;
    o.queueDepth = config.queueDepth;
    const int buffers = std::min(config.cameras[0].buffers, config.cameras[1].buffers);
    o.pairerDepth = std::clamp(buffers - config.queueDepth - 2, 1, 4);
    o.realtimePriority = config.realtimePriority;
    o.captureCpu = {config.cameras[0].cpu, config.cameras[1].cpu};
    o.processingCpu = config.processingCpu;
    o.outputCpu = config.outputCpu;
    o.pairToleranceNs = config.pairToleranceNs;
    // Two unpaced recorded inputs: process every frame as fast as possible.
    o.lossless = !config.cameras[0].paced && !config.cameras[1].paced;
    return o;
}

}  // namespace st
