#include "capture/video_file_source.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <opencv2/videoio.hpp>

namespace st {

struct VideoFileSource::Capture {
    cv::VideoCapture video;
};

VideoFileSource::VideoFileSource(std::string path, const ReplayOptions& options)
    : ReplaySource("video:" + path, options), path_(std::move(path)) {}

VideoFileSource::~VideoFileSource() = default;

int VideoFileSource::openMedia(ImageFileInfo& format, std::string& error) {
    struct stat st {};
    if (::stat(path_.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
        error = path_ + ": no such video file";
        return -ENOENT;
    }
    capture_ = std::make_unique<Capture>();
    // FFmpeg reads every container Debian's OpenCV is built for; trying all backends
    // (CAP_ANY) only as a fallback keeps camera backends from being probed for a file.
    if (!capture_->video.open(path_, cv::CAP_FFMPEG) && !capture_->video.open(path_)) {
        error = path_ + ": cannot be opened as a video (OpenCV videoio)";
        capture_.reset();
        return -ENOENT;
    }
    const int w = int(capture_->video.get(cv::CAP_PROP_FRAME_WIDTH));
    const int h = int(capture_->video.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (w <= 0 || h <= 0) {
        error = path_ + ": video reports no frame size";
        capture_.reset();
        return -EINVAL;
    }
    const double count = capture_->video.get(cv::CAP_PROP_FRAME_COUNT);
    frameCount_ = count > 0 && count < 1e7 ? int(count) : -1;
    format_ = ImageFileInfo{w, h, PixelFormat::kBgr24};
    format = format_;
    index_ = 0;
    lastMs_ = -1;
    return 0;
}

void VideoFileSource::closeMedia() { capture_.reset(); }

int VideoFileSource::rewind(std::string& error) {
    closeMedia();
    ImageFileInfo again;
    const int rc = openMedia(again, error);
    if (rc == 0 && (again.width != format_.width || again.height != format_.height)) {
        error = path_ + ": frame size changed on reopening";
        return -EINVAL;
    }
    return rc;
}

int VideoFileSource::readNext(Image& into, MediaPosition& position, std::string& error) {
    if (!capture_) return -EPIPE;
    // A header over our buffer: retrieve() writes into it as long as size and type
    // match, which every frame of one stream does.
    cv::Mat dst(into.height(), into.width(), CV_8UC3, into.mutableData(), size_t(into.stride()));
    if (!capture_->video.grab()) return -EPIPE;
    position.index = index_++;
    position.recordedNs = -1;
    if (!capture_->video.retrieve(dst) || dst.empty()) {
        error = path_ + ": frame " + std::to_string(position.index) + " could not be decoded";
        return -EIO;
    }
    if (dst.cols != format_.width || dst.rows != format_.height || dst.type() != CV_8UC3) {
        error = path_ + ": frame " + std::to_string(position.index) + " is " +
                std::to_string(dst.cols) + "x" + std::to_string(dst.rows) + ", expected " +
                std::to_string(format_.width) + "x" + std::to_string(format_.height);
        return -EINVAL;
    }
    if (dst.data != into.mutableData()) {
        cv::Mat target(into.height(), into.width(), CV_8UC3, into.mutableData(),
                       size_t(into.stride()));
        dst.copyTo(target);
    }
    // Presentation time of this frame; unusable if it does not advance.
    const double ms = capture_->video.get(cv::CAP_PROP_POS_MSEC);
    if (std::isfinite(ms) && ms >= 0 && int64_t(ms * 1000) > lastMs_) {
        lastMs_ = int64_t(ms * 1000);
        position.recordedNs = int64_t(std::llround(ms * 1e6));
    } else {
        const double fps = capture_->video.get(cv::CAP_PROP_FPS);
        if (fps > 0 && fps < 1000) position.recordedNs = int64_t(double(position.index) * 1e9 / fps);
    }
    return 0;
}

}  // namespace st
