#pragma once

#include "vision/class_mask.h"

namespace st {

enum class MorphOp : uint8_t { kErode, kDilate, kOpen, kClose };

// Binary morphology with a square kernel of odd size (1 = identity) on every class of
// the mask (paper 1 §3.3). Pixels outside the mask are neutral, exactly as OpenCV's
// default border (erode sees them as set, dilate as clear), so results equal
// cv::erode / cv::dilate / cv::morphologyEx with a kernel of ones.
// `src` and `dst` may be the same mask; `scratch` is a work mask at least as large
// (and with as many classes). Nothing is allocated.
void morphology(MorphOp op, int kernelSize, const ClassMask& src, ClassMask& dst,
                ClassMask& scratch);

}  // namespace st
