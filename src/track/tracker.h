#pragma once
// The tracker's public interface (paper 1 §4): one Tracker per camera, called once per
// frame. It segments only small search windows around the predicted targets (whole
// frames only to re-acquire a lost target, at a bounded rate) and returns one labelled
// observation per configured target, keeping identities through crossings and overlaps
// of same-coloured targets. See docs/TRACKING.md.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/rect.h"
#include "vision/segmenter.h"

namespace st::track {

enum class TargetState : uint8_t {
    kTracked,    // measured in this frame (alone or inside a merged blob)
    kPredicted,  // not measurable (occluded, merged without evidence): predicted position
    kLost,       // not seen for too long; searched for in whole frames
};

struct Point2 {
    double x = 0, y = 0;
};

// What a T-pose labels automatically (paper 1 Fig. 8a): by position in the image.
enum class BodyPart : uint8_t { kNone, kHead, kLeftHand, kRightHand, kLeftFoot, kRightFoot };

struct TargetSpec {
    std::string name;
    int colourClass = 0;                // index into TrackerConfig::segmenter.classes
    BodyPart part = BodyPart::kNone;    // for initialiseFromTPose()
    std::optional<Point2> taught;       // a click position: initialised there
};

struct TrackerConfig {
    SegmenterConfig segmenter;   // colour classes; maxWidth/maxHeight = the frame size
    std::vector<TargetSpec> targets;
    int width = 640, height = 480;
    // Paper 1 eqs. 2, 3: v(t+1) = v(t) + a (v(t) - v(t-1)); a is halved while the target
    // decelerates and set to 0 on an axis whose motion reverses; k frames of average.
    double acceleration = 0.5;
    int averageFrames = 4;                 // k
    int encounterFrames = 6;               // frames the cross / oppose test looks back
    double maxWindowFraction = 1.0 / 16;   // search window area <= this x frame area
    int windowMargin = 6;                  // pixels around blob + motion
    int maxPredictedFrames = 12;           // unseen this long -> lost
    int reacquireEvery = 2;                // full-frame scans while lost: 1 per N frames
    // Merge detection: a blob whose area exceeds this multiple of the target's expected
    // area holds more than the target (another target or a same-coloured distractor).
    double mergeAreaRatio = 1.3;
    // ... unless it is the target's last isolated blob scaled (same box proportions and
    // scale-free moments, area within 1.5x a frame): nearing or leaving the camera
    // (off: size changes read as merges or partial hiding; tests only).
    bool scaledShapeRule = true;
    // A blob smaller than this fraction of the expected area is partly hidden (a prop,
    // the frame's edge): the target is found by the outline it still shows.
    double partialAreaRatio = 0.92;
    // Inside a merged blob a target counts as measured when at least this fraction of
    // its outline is matched by edge pixels no other target there explains.
    double minOwnSupport = 0.2;
    // A target hidden inside the silhouette of others of its colour (a hand over the
    // face) is looked for on the steps in shading inside the blob as well (off: the
    // class mask's edges only): where the luminance gradient per pixel reaches
    // `shadingContrast` of the blob's brightness; found from `minShadingSupport` of its
    // outline.
    bool shadingEdges = true;
    double shadingContrast = 0.04;
    double minShadingSupport = 0.3;
    // The pull towards the prediction when matching on those steps (per pixel^2 of shift,
    // against the truncated distance of each edge pixel; 0.05 on the mask's edges): the
    // others' own shading stays among the steps, and the hidden target's motion going in
    // weighs more there (tpose_hands_cross_face, right camera: 1 swap at 0.05; 0.2-0.5
    // are worse, 0.7-3 alike).
    double shadingPull = 1.0;
    // The three-centroid average (paper 1 §4) as the isolated target's value instead of
    // the blob's centroid. It leads a moving target by about pi r / 12 (docs/TRACKING.md).
    bool threeCentroid = false;
    // Identities after targets stacked at one coordinate come apart: by the cross /
    // oppose rule of eq. 3 (off: by their predicted positions alone; tests only).
    bool crossOppose = true;
    // A target hidden inside a merge is carried on the path its own measurements before
    // it give (a least-squares quadratic), not on the target it is stacked on; and the
    // cross / oppose rule swaps the sides of two found apart only if they were stacked
    // together (off: on that target or the k-frame prediction, the rule for any two
    // collapsed; tests only).
    bool hiddenPath = true;
    int pathFrames = 6;        // the measurements of this many frames give the path (2..11)
    // A hidden target's outline showing by at least this many edge pixels that no found
    // target explains (a sliver beside the others) places it, and the path is fitted again
    // with that position (off: the path from before it was hidden; tests only).
    int minSliverEdges = 4;
    bool sliverRefit = true;
    // Stacked behind one target alone, a hidden target's centre is kept within the
    // difference of their radii of that one's (equal: on it), where its path may run out
    // of (off: the path wherever it goes; tests only).
    bool hiddenInside = true;
    // Inside a merge, a target whose outline is matched at least this well (all but a
    // little of it shows: the one in front) takes the edge pixels that outline explains
    // as its outline from then on, so that it follows a change of shape while merged (a
    // foot receding and turning as it steps back over the other); above 1: its outline
    // stays the one it had when last alone (tests only).
    double outlineUpdateSupport = 0.95;
    // A hidden target showing a sliver of its own outline is placed by the sliver
    // before the hold above, and not moved into the blob's box: a part of it shows, so
    // it is not wholly behind the others (off: held, then the sliver looked for near the
    // held position, and kept in the box; tests only).
    bool sliverFirst = true;
    // A target hidden in a merge whose piece shows apart from it (a blob of its colour,
    // smaller than it, that no target took, cut off by a leg) is placed by its outline
    // matched on that piece (off: hidden in the merge; tests only).
    bool pieceBeside = true;
    // A hidden target is stacked on a found one (paper 1 §4.4) only if its prediction is
    // within half a radius, its largest recent motion and 2 px of that one: a standing
    // target cannot be at a passer's coordinate (off: wherever its outline first matched;
    // tests only).
    bool stackWithinReach = true;
    // A hidden target kept inside the blob's box is moved there by at most its motion in
    // a frame and a pixel (off: onto the box, however far; tests only).
    bool keepWithinMotion = true;
    // Explaining away: of two targets whose outlines the edges support alike (within
    // 0.02: one size, one blob), one found where it could have got to (the reach above)
    // goes before one found beyond it (off: the first listed; tests only).
    bool reachableOnTie = true;
    // A target whose last four measurements lie within 0.5 px a frame of each other has
    // stopped: hidden, it stays there (off: on the quadratic, which turns back at the rate
    // it braked; tests only).
    bool stopStays = true;
    // ... and coming out it is matched with this pull towards where it stood (as on the
    // shading steps; 0.05 on the mask's edges otherwise: off; tests only).
    double stoppedPull = 1.0;
    // A target with no edges of its own in a blob is hidden. Predicted farther than
    // `besideBlobRadii` of its radii outside that blob's box, it is hidden by something
    // else next to it (a leg over a standing foot, the other foot beside it) and keeps
    // its prediction; nearer, it is inside the blob (behind the others) and is kept in
    // the box. Its disc that far off cannot be inside the blob, so the association
    // counts that blob as unlikely for it as seeing it nowhere (a negative value: always
    // kept in the box, no such cost; tests only).
    double besideBlobRadii = 1.0;
    // A target seen in no blob (hidden by something not of its colour: a prop, a leg
    // over a foot) is carried on the path of its own measurements, as one hidden inside
    // a merge is (off: on the fading k-frame prediction; tests only).
    bool unseenPath = true;
};

// One target in one frame.
struct Observation {
    int id = 0;            // index into TrackerConfig::targets
    Point2 position;       // 2-D centroid, pixels (pixel centres at integers)
    TargetState state = TargetState::kLost;
    float confidence = 0;  // 1 isolated, <1 estimated inside a merge, small predicted, 0 lost
    bool merged = false;   // shares its blob with another target or a distractor
    int64_t area = 0;      // expected blob area (pixels)
    Rect window;           // search window used this frame (empty: whole frame)
};

// Counters since construction (status dumps, benchmarks).
struct TrackerStats {
    uint64_t frames = 0;
    uint64_t windowPixels = 0;     // segmented pixels
    uint64_t fullFrameScans = 0;
    uint64_t merges = 0;           // frames x targets estimated inside a merged blob
    uint64_t splits = 0;           // merged groups resolved by the cross/oppose rule
};

class Tracker {
public:
    // Throws std::invalid_argument naming the offending field.
    explicit Tracker(TrackerConfig config);
    ~Tracker();
    Tracker(const Tracker&) = delete;
    Tracker& operator=(const Tracker&) = delete;

    // Tracks one frame. Targets not initialised yet (no taught position, no T-pose) are
    // searched for in the whole frame. The span stays valid until the next call.
    std::span<const Observation> update(const ImageView& frame);

    // Initialisation. T-pose: finds the configured body parts in `frame` (whole frame)
    // and labels them by position (head highest, hands left/right of it, feet lowest).
    // Returns false (nothing changed) when the blobs do not form a T-pose.
    bool initialiseFromTPose(const ImageView& frame);
    // Explicitly taught targets: target `id` is at `position` (e.g. a click).
    void initialiseAt(int id, Point2 position);
    // Forget all targets: the next update() re-initialises (taught positions, T-pose if
    // every target has a body part, else whole-frame search).
    void requestReinitialisation();

    const TrackerConfig& config() const;
    const TrackerStats& stats() const;
    // The windows segmented in the last update (merged where they overlap).
    std::span<const Rect> windows() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace st::track
