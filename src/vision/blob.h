#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/rect.h"

namespace st {

// One connected region of one colour class, in the coordinates of the image it was
// found in (pixel centres at integer coordinates, as OpenCV). Moments are exact integer
// sums over the pixels; everything derived from them is computed once per blob.
struct Blob {
    int cls = 0;      // colour class (bit / plane index)
    int window = 0;   // index of the search window it was found in (0 for a full frame)
    int64_t area = 0;
    Rect bbox;
    double cx = 0, cy = 0;              // centroid (paper 2, eq. 6)
    double mu20 = 0, mu11 = 0, mu02 = 0;  // second central moments / area (pixel centres)
    double orientation = 0;  // major axis angle, radians in (-pi/2, pi/2], x right, y down
    // Full axis lengths of the ellipse with the same second moments, each pixel counted
    // as a unit square (variance + 1/12), so a one-pixel line is about 1.15 wide.
    double majorAxis = 0, minorAxis = 0;
    double elongation = 1;  // majorAxis / minorAxis (PCA shape measure, paper 2)
};

// Derives orientation, axes and elongation from the central moments (done by the
// labeller; call again after changing the moments).
void computeShape(Blob& b);

// The blob that covers both (moments combined exactly); class and window of `a`.
Blob mergeBlobs(const Blob& a, const Blob& b);

// Fixed-capacity list of blobs: storage reserved at set-up, push() never allocates and
// counts what did not fit.
class BlobList {
public:
    explicit BlobList(size_t capacity = 256) { blobs_.reserve(capacity); }
    void clear() {
        blobs_.clear();
        dropped_ = 0;
    }
    bool push(const Blob& b) {
        if (blobs_.size() == blobs_.capacity()) {
            ++dropped_;
            return false;
        }
        blobs_.push_back(b);
        return true;
    }
    std::span<const Blob> blobs() const { return blobs_; }
    std::span<Blob> mutableBlobs() { return blobs_; }
    size_t size() const { return blobs_.size(); }
    size_t capacity() const { return blobs_.capacity(); }
    size_t dropped() const { return dropped_; }
    const Blob& operator[](size_t i) const { return blobs_[i]; }
    void erase(size_t i) { blobs_.erase(blobs_.begin() + ptrdiff_t(i)); }
    auto begin() const { return blobs_.begin(); }
    auto end() const { return blobs_.end(); }

private:
    std::vector<Blob> blobs_;
    size_t dropped_ = 0;
};

}  // namespace st
