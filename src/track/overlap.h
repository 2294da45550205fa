#pragma once
// Estimating targets inside merged blobs (paper 1 §4, §4.3, §4.4). All of it works on a
// frame-sized class mask that the tracker fills from the segmenter's window masks.

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "core/image.h"
#include "core/rect.h"
#include "track/tracker.h"
#include "vision/blob.h"
#include "vision/class_mask.h"

namespace st::track {

// Frame-sized byte mask, bit k = colour class k. Only the segmented windows are written
// (and cleared again before the next frame), so its cost follows the windows.
class FrameMask {
public:
    FrameMask(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    Rect bounds() const { return {0, 0, width_, height_}; }
    // Pixels outside the frame are never set.
    bool test(int cls, int x, int y) const {
        return x >= 0 && y >= 0 && x < width_ && y < height_ &&
               (bits_[size_t(y) * size_t(width_) + size_t(x)] >> cls & 1);
    }
    void set(int cls, int x, int y) { bits_[size_t(y) * size_t(width_) + size_t(x)] |= uint8_t(1u << cls); }
    void clear(const Rect& r);
    // ORs the segmenter's last window mask (window coordinates) in at `window`.
    void add(const ClassMask& mask, const Rect& window);

private:
    int width_, height_;
    std::vector<uint8_t> bits_;
};

struct EdgePoint {
    int16_t x = 0, y = 0;
};

// Pixels of class `cls` inside `region` with a 4-neighbour outside the class, except on
// the frame's outermost rows and columns (a target cut by the frame has no edge there).
void collectEdges(const FrameMask& mask, int cls, const Rect& region, std::vector<EdgePoint>& out);

// Edges the class mask cannot show: inside the blob of class `cls` in `region`, where
// a same-coloured target in front of another (a hand over the face) is told apart by
// the step in shading along its rim (its surface turns away from the light there, the
// one behind does not). Pixels at least two pixels inside the class whose luminance
// gradient (3x3 blur, Sobel, |gx| + |gy| per pixel) is at least `minContrast` of the
// class pixels' mean luminance there (shading scales with the light, sensor noise does
// not), thinned to the ridge across the step. Bayer frames give none (the mosaic is no
// luminance). `scratch` is the caller's (it grows to the largest region, then stays).
struct ShadingScratch {
    std::vector<int16_t> luma;
    std::vector<int32_t> blurred, mag;
    std::vector<int8_t> dir;
};
void collectShadingEdges(const ImageView& frame, const FrameMask& mask, int cls, const Rect& region,
                         double minContrast, std::vector<EdgePoint>& out, ShadingScratch& scratch);

// Centroid and area of the class pixels in `region` within `radius` of `centre`, keeping
// only pixels for which `centre` is the nearest of `others` in the sense of
// boundaryOwner() (boundary elimination: a pixel belongs to one target).
struct RegionCentroid {
    Point2 centre;
    int64_t area = 0;
};
RegionCentroid centroidNear(const FrameMask& mask, int cls, const Rect& region, Point2 centre,
                            double radius, std::span<const Point2> otherCentres = {},
                            std::span<const double> otherRadii = {});

// A blob's size and scale-free shape, kept from the last frame a target was alone and
// whole in it.
struct BlobShape {
    double area = 0, width = 0, height = 0;  // pixels, bounding box
    double mu20 = 0, mu11 = 0, mu02 = 0;      // second central moments / area
    int64_t frame = -1;                       // -1: none
    bool valid() const { return frame >= 0 && area > 0; }
};

// Merge detection's exception (§4.3, "blob size jumps"): is `blob` the target of
// `last`, `frames` frames later, only larger or smaller - nearing or leaving the camera,
// up to `maxStep` in area per frame? A target nearing the camera grows by up to 20 % a
// frame at 0.6 m, faster than any smoothed area follows, so the area jump alone cannot
// tell growth from a same-coloured neighbour joining. The shape can: growth scales the
// bounding box by the square root of the area change on both axes and leaves the
// scale-free second moments (mu / area) as they were; anything joining the blob adds
// area off-centre, which changes the moments (a neighbour of 5 % of the area at one
// radius from the centre moves them by ~8 %) and the box on one side.
bool sameShapeScaled(const BlobShape& last, const Blob& blob, int frames, double maxStep = 1.5);

// Boundary elimination between touching targets (Fig. 12): the pixel goes to the target
// of least power distance |p - c|^2 - r^2 (the radical axis of the two discs: their
// common tangent when they touch, the perpendicular bisector for equal ones).
// Returns -1 for `self`, else the index into `centres` of the owner.
int boundaryOwner(Point2 pixel, Point2 self, double selfRadius, std::span<const Point2> centres,
                  std::span<const double> radii);

// The paper's first estimate for two targets in one blob (§4.4): the points at 1/4 and
// 3/4 of the blob's extent along its longer side, 1/2 across. First is the left (top) one.
std::array<Point2, 2> quarterSplit(const Rect& blobBox);

// Paper 1 §4: the mean of three centroids - of the target region common to the previous
// and this frame, of the region newly covered, and of this frame's region. Regions are
// class `cls` pixels of the two masks inside `region`. Falls back to this frame's
// centroid when one of the regions is empty.
Point2 threeCentroid(const FrameMask& previous, const FrameMask& current, int cls, const Rect& region);

// A target's outline as seen while it was isolated, for finding it again inside merged
// blobs: the truncated distance to its edge pixels on a grid around it.
class OutlineTemplate {
public:
    static constexpr float kTruncation = 4.0f;  // pixels

