#include "capture/stereo_replay.h"

#include <cerrno>

#include "capture/image_folder_source.h"
#include "capture/side_by_side_source.h"
#ifdef STEREOTRACK_REPLAY_OPENCV
#include "capture/video_file_source.h"
#endif

namespace st {
namespace {

#ifndef STEREOTRACK_REPLAY_OPENCV
// What a video replay is in a build without OpenCV: a source that explains itself.
class NoVideoSource : public ReplaySource {
public:
    NoVideoSource(std::string path, const ReplayOptions& options)
        : ReplaySource("video:" + path, options), path_(std::move(path)) {}

protected:
    int openMedia(ImageFileInfo&, std::string& error) override {
        error = path_ + ": video replay needs a build with OpenCV (STEREOTRACK_WITH_OPENCV=ON)";
        return -ENOTSUP;
    }
    void closeMedia() override {}
    int readNext(Image&, MediaPosition&, std::string&) override { return -EPIPE; }
    int rewind(std::string&) override { return -ENOTSUP; }

private:
    std::string path_;
};
#endif

}  // namespace

std::unique_ptr<ReplaySource> openImageFolder(const std::string& folder, const std::string& pattern,
                                              const ReplayOptions& options) {
    return std::make_unique<ImageFolderSource>(folder, pattern, options);
}

std::unique_ptr<ReplaySource> openVideoFile(const std::string& path, const ReplayOptions& options) {
#ifdef STEREOTRACK_REPLAY_OPENCV
    return std::make_unique<VideoFileSource>(path, options);
#else
    return std::make_unique<NoVideoSource>(path, options);
#endif
}

bool replayHasVideo() {
#ifdef STEREOTRACK_REPLAY_OPENCV
    return true;
#else
    return false;
#endif
}

std::unique_ptr<StereoSource> openStereoReplay(const StereoReplayConfig& config) {
    ReplayOptions options = config.replay;
    if (!options.epoch) options.epoch = std::make_shared<ReplayEpoch>();
    switch (config.kind) {
        case StereoReplayKind::kSideBySideVideo:
            return std::make_unique<SideBySideSource>(openVideoFile(config.left, options));
        case StereoReplayKind::kSideBySideImages:
            return std::make_unique<SideBySideSource>(
                openImageFolder(config.left, config.leftPattern, options));
        case StereoReplayKind::kImageFolders:
        case StereoReplayKind::kVideoFiles:
            break;
    }
    const bool video = config.kind == StereoReplayKind::kVideoFiles;
    auto left = video ? openVideoFile(config.left, options)
                      : openImageFolder(config.left, config.leftPattern, options);
    auto right = video ? openVideoFile(config.right, options)
                       : openImageFolder(config.right, config.rightPattern, options);
    PairedStereoOptions paired;
    paired.pairing = config.pairing;
    paired.lossless = true;
    return std::make_unique<PairedStereoSource>(std::move(left), std::move(right), paired);
}

ReplaySource* replaySide(StereoSource& source, StereoSide side) {
    if (auto* paired = dynamic_cast<PairedStereoSource*>(&source))
        return dynamic_cast<ReplaySource*>(&paired->source(side));
    if (auto* sbs = dynamic_cast<SideBySideSource*>(&source))
        return dynamic_cast<ReplaySource*>(&sbs->source());
    return nullptr;
}

}  // namespace st
