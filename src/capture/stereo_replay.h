#pragma once

#include <memory>
#include <string>

#include "capture/paired_stereo_source.h"
#include "capture/replay_source.h"
#include "capture/stereo_source.h"

namespace st {

enum class StereoReplayKind : uint8_t {
    kImageFolders,     // left and right: folders of images (or one folder, two patterns)
    kVideoFiles,       // left and right: video files (needs OpenCV)
    kSideBySideVideo,  // left: one video whose frames hold both views side by side
    kSideBySideImages, // left: one folder of side-by-side images
};

struct StereoReplayConfig {
    StereoReplayKind kind = StereoReplayKind::kImageFolders;
    std::string left;   // folder or file; the only one for side-by-side kinds
    std::string right;  // folder or file; for kImageFolders it may equal `left`
    std::string leftPattern;   // image folders: file name wildcard, e.g. "left*.jpg"
    std::string rightPattern;
    ReplayOptions replay;
    PairingConfig pairing;  // defaults pair by frame index (trigger count)
};

// One camera's replay. Video files need a build with OpenCV: without it the source
// fails to start with -ENOTSUP and says so in error().
std::unique_ptr<ReplaySource> openImageFolder(const std::string& folder, const std::string& pattern,
                                              const ReplayOptions& options);
std::unique_ptr<ReplaySource> openVideoFile(const std::string& path, const ReplayOptions& options);

// A replayed rig as a StereoSource. Never loses a frame to pairing: the two sides
// pair by frame index, and the faster side waits for the slower one. start() fails
// with the failing side's code; replaySide() gives its error() text.
std::unique_ptr<StereoSource> openStereoReplay(const StereoReplayConfig& config);

// If `source` came from openStereoReplay, the replay source of one side (for
// side-by-side replays both sides give the one source); else nullptr.
ReplaySource* replaySide(StereoSource& source, StereoSide side);

// True when video files can be replayed (the build has OpenCV videoio).
bool replayHasVideo();

}  // namespace st
