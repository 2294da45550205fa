#include "capture/side_by_side_source.h"

#include <cerrno>
#include <stdexcept>
#include <utility>

namespace st {

SideBySideSource::SideBySideSource(std::unique_ptr<FrameSource> source)
    : source_(std::move(source)) {
    if (!source_) throw std::invalid_argument("side-by-side source: a camera is required");
    name_ = std::string(source_->name()) + " (side by side)";
}

SideBySideSource::~SideBySideSource() { stop(); }

int SideBySideSource::start() {
    if (started_) return 0;
    const int rc = source_->start();
    if (rc == 0) started_ = true;
    return rc;
}

void SideBySideSource::stop() {
    if (!started_) return;
    for (Outstanding& o : outstanding_) {
        if (o.used) source_->release(o.whole);
        o.used = false;
    }
    source_->stop();
    started_ = false;
}

int SideBySideSource::next(StereoPair& pair, int timeoutMs) {
    for (;;) {
        Frame whole;
        const int rc = source_->next(whole, timeoutMs);
        if (rc != -ETIMEDOUT) lastResult_ = rc;
        if (rc < 0) return rc;
        ++pairing_.pushed[0];
        ++pairing_.pushed[1];

        const ImageView& img = whole.image;
        const int align = xAlignment(img.format);
        const int half = img.width / 2 / align * align;
        int slot = -1;
        for (int i = 0; i < kMaxOutstanding && slot < 0; ++i)
            if (!outstanding_[i].used) slot = i;
        if (half < align || slot < 0) {
            // Too narrow to split, or the consumer holds every slot: give it back.
            ++splitErrors_;
            ++pairing_.unpaired[0];
            ++pairing_.unpaired[1];
            source_->release(whole);
            if (slot < 0) return -ENOBUFS;
            continue;
        }
        outstanding_[slot].used = true;
        outstanding_[slot].whole = whole;

        pair.left = whole;
        pair.right = whole;
        pair.left.image = img.roi(Rect{0, 0, half, img.height});
        pair.right.image = img.roi(Rect{half, 0, half, img.height});
        pair.skewNs = 0;
        pair.byTrigger = false;
        ++pairing_.pairs;
        skew_.record(0);
        return 0;
    }
}

void SideBySideSource::release(const StereoPair& pair) {
    for (Outstanding& o : outstanding_) {
        if (o.used && o.whole.bufferId == pair.left.bufferId &&
            o.whole.sequence == pair.left.sequence && o.whole.image.data == pair.left.image.data) {
            o.used = false;
            source_->release(o.whole);
            return;
        }
    }
}

StereoCounters SideBySideSource::counters() const {
    StereoCounters c;
    c.left = source_->counters();
    c.left.errors += splitErrors_;
    c.right = c.left;
    c.lastResult = {lastResult_, lastResult_};
    c.pairing = pairing_;
    c.skew = skew_;
    return c;
}

}  // namespace st
