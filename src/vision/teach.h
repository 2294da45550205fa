#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/image.h"
#include "vision/colour_model.h"

namespace st {

// Teaching: building a colour model from what the user points at.
//  - from a click: the pixels of a small square around it (paper 1 §3: "the average
//    colour of a small region around this point");
//  - from N sample pixels (paper 2, eq. 9: the colour centroid of the samples),
//    with limits taken from the samples' spread;
//  - optionally with background samples (other targets, the scene): the model is
//    tightened until it rejects them, and HSI (hue window) is chosen unless hue does
//    not separate target from background, in which case an RGB box is (paper 1: "HSI
//    when the object cannot be found through RGB ... RGB if not sensitive to hue").
enum class ModelChoice : uint8_t { kAuto, kHueWindow, kHueSatRadius, kRgbBox };

struct TeachOptions {
    ModelChoice choice = ModelChoice::kAuto;
    // The click's square is (2r+1)^2 pixels. 0: grown from r = 2 while at least 80% of
    // each new ring stays within an RGB distance of 60 of the square's mean, up to
    // maxClickRadius (stops at the object's edge, so small and large targets both work).
    int clickRadius = 0;
    int maxClickRadius = 10;
    double spread = 3.0;    // limits at mean +- spread * standard deviation ...
    int hueMargin = 4;      // ... widened by these margins (LSB)
    int satMargin = 24;
    int valMargin = 40;
    int rgbMargin = 20;
    int minSatForHue = 40;  // a target paler than this has no usable hue -> RGB
    // Fraction of background samples a model may accept and still count as separating.
    double maxBackgroundAccepted = 0.0;
};

struct TeachResult {
    ColourModel model;
    Rgb mean;                       // the samples' mean colour
    int targetSamples = 0;          // samples the model accepts
    int backgroundAccepted = 0;     // background samples it (wrongly) accepts
    bool separates = true;          // backgroundAccepted within the allowed fraction
};

// Samples of the square around (x, y), clipped to the image.
std::vector<Rgb> samplesAround(const ImageView& image, int x, int y, int radius);

// The click square's radius per TeachOptions (clickRadius, or grown when it is 0).
int clickRadius(const ImageView& image, int x, int y, const TeachOptions& options);

TeachResult teachFromSamples(std::span<const Rgb> target, std::span<const Rgb> background = {},
                             const TeachOptions& options = {});

TeachResult teachFromClick(const ImageView& image, int x, int y,
                           std::span<const Rgb> background = {},
                           const TeachOptions& options = {});

// One model per click, each taught against the other clicks' samples (and `scene`,
// e.g. samples of the empty background), so that the classes exclude each other.
std::vector<TeachResult> teachFromClicks(const ImageView& image,
                                         std::span<const std::pair<int, int>> clicks,
                                         std::span<const Rgb> scene = {},
                                         const TeachOptions& options = {});

// A click's model with what it was taught from, for a caller that judges the model on
// the same samples again (`stereotrack teach` picks the configured RGB tolerance so).
struct ClickTeaching {
    TeachResult taught;
    std::vector<Rgb> samples;     // the click's square
    std::vector<Rgb> background;  // `scene` and the other clicks' samples
};

// teachFromClicks keeping each click's samples. `names` (one per click, optional) start
// the error for a click off the image in place of "teach", so that it says which target.
std::vector<ClickTeaching> teachFromClicksWithSamples(const ImageView& image,
                                                      std::span<const std::pair<int, int>> clicks,
                                                      std::span<const Rgb> scene = {},
                                                      const TeachOptions& options = {},
                                                      std::span<const std::string> names = {});

}  // namespace st
