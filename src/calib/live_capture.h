#pragma once

// Calibration views from two live cameras: frames are paired by timestamp (the capture
// stage's StereoPairer), converted to grey, searched for the pattern, and a pair is kept
// when the board shows in both and has moved enough since every view kept before.

#include <opencv2/core.hpp>

#include "calib/stereo_calibrator.h"
#include "capture/frame_source.h"

namespace st {

struct LiveCaptureOptions {
    int views = 20;                  // stop after this many kept views
    double timeoutS = 120;           // or after this long
    double minBoardMotionPx = 40;    // mean corner displacement from every kept view
    int64_t pairToleranceNs = 5'000'000;
    int frameTimeoutMs = 1000;
};

struct LiveCaptureResult {
    int views = 0;           // views kept
    uint64_t pairs = 0;      // frame pairs examined
    uint64_t notFound = 0;   // pairs without the pattern in both images
    uint64_t tooSimilar = 0; // pairs with the pattern, rejected as too close to a kept view
    bool timedOut = false;
    int error = 0;           // the first negative errno a source returned (0: none)
};

// Runs both sources (start() .. stop()) and feeds kept views to `calibrator`.
LiveCaptureResult captureCalibrationViews(FrameSource& left, FrameSource& right, StereoCalibrator& calibrator,
                                          const LiveCaptureOptions& options);

// An 8-bit grey copy of any camera image format (GREY, RGB/BGR, YUYV/UYVY, NV12, Bayer).
cv::Mat toGrey(const ImageView& image);

}  // namespace st
