#pragma once

#include "core/image.h"
#include "vision/blob.h"
#include "vision/class_mask.h"

namespace st {

// Sub-pixel centroid from the edge's partial coverage. A binary mask rounds every edge
// pixel to in or out, which leaves ~0.07 px RMS on a 10 px disc; the colours keep the
// coverage: with C_in the mean colour inside the blob and C_out the colour just outside
// it, an edge pixel of colour c covers
//   alpha = clamp(<c - C_out, C_in - C_out> / |C_in - C_out|^2, 0, 1)
// of its area (linear blending, as optics and area sampling give). The centroid is the
// alpha-weighted mean over the blob and its one-pixel ring (interior pixels weigh 1).
// Only the edge band is visited (interior sums come from the blob's moments) and the
// common denominator cancels, so it is integer arithmetic without per-pixel division.
// `image` and `mask` share coordinates (the window); the blob is in those plus (dx, dy).
// Returns false and leaves the blob as it is when it has no interior, no contrast, or
// another blob of its class within a pixel of its box.
bool refineCentroid(const ImageView& image, const ClassMask& mask, int cls, int dx, int dy,
                    Blob& blob);

}  // namespace st
