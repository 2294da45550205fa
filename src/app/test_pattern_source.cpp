#include "app/test_pattern_source.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "core/clock.h"

namespace st {

TestPatternSource::TestPatternSource(const Options& options) : options_(options) {}

std::array<uint8_t, 3> TestPatternSource::discColour(int i) {
    static const std::array<uint8_t, 3> kColours[] = {
        {220, 30, 30}, {30, 200, 40}, {30, 60, 220}, {230, 210, 20}, {210, 40, 200},
        {20, 200, 210}, {240, 130, 20}, {140, 60, 20}};
    return kColours[i % 8];
}

std::array<double, 3> TestPatternSource::discPosition(int i, int64_t n) {
    const double t = double(n) / 30.0;
    // five discs evenly around the loop; discs 5..7 run between them
    const double phase = i * 2.0 * M_PI / 5.0 + (i >= 5 ? M_PI / 5.0 : 0.0);
    return {0.25 * std::cos(0.5 * t + phase), 0.15 * std::sin(0.7 * t + phase),
            1.2 + 0.3 * std::sin(0.3 * t + phase)};
}

int TestPatternSource::start() {
    const PixelFormat f = options_.format;
    if (f != PixelFormat::kYuyv && f != PixelFormat::kRgb24 && f != PixelFormat::kBgr24 &&
        f != PixelFormat::kGrey)
        return -EINVAL;
    if (images_.empty()) {
        for (int i = 0; i < options_.buffers; ++i) images_.emplace_back(options_.width, options_.height, f);
        busy_.assign(size_t(options_.buffers), false);
    }
    streaming_ = true;
    // Frames tick on a grid of whole frame periods of CLOCK_MONOTONIC, so two test
    // pattern cameras behave like a hardware-triggered pair whatever their start order.
    const int64_t now = monotonicNs();
    const int64_t period = options_.fps > 0 ? 1'000'000'000LL / options_.fps : 1;
    startNs_ = (now / period + 1) * period;
    return 0;
}

void TestPatternSource::stop() { streaming_ = false; }

int TestPatternSource::next(Frame& frame, int timeoutMs) {
    if (!streaming_) return -ENODEV;
    if (options_.frames > 0 && produced_ >= options_.frames) return -EPIPE;
    const int64_t due = options_.fps > 0 ? startNs_ + produced_ * 1'000'000'000LL / options_.fps : 0;
    const int64_t now = monotonicNs();
    if (due > now) {
        const int64_t wait = std::min<int64_t>(due - now, int64_t(timeoutMs) * 1'000'000);
        timespec ts{time_t(wait / 1'000'000'000), long(wait % 1'000'000'000)};
        nanosleep(&ts, nullptr);
        if (monotonicNs() < due) return -ETIMEDOUT;
    }
    const auto freeBuffer = std::find(busy_.begin(), busy_.end(), false);
    if (freeBuffer == busy_.end()) {
        // all buffers are out: a driver would drop this frame
        ++produced_;
        ++counters_.dropped;
        return -ETIMEDOUT;
    }
    const int index = int(freeBuffer - busy_.begin());
    // Unpaced (fps 0, replay at full speed): a virtual 30 Hz clock, identical for both
    // cameras, so pairs still match by timestamp.
    frame.timestampNs = options_.fps > 0 ? due : produced_ * (1'000'000'000LL / 30);
    frame.sequence = options_.fps > 0 ? uint64_t(due / (1'000'000'000LL / options_.fps)) : uint64_t(produced_);
    // Paced, the scene is that of the frame's time slot (its trigger count), as a real
    // one would be: the two cameras start a fraction of a frame apart, so their own frame
    // counts may differ by one for the same slot, and a pair (matched by trigger count)
    // would show the discs one frame apart (the stereo check read 1.8 px of row spread).
    render(images_[size_t(index)], options_.fps > 0 ? int64_t(frame.sequence) : produced_);
    busy_[size_t(index)] = true;
    frame.image = images_[size_t(index)].view();
    frame.handoverNs = monotonicNs();
    frame.bufferId = index;
    frame.hasTriggerCount = true;
    frame.triggerCount = uint32_t(frame.sequence);
    ++produced_;
    ++counters_.delivered;
    return 0;
}

void TestPatternSource::release(const Frame& frame) {
    if (frame.bufferId >= 0 && size_t(frame.bufferId) < busy_.size()) busy_[size_t(frame.bufferId)] = false;
}

void TestPatternSource::render(Image& image, int64_t n) const {
    const int w = options_.width, h = options_.height;
    const PixelFormat f = options_.format;
    // background: mid grey
    for (int y = 0; y < h; ++y) {
        uint8_t* row = image.mutableRow(y);
        if (f == PixelFormat::kYuyv) {
            for (int x = 0; x < 2 * w; x += 2) row[x] = 110, row[x + 1] = 128;
        } else {
            std::memset(row, 110, size_t(w * bytesPerPixel(f)));
        }
    }
    const double fx = w * kFocalFactor, cx = w / 2.0, cy = h / 2.0;
    for (int i = 0; i < options_.discs; ++i) {
        std::array<double, 3> p = discPosition(i, n);
        if (options_.right) p[0] -= kBaselineM;
        const double u = fx * p[0] / p[2] + cx, v = fx * p[1] / p[2] + cy;
        const double radius = fx * 0.02 / p[2];
        const auto rgb = discColour(i);
        const int yy = (66 * rgb[0] + 129 * rgb[1] + 25 * rgb[2] + 128) / 256 + 16;
        const int uu = (-38 * rgb[0] - 74 * rgb[1] + 112 * rgb[2] + 128) / 256 + 128;
        const int vv = (112 * rgb[0] - 94 * rgb[1] - 18 * rgb[2] + 128) / 256 + 128;
        const int x0 = std::max(0, int(u - radius) & ~1), x1 = std::min(w - 1, int(u + radius) + 1);
        const int y0 = std::max(0, int(v - radius)), y1 = std::min(h - 1, int(v + radius) + 1);
        for (int y = y0; y <= y1; ++y) {
            uint8_t* row = image.mutableRow(y);
            for (int x = x0; x <= x1; ++x) {
                // pixel centres at integer coordinates, as OpenCV and CameraIntrinsics
                const double dx = x - u, dy = y - v;
                if (dx * dx + dy * dy > radius * radius) continue;
                switch (f) {
                    case PixelFormat::kYuyv:
                        row[2 * x] = uint8_t(yy);
                        row[2 * x + 1] = uint8_t((x & 1) ? vv : uu);
                        break;
                    case PixelFormat::kRgb24:
                        std::memcpy(row + 3 * x, rgb.data(), 3);
                        break;
                    case PixelFormat::kBgr24:
                        row[3 * x] = rgb[2], row[3 * x + 1] = rgb[1], row[3 * x + 2] = rgb[0];
                        break;
                    default:
                        row[x] = uint8_t(yy);
                }
            }
        }
    }
}

}  // namespace st
