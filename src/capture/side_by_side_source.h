#pragma once

#include <array>
#include <memory>
#include <string>

#include "capture/stereo_source.h"

namespace st {

// One camera or video whose frames hold the left view in their left half and the
// right view in their right half (many USB stereo cameras, recorded stereo video).
// Each frame becomes a pair of ROI views into the same buffer: no copy, skew zero.
// The buffer goes back to the source when the pair is released. Widths are split at
// the largest macropixel-aligned half; an odd last column is ignored.
class SideBySideSource : public StereoSource {
public:
    explicit SideBySideSource(std::unique_ptr<FrameSource> source);
    ~SideBySideSource() override;

    [[nodiscard]] int start() override;
    void stop() override;
    // As StereoSource::next; frames too narrow to split (< 2 aligned columns) are
    // counted as errors and skipped.
    [[nodiscard]] int next(StereoPair& pair, int timeoutMs) override;
    void release(const StereoPair& pair) override;
    StereoCounters counters() const override;
    std::string_view name() const override { return name_; }

    FrameSource& source() { return *source_; }

private:
    static constexpr int kMaxOutstanding = 64;
    struct Outstanding {
        bool used = false;
        Frame whole;  // as the source handed it over, for release()
    };

    std::unique_ptr<FrameSource> source_;
    std::string name_;
    std::array<Outstanding, kMaxOutstanding> outstanding_;
    PairingCounters pairing_;
    SkewStats skew_;
    int lastResult_ = 0;
    uint64_t splitErrors_ = 0;
    bool started_ = false;
};

}  // namespace st
