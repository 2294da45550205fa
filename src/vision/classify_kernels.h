#pragma once

// Row kernels behind Classifier (internal; tests use them to compare paths).

#include <cstdint>

#include "core/pixel_format.h"
#include "vision/classifier.h"

namespace st::kernels {

// The rows one kernel call reads: `row` at the pixel of the segment's start; `row1` the
// second row of a Bayer cell pair, or the NV12 chroma row (both at the same x).
struct RowInput {
    PixelFormat format = PixelFormat::kGrey;
    const uint8_t* row = nullptr;
    const uint8_t* row1 = nullptr;
    int width = 0;  // pixels; even for 4:2:2, NV12 and Bayer segments except at an edge
};

// Writes class k's bits of the `width` pixels to out[k][0 .. ceil(width/64)), bit 0 the
// first pixel; every word in that range is overwritten and bits past the width are zero.
// For Bayer the bits are the cells' (shared by `row` and `row1`).
using RowOutput = uint64_t* const*;

void classifyRowScalar(const CompiledClass* classes, int count, const RowInput& in,
                       RowOutput out);
void classifyRowSimd(const CompiledClass* classes, int count, const RowInput& in,
                     RowOutput out);

// The scalar per-pixel test (the reference the SIMD kernels match bit for bit).
uint8_t classBits(const CompiledClass* classes, int count, Rgb c);

// Name of the SIMD target classifyRowSimd() dispatches to on this CPU, and the Highway
// targets compiled in (bits of HWY_TARGETS; tests force each with
// hwy::SetSupportedTargetsForTest).
const char* simdTargetName();
int64_t compiledTargets();

}  // namespace st::kernels
