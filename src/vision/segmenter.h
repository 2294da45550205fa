#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/image.h"
#include "vision/blob.h"
#include "vision/class_mask.h"
#include "vision/classifier.h"
#include "vision/colour_model.h"
#include "vision/labeler.h"
#include "vision/morphology.h"

namespace st {

// One colour class of a segmenter: its model and which of its blobs to report.
struct ColourClass {
    ColourModel model;
    BlobFilter filter;
};

struct SegmenterConfig {
    std::vector<ColourClass> classes;  // at most kMaxClasses
    int maxWidth = 640;                // largest frame or window processed
    int maxHeight = 480;
    int openKernel = 3;   // opening (erode, dilate) kernel, odd; 1 = none
    int closeKernel = 1;  // closing after the opening, odd; 1 = none
    Connectivity connectivity = Connectivity::k8;
    // Sub-pixel centroids from the edge's partial coverage (subpixel.h); otherwise the
    // centroid of the binary mask (as cv::connectedComponentsWithStats).
    bool refineCentroids = true;
    // One colour per object: a blob sharing more than this fraction of its edge with a
    // larger blob of another class (within 2 px) is taken as part of it and merged into
    // it, e.g. the shaded side of an orange candy that reads as red. 0 = off.
    double mergeTouchingFraction = 0;
    int maxLabels = 0;  // see Labeler
};

// Counters since construction (status dumps).
struct SegmenterStats {
    uint64_t windows = 0;
    uint64_t pixels = 0;
    uint64_t blobs = 0;
    uint64_t droppedBlobs = 0;  // reported blobs that did not fit the list
};

// The per-frame vision pipeline: classify (native format, all classes in one pass) ->
// opening/closing -> run-length labelling with moments -> filtered blobs. Everything it
// needs is allocated by the constructor; process() allocates nothing, so a tracker can
// call it for every search window of every frame.
class Segmenter {
public:
    // Throws std::invalid_argument naming the offending field.
    explicit Segmenter(const SegmenterConfig& config);

    // Segments one window of `frame` (clipped to the frame; the whole frame when
    // `window` is empty or covers it) and appends its blobs, in frame coordinates and
    // tagged with `windowIndex`, to `out`. Returns 0, -EINVAL for an empty frame or
    // -E2BIG when the clipped window exceeds the configured maximum size.
    [[nodiscard]] int process(const ImageView& frame, const Rect& window, BlobList& out,
                              int windowIndex = 0);
    // Each window in turn (blobs tagged with the window's index); overlapping windows
    // report a blob once per window. Stops at the first error.
    [[nodiscard]] int process(const ImageView& frame, std::span<const Rect> windows,
                              BlobList& out);

    const Classifier& classifier() const { return classifier_; }
    const SegmenterConfig& config() const { return config_; }
    // The cleaned mask of the last window processed (window coordinates).
    const ClassMask& mask() const { return mask_; }
    Rect lastWindow() const { return lastWindow_; }
    const SegmenterStats& stats() const { return stats_; }

private:
    double contactFraction(const Blob& a, const Blob& b, int dx, int dy) const;
    void mergeTouching(BlobList& out, size_t first, int dx, int dy);

    SegmenterConfig config_;
    Classifier classifier_;
    ClassMask mask_, scratch_;
    Labeler labeler_;
    Rect lastWindow_;
    SegmenterStats stats_;
};

}  // namespace st
