#pragma once

#include <span>
#include <string>
#include <vector>

#include "app/config.h"
#include "core/image.h"
#include "vision/blob.h"
#include "vision/teach.h"

namespace st {

// `stereotrack teach`: a colour model per clicked target, written as the
// configuration's [[target]] keys.
struct TeachClick {
    std::string name;
    int x = 0, y = 0;
};

struct TaughtTarget {
    TeachClick click;
    TeachResult taught;  // what the vision stage taught (model, samples accepted)
    ColourTeach colour;  // the same in the configuration's terms
    // The blob the configured colour finds at the click in the same image, segmented
    // the way the daemon does: what tells the user the model will work.
    bool found = false;
    Blob blob;
};

// Teaches each click against the other clicks' samples (so that same-image targets
// exclude each other) and checks each model on the image. Throws
// std::invalid_argument for a click outside the image.
std::vector<TaughtTarget> teachTargets(const ImageView& image, std::span<const TeachClick> clicks);

// The [[target]] tables, each preceded by a comment with what was measured.
std::string targetsToml(const std::vector<TaughtTarget>& targets, const std::string& imageName);

}  // namespace st