    bool valid() const { return !dist_.empty(); }
    void clear() { dist_.clear(); edgeCount_ = 0; }
    // From the edges of class `cls` inside `blobBox` (inflated by one pixel); `centre`
    // is the target's centroid that frame.
    void build(const FrameMask& mask, int cls, const Rect& blobBox, Point2 centre,
               std::vector<EdgePoint>& scratch);
    // From given edge pixels (those of its outline found inside a merge), not empty.
    void buildFromEdges(std::span<const EdgePoint> edges, Point2 centre);
    int edgeCount() const { return edgeCount_; }
    // Truncated distance of image point (x, y) to the outline shifted by (dx, dy).
    float distance(int x, int y, int dx, int dy) const {
        const int gx = x - dx - box_.x, gy = y - dy - box_.y;
        if (gx < 0 || gy < 0 || gx >= box_.width || gy >= box_.height) return kTruncation;
        return dist_[size_t(gy) * size_t(box_.width) + size_t(gx)];
    }
    // The whole-pixel shift that puts its centre at `centre`: matches are placed to a
    // fraction of a pixel, the edges they explain looked up on the grid.
    struct Shift {
        int dx = 0, dy = 0;
    };
    Shift shiftTo(Point2 centre) const {
        return {int(std::lround(centre.x - centre_.x)), int(std::lround(centre.y - centre_.y))};
    }
    float distance(int x, int y, Shift s) const { return distance(x, y, s.dx, s.dy); }
    Point2 centre() const { return centre_; }
    const Rect& box() const { return box_; }

private:
    // `box` bounds the edges.
    void buildFromEdges(std::span<const EdgePoint> edges, const Rect& box, Point2 centre);

    std::vector<float> dist_;
    Rect box_;
    Point2 centre_;
    int edgeCount_ = 0;
};

struct OutlineMatch {
    Point2 centre;
    double support = 0;  // fraction of the template's edge count matched within 1 px
    double cost = 0;
};

// Robust one-sided chamfer: the shift of `tmpl` that best explains the image `edges`
// (each costs its truncated distance to the shifted outline), searched within `range`
// pixels of the shift that puts the template's centre at `predicted`, with a weak pull
// towards the prediction; sub-pixel by a parabola through the cost's neighbours.
// Edges of other targets or of occluding props only cost the truncation, so a partly
// hidden target is found by the part of its outline that is still visible.
OutlineMatch matchOutline(const OutlineTemplate& tmpl, std::span<const EdgePoint> edges,
                          Point2 predicted, int range, double pull = 0.05);

}  // namespace st::track
