#pragma once

#include <cstdint>
#include <memory>

#include "vision/blob.h"
#include "vision/class_mask.h"

namespace st {

enum class Connectivity : uint8_t { k4 = 4, k8 = 8 };

struct BlobFilter {
    int64_t minArea = 1;       // smaller components are dropped (noise, paper 2 §VI.B)
    bool largestOnly = false;  // keep only the largest component (paper 2 §IV.A)
};

// Run-length connected components with integer moments. Each row of a class plane is
// cut into runs straight from the packed bits; a run joins the runs of the row above it
// touches (union-find over provisional labels), and its moment sums (area, sum x, y,
// x^2, xy, y^2, bbox) go to its label in closed form, so no pixel is visited twice and
// no label image exists. Work buffers are sized at construction.
class Labeler {
public:
    // maxLabels bounds the provisional labels of one class plane; 0 chooses the worst
    // case of a maxWidth x maxHeight mask (a checkerboard in 4-connectivity).
    Labeler(int maxWidth, int maxHeight, int maxLabels = 0);
    ~Labeler();
    Labeler(const Labeler&) = delete;
    Labeler& operator=(const Labeler&) = delete;

    // Appends the blobs of class `cls` of `mask` to `out`, in raster order of their first
    // pixel (the largest first when largestOnly). Coordinates are offset by (dx, dy).
    // Returns the number of blobs appended (those dropped by a full list included).
    int label(const ClassMask& mask, int cls, Connectivity connectivity,
              const BlobFilter& filter, BlobList& out, int dx = 0, int dy = 0,
              int window = 0);

    // Runs that found no free provisional label since construction (0 unless maxLabels
    // was set below the worst case); their pixels are missing from the blobs.
    uint64_t overflowedRuns() const { return overflowedRuns_; }

private:
    struct Run;
    struct Label;
    int find(int label);
    static Blob makeBlob(const Label& l, int cls, int dx, int dy, int window);
    int maxWidth_, maxHeight_, maxLabels_;
    std::unique_ptr<Run[]> prevRuns_, curRuns_;
    std::unique_ptr<Label[]> labels_;
    uint64_t overflowedRuns_ = 0;
};

}  // namespace st
