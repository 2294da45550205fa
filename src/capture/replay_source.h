#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "capture/frame_source.h"
#include "capture/image_file_decoder.h"

namespace st {

// A common time origin for the sources of one replayed rig, so that their timestamps
// agree exactly: the first source to start fixes it.
class ReplayEpoch {
public:
    int64_t get();  // CLOCK_MONOTONIC ns, fixed on first call
    void reset();

private:
    std::mutex mutex_;
    int64_t ns_ = 0;
};

struct ReplayOptions {
    // Frame rate of the recording where the media carries no timestamps (image
    // folders) or none usable.
    double fps = 30.0;
    // true: hand frames over at the recorded pace, like a live camera; false: as fast
    // as they are taken. Timestamps follow the recording's timeline either way, so
    // tracking sees the recorded motion.
    bool realTime = true;
    bool loop = false;     // start again after the last frame instead of ending
    int buffers = 4;       // decode buffers; the consumer may hold this many frames
    // Decode every frame at start(): then next() does no file I/O and no decoding.
    bool preload = false;
    size_t maxPreloadBytes = size_t(1) << 30;
    std::shared_ptr<ReplayEpoch> epoch;  // null: the origin is this source's start()
};

// Base of the replay FrameSources: pacing, timestamps, sequence numbers, buffers,
// looping and end of sequence. Frames are numbered from 0 and carry their number as
// trigger count too, so two replayed cameras pair by frame index.
class ReplaySource : public FrameSource {
public:
    ~ReplaySource() override;

    // 0; -ENOENT / -EINVAL / -ENOTSUP / -ENOMEM (preload too large): error() says why.
    [[nodiscard]] int start() override;
    void stop() override;
    // 0, -ETIMEDOUT (real-time pacing: the next frame is not due yet), -EPIPE (end of
    // the sequence, repeated on later calls), -ENOBUFS (the consumer holds every
    // buffer). Unreadable frames are skipped and counted as errors (error() tells).
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override { return counters_; }
    std::string_view name() const override { return name_; }

    const std::string& error() const { return error_; }
    const ImageFileInfo& format() const { return format_; }

protected:
    ReplaySource(std::string name, const ReplayOptions& options);

    // Opens the media and tells the format all its frames share. 0 or -errno.
    virtual int openMedia(ImageFileInfo& format, std::string& error) = 0;
    virtual void closeMedia() = 0;
    // Decodes the next frame into `into` and tells where it sits in the media: its
    // index (counted also for frames that fail, so skipped frames leave a gap in the
    // sequence numbers as a driver's drops do) and its time in the recording (-1: the
    // media has none, index / fps is used). 0; -EPIPE after the last frame; other
    // -errno: this frame is bad and skipped.
    struct MediaPosition {
        int64_t index = 0;
        int64_t recordedNs = -1;
    };
    virtual int readNext(Image& into, MediaPosition& position, std::string& error) = 0;
    // Back to the first frame (for looping). 0 or -errno.
    virtual int rewind(std::string& error) = 0;
    // Frames the media holds, if known in advance (-1 otherwise); needed for preload.
    virtual int frameCountHint() const { return -1; }

    const ReplayOptions& options() const { return options_; }

private:
    struct Slot {
        Image image;
        MediaPosition position;
        int out = 0;  // frames of this slot the consumer holds
    };
    int preloadAll();
    int produce(Frame& frame);
    int readInto(Slot& slot);
    void startNewPass();

    std::string name_;
    ReplayOptions options_;
    std::string error_;
    ImageFileInfo format_;
    std::vector<Slot> slots_;
    bool started_ = false;
    bool ended_ = false;
    bool preloaded_ = false;
    size_t preloadIndex_ = 0;
    bool pending_ = false;
    Frame pendingFrame_;
    int64_t epochNs_ = 0;
    // Timeline of the current pass (looping starts a new one after the last).
    uint64_t passFirstSequence_ = 0;
    uint64_t lastSequence_ = 0;
    int64_t firstRecordedNs_ = -1;
    int64_t loopOffsetNs_ = 0;
    int64_t lastRelativeNs_ = 0;  // of the current pass, relative to its first frame
    int64_t framesInPass_ = 0;
    SourceCounters counters_;
};

}  // namespace st
