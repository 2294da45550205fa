#include "vision/segmenter.h"

#include <cerrno>
#include <stdexcept>
#include <string>

#include "vision/subpixel.h"

namespace st {
namespace {

std::vector<ColourModel> modelsOf(const SegmenterConfig& c) {
    if (c.classes.empty() || c.classes.size() > size_t(kMaxClasses))
        throw std::invalid_argument("segmenter: classes: " + std::to_string(c.classes.size()) +
                                    " given, expected 1.." + std::to_string(kMaxClasses));
    if (c.maxWidth <= 0 || c.maxHeight <= 0)
        throw std::invalid_argument("segmenter: maxWidth/maxHeight must be positive");
    for (int k : {c.openKernel, c.closeKernel})
        if (k < 1 || k % 2 == 0 || k > 127)
            throw std::invalid_argument("segmenter: openKernel/closeKernel must be odd, 1..127, got " +
                                        std::to_string(k));
    std::vector<ColourModel> models;
    for (const ColourClass& cc : c.classes) models.push_back(cc.model);
    return models;
}

}  // namespace

Segmenter::Segmenter(const SegmenterConfig& config)
    : config_(config),
      classifier_(modelsOf(config)),
      // One macropixel of slack per side: aligning a window outwards may grow it by that.
      mask_(config.maxWidth + 2, config.maxHeight + 2, int(config.classes.size())),
      scratch_(config.maxWidth + 2, config.maxHeight + 2, int(config.classes.size())),
      labeler_(config.maxWidth + 2, config.maxHeight + 2, config.maxLabels) {}

int Segmenter::process(const ImageView& frame, const Rect& window, BlobList& out,
                       int windowIndex) {
    if (frame.empty()) return -EINVAL;
    const Rect wanted = intersect(window.empty() ? frame.bounds() : window, frame.bounds());
    const Rect r = clipWindow(frame, wanted);
    lastWindow_ = r;
    ++stats_.windows;
    if (r.empty()) return 0;
    if (wanted.width > config_.maxWidth || wanted.height > config_.maxHeight) return -E2BIG;
    if (int rc = classifier_.classify(frame.roi(r), mask_); rc) return rc;
    stats_.pixels += uint64_t(r.area());
    if (config_.openKernel > 1) morphology(MorphOp::kOpen, config_.openKernel, mask_, mask_, scratch_);
    if (config_.closeKernel > 1)
        morphology(MorphOp::kClose, config_.closeKernel, mask_, mask_, scratch_);
    const size_t dropped = out.dropped();
    const ImageView view = frame.roi(r);
    const size_t windowFirst = out.size();
    for (int k = 0; k < classifier_.classes(); ++k) {
        const size_t first = out.size();
        stats_.blobs += uint64_t(labeler_.label(mask_, k, config_.connectivity,
                                                config_.classes[size_t(k)].filter, out, r.x, r.y,
                                                windowIndex));
        if (config_.refineCentroids)
            for (Blob& b : out.mutableBlobs().subspan(first)) refineCentroid(view, mask_, k, r.x, r.y, b);
    }
    if (config_.mergeTouchingFraction > 0) mergeTouching(out, windowFirst, r.x, r.y);
    stats_.droppedBlobs += out.dropped() - dropped;
    return 0;
}

// Fraction of blob a's edge pixels (set, with a clear 4-neighbour) that lie within 2 px
// of a pixel of b's class inside b's box (mask coordinates = blob - (dx, dy)).
double Segmenter::contactFraction(const Blob& a, const Blob& b, int dx, int dy) const {
    const Rect bounds{0, 0, mask_.width(), mask_.height()};
    const Rect ra{a.bbox.x - dx, a.bbox.y - dy, a.bbox.width, a.bbox.height};
    const Rect rb = intersect(inflate(Rect{b.bbox.x - dx, b.bbox.y - dy, b.bbox.width, b.bbox.height}, 2), bounds);
    auto set = [&](int cls, int x, int y) { return bounds.contains(x, y) && mask_.test(cls, x, y); };
    int64_t edge = 0, touching = 0;
    for (int y = ra.y; y < ra.bottom(); ++y)
        for (int x = ra.x; x < ra.right(); ++x) {
            if (!set(a.cls, x, y)) continue;
            if (set(a.cls, x - 1, y) && set(a.cls, x + 1, y) && set(a.cls, x, y - 1) && set(a.cls, x, y + 1))
                continue;
            ++edge;
            if (!rb.contains(x, y)) continue;
            bool near = false;
            for (int j = -2; j <= 2 && !near; ++j)
                for (int i = -2; i <= 2 && !near; ++i) near = rb.contains(x + i, y + j) && set(b.cls, x + i, y + j);
            touching += near;
        }
    return edge ? double(touching) / double(edge) : 0;
}

void Segmenter::mergeTouching(BlobList& out, size_t first, int dx, int dy) {
    for (bool merged = true; merged;) {
        merged = false;
        std::span<Blob> blobs = out.mutableBlobs();
        for (size_t i = first; i < blobs.size() && !merged; ++i)
            for (size_t j = first; j < blobs.size() && !merged; ++j) {
                Blob& small = blobs[i];
                const Blob& large = blobs[j];
                if (small.cls == large.cls || small.area > large.area || i == j) continue;
                if (intersect(inflate(small.bbox, 2), large.bbox).empty()) continue;
                if (contactFraction(small, large, dx, dy) <= config_.mergeTouchingFraction) continue;
                blobs[j] = mergeBlobs(large, small);
                out.erase(i);
                merged = true;
            }
    }
}

int Segmenter::process(const ImageView& frame, std::span<const Rect> windows, BlobList& out) {
    for (size_t i = 0; i < windows.size(); ++i)
        if (int rc = process(frame, windows[i], out, int(i)); rc) return rc;
    return 0;
}

}  // namespace st
