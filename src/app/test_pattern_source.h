#pragma once

#include <array>
#include <string>
#include <vector>

#include "capture/frame_source.h"
#include "core/image.h"

namespace st {

// A camera that needs no device: coloured discs circling in front of a grey wall, seen
// by one camera of an ideal rectified rig (focal length fx = width * 0.8 px, baseline
// 0.1 m; the right camera is 0.1 m to the left's +x). It paces itself at `fps`
// (0: as fast as the consumer takes frames) and ends after `frames` frames (0: never).
// Used for the daemon's self-test configuration and the tests of the daemon itself; the
// stereo sequences with ground truth for accuracy come from src/render.
class TestPatternSource : public FrameSource {
public:
    struct Options {
        std::string name = "test-pattern";
        bool right = false;
        int width = 640, height = 480;
        PixelFormat format = PixelFormat::kYuyv;  // kYuyv, kRgb24, kBgr24 or kGrey
        int fps = 30;
        int64_t frames = 0;
        int buffers = 4;
        int discs = 5;
    };

    explicit TestPatternSource(const Options& options);

    [[nodiscard]] int start() override;
    void stop() override;
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override { return counters_; }
    std::string_view name() const override { return options_.name; }

    // Disc colours, in order (RGB); the config of the self-test names them.
    static std::array<uint8_t, 3> discColour(int i);
    // Where disc i is at frame n, in the left camera's frame (metres).
    static std::array<double, 3> discPosition(int i, int64_t n);
    static constexpr double kBaselineM = 0.1;
    static constexpr double kFocalFactor = 0.8;  // fx = fy = width * factor

private:
    void render(Image& image, int64_t n) const;

    Options options_;
    std::vector<Image> images_;
    std::vector<bool> busy_;
    int64_t produced_ = 0;
    int64_t startNs_ = 0;
    bool streaming_ = false;
    SourceCounters counters_;
};

}  // namespace st
