#include "vision/segmenter.h"

#include <cerrno>
#include <stdexcept>
#include <string>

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
    for (int k = 0; k < classifier_.classes(); ++k)
        stats_.blobs += uint64_t(labeler_.label(mask_, k, config_.connectivity,
                                                config_.classes[size_t(k)].filter, out, r.x, r.y,
                                                windowIndex));
    stats_.droppedBlobs += out.dropped() - dropped;
    return 0;
}

int Segmenter::process(const ImageView& frame, std::span<const Rect> windows, BlobList& out) {
    for (size_t i = 0; i < windows.size(); ++i)
        if (int rc = process(frame, windows[i], out, int(i)); rc) return rc;
    return 0;
}

}  // namespace st
