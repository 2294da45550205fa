#include "calib/live_capture.h"

#include <cerrno>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "capture/stereo_pairer.h"
#include "core/clock.h"

namespace st {

cv::Mat toGrey(const ImageView& im) {
    const cv::Mat plane0(im.height, im.width, CV_8UC(bytesPerPixel(im.format)), const_cast<uint8_t*>(im.data),
                         size_t(im.stride));
    cv::Mat grey;
    switch (im.format) {
        case PixelFormat::kGrey:
        case PixelFormat::kNv12:  // the luma plane comes first
            grey = plane0.clone();
            break;
        case PixelFormat::kRgb24: cv::cvtColor(plane0, grey, cv::COLOR_RGB2GRAY); break;
        case PixelFormat::kBgr24: cv::cvtColor(plane0, grey, cv::COLOR_BGR2GRAY); break;
        case PixelFormat::kYuyv:
        case PixelFormat::kUyvy: {
            // Luma is every other byte; no colour conversion needed for a grey board.
            const int offset = im.format == PixelFormat::kYuyv ? 0 : 1;
            grey.create(im.height, im.width, CV_8UC1);
            for (int y = 0; y < im.height; ++y) {
                const uint8_t* src = im.row(y);
                uint8_t* dst = grey.ptr<uint8_t>(y);
                for (int x = 0; x < im.width; ++x) dst[x] = src[2 * x + offset];
            }
            break;
        }
        // OpenCV names a Bayer pattern by the 2nd and 3rd pixels of its second row:
        // V4L2's RGGB is OpenCV's BG, and so on.
        case PixelFormat::kBayerRggb: cv::cvtColor(plane0, grey, cv::COLOR_BayerBG2GRAY); break;
        case PixelFormat::kBayerBggr: cv::cvtColor(plane0, grey, cv::COLOR_BayerRG2GRAY); break;
        case PixelFormat::kBayerGrbg: cv::cvtColor(plane0, grey, cv::COLOR_BayerGB2GRAY); break;
        case PixelFormat::kBayerGbrg: cv::cvtColor(plane0, grey, cv::COLOR_BayerGR2GRAY); break;
    }
    return grey;
}

LiveCaptureResult captureCalibrationViews(FrameSource& left, FrameSource& right, StereoCalibrator& calibrator,
                                          const LiveCaptureOptions& options) {
    LiveCaptureResult result;
    FrameSource* sources[2] = {&left, &right};
    for (FrameSource* s : sources) {
        const int rc = s->start();
        if (rc < 0) {
            result.error = rc;
            if (s == &right) left.stop();
            return result;
        }
    }
    PairingConfig pairing;
    pairing.mode = PairingMode::kTimestamp;
    pairing.toleranceNs = options.pairToleranceNs;
    StereoPairer pairer(pairing, [&](StereoSide side, const Frame& f) { sources[int(side)]->release(f); });
    std::vector<std::vector<cv::Point2f>> kept;
    const int64_t deadline = monotonicNs() + int64_t(options.timeoutS * 1e9);
    const PatternSpec& pattern = calibrator.settings().pattern;
    bool sourceEnded[2] = {false, false};
    while (result.views < options.views && !(sourceEnded[0] && sourceEnded[1])) {
        if (monotonicNs() > deadline) {
            result.timedOut = true;
            break;
        }
        for (int k = 0; k < 2; ++k) {
            if (sourceEnded[k]) continue;
            Frame f;
            const int rc = sources[k]->next(f, options.frameTimeoutMs);
            if (rc == 0) {
                pairer.push(StereoSide(k), f);
            } else if (rc == -EPIPE) {
                sourceEnded[k] = true;
            } else if (rc != -ETIMEDOUT && rc != -ENODEV) {
                // -ENODEV: the source reconnects by itself; keep asking.
                if (result.error == 0) result.error = rc;
                sourceEnded[k] = true;
            }
        }
        StereoPair pair;
        while (pairer.popPair(pair)) {
            ++result.pairs;
            const cv::Mat grey[2] = {toGrey(pair.left.image), toGrey(pair.right.image)};
            left.release(pair.left);
            right.release(pair.right);
            std::vector<cv::Point2f> pts[2];
            if (!detectPattern(grey[0], pattern, pts[0]) || !detectPattern(grey[1], pattern, pts[1])) {
                ++result.notFound;
                continue;
            }
            // Near-duplicate views add nothing but weight; require a moved board.
            bool novel = true;
            for (const auto& k : kept) {
                double sum = 0;
                for (size_t i = 0; i < k.size(); ++i) sum += std::hypot(k[i].x - pts[0][i].x, k[i].y - pts[0][i].y);
                if (sum / double(k.size()) < options.minBoardMotionPx) novel = false;
            }
            if (!novel) {
                ++result.tooSimilar;
                continue;
            }
            kept.push_back(pts[0]);
            calibrator.addDetectedView(std::move(pts[0]), std::move(pts[1]), grey[0].size(),
                                       "live " + std::to_string(pair.left.sequence) + "+" +
                                           std::to_string(pair.right.sequence));
            ++result.views;
            if (calibrator.settings().progress)
                calibrator.settings().progress({"capture", size_t(result.views), size_t(options.views)});
            if (result.views >= options.views) break;
        }
    }
    pairer.flush();
    for (FrameSource* s : sources) s->stop();
    return result;
}

}  // namespace st
