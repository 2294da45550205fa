#pragma once

#include <memory>
#include <string>

#include "app/config.h"
#include "app/pipeline.h"

namespace st {

// The processing stage: one track::Tracker per camera finds the targets in their search
// windows and keeps identities through crossings of same-coloured targets; the stereo
// stage's triangulator turns each target's two centroids into metres in the left camera
// frame. Built without the tracker, the vision stage's Segmenter finds each target's
// colour class (largest blob per class) instead. A target without a valid stereo fix
// (seen in one image, cut by the border, refused by the epipolar/depth gate) has no
// position in the output rather than a guessed one.
// Returns nullptr (and sets `error`) when a colour model cannot be built.
std::unique_ptr<PairProcessor> makeVisionProcessor(const Config& config, std::string& error);

}  // namespace st
