#pragma once

#include <memory>
#include <string>

#include "app/config.h"
#include "app/pipeline.h"

namespace st {

// The processing stage as far as the landed stages reach: the vision stage's Segmenter
// finds each target's colour class in both images (largest blob per class), giving its
// centroid in each camera, its state (tracked when seen in both, acquiring when in one,
// lost) and a confidence. 3-D positions come with the stereo stage's triangulator and
// identities through crossings with the tracker; until they are wired in, position
// stays null in the output rather than being guessed.
// Returns nullptr (and sets `error`) when a colour model cannot be built.
std::unique_ptr<PairProcessor> makeVisionProcessor(const Config& config, std::string& error);

}  // namespace st
