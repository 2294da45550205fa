#pragma once

#include <span>
#include <string>

#include "app/config.h"
#include "vision/colour_model.h"
#include "vision/teach.h"

namespace st {

// The configuration's colour keys (rgb + tolerance, hsi window, click) and the vision
// stage's colour models, both ways: the daemon builds its classifier with
// colourModelOf, `stereotrack teach` writes what it taught with colourTeachOf and
// tomlOf. A hue window survives the round trip bin for bin.

// The model a target's configured colour stands for (a click is taught elsewhere: it
// needs the first left frame).
ColourModel colourModelOf(const ColourTeach& colour);

// A taught model in the configuration's terms: a hue window as hsi; any other model as
// rgb = the samples' mean with the smallest tolerance that keeps most of the target's
// samples and, where they allow it, none of the background's.
ColourTeach colourTeachOf(const TeachResult& taught, std::span<const Rgb> target,
                          std::span<const Rgb> background);

// The [[target]] keys for a colour, e.g. `rgb = [200, 30, 40]\ntolerance = 24\n`.
std::string tomlOf(const ColourTeach& colour);

}  // namespace st
