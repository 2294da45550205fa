#pragma once

#include <memory>
#include <string>

#include "capture/replay_source.h"

namespace st {

// Replays a video file through OpenCV's videoio (FFmpeg/GStreamer backends, as the
// build has them), frames in bgr24. Timestamps follow the file's own presentation
// times where it has usable ones, else its frame rate, else ReplayOptions::fps.
// Only in builds with OpenCV (STEREOTRACK_WITH_OPENCV); see openVideoFile().
class VideoFileSource : public ReplaySource {
public:
    VideoFileSource(std::string path, const ReplayOptions& options);
    ~VideoFileSource() override;

protected:
    int openMedia(ImageFileInfo& format, std::string& error) override;
    void closeMedia() override;
    int readNext(Image& into, MediaPosition& position, std::string& error) override;
    int rewind(std::string& error) override;
    int frameCountHint() const override { return frameCount_; }

private:
    struct Capture;
    std::string path_;
    std::unique_ptr<Capture> capture_;
    ImageFileInfo format_;
    int64_t index_ = 0;
    int64_t lastMs_ = -1;
    int frameCount_ = -1;
};

}  // namespace st
