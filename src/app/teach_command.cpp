#include "app/teach_command.h"

#include <cstdio>
#include <string>
#include <utility>

#include "app/taught_colour.h"
#include "vision/segmenter.h"

namespace st {

std::vector<TaughtTarget> teachTargets(const ImageView& image, std::span<const TeachClick> clicks) {
    std::vector<std::pair<int, int>> positions;
    std::vector<std::string> names;
    for (const TeachClick& c : clicks) {
        positions.emplace_back(c.x, c.y);
        names.push_back(c.name);
    }
    // Each click's samples are kept: the configuration's RGB tolerance is chosen from them.
    const std::vector<ClickTeaching> taught = teachFromClicksWithSamples(image, positions, {}, {}, names);
    std::vector<TaughtTarget> out;
    for (size_t i = 0; i < clicks.size(); ++i) {
        TaughtTarget t;
        t.click = clicks[i];
        t.taught = taught[i].taught;
        t.colour = colourTeachOf(t.taught, taught[i].samples, taught[i].background);
        out.push_back(t);
    }
    SegmenterConfig sc;
    sc.maxWidth = image.width;
    sc.maxHeight = image.height;
    // One segmenter per colour (a configuration may hold more classes than one
    // classifier pass); the blob at the click is the largest of its class under it.
    for (TaughtTarget& t : out) {
        // the daemon's default minimum area (the printed tables set none)
        sc.classes = {ColourClass{colourModelOf(t.colour), BlobFilter{TargetConfig{}.minArea, false}}};
        Segmenter segmenter(sc);
        BlobList blobs(4096);
        if (segmenter.process(image, Rect{}, blobs) != 0) continue;
        for (const Blob& b : blobs.blobs()) {
            if (b.bbox.contains(t.click.x, t.click.y) && (!t.found || b.area > t.blob.area)) {
                t.blob = b;
                t.found = true;
            }
        }
    }
    return out;
}

std::string targetsToml(const std::vector<TaughtTarget>& targets, const std::string& imageName) {
    std::string out;
    char line[320];
    for (const TaughtTarget& t : targets) {
        std::snprintf(line, sizeof line,
                      "# taught from %s at (%d, %d): mean colour (%d, %d, %d), %s; %d click samples accepted, "
                      "%d of the other targets' samples\n",
                      imageName.c_str(), t.click.x, t.click.y, t.taught.mean.r, t.taught.mean.g, t.taught.mean.b,
                      describe(t.taught.model).c_str(), t.taught.targetSamples, t.taught.backgroundAccepted);
        out += line;
        if (t.found)
            std::snprintf(line, sizeof line, "# finds a blob of %lld px at (%.1f, %.1f) there\n",
                          static_cast<long long>(t.blob.area), t.blob.cx, t.blob.cy);
        else
            std::snprintf(line, sizeof line, "# WARNING: finds no blob at the click with this colour\n");
        out += line;
        out += "[[target]]\nname = \"" + t.click.name + "\"\n" + tomlOf(t.colour) + "\n";
    }
    return out;
}

}  // namespace st
