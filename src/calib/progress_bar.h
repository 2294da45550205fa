#pragma once

// A text progress bar for long calibration runs. On a terminal it redraws one line
// ("detect [#########.........] 13/26"); into a pipe or log it prints a line per 10%.

#include <cstdio>
#include <string>

#include "calib/stereo_calibrator.h"

namespace st {

class ProgressBar {
public:
    explicit ProgressBar(std::FILE* out);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    void update(const CalibrationProgress& p);
    void finish();  // ends the current line

    // The text drawn for one state, e.g. "detect    [##########----------]  13/26".
    static std::string render(const CalibrationProgress& p, int width = 30);

private:
    std::FILE* out_;
    bool terminal_;
    bool open_ = false;
    std::string stage_;
    int lastDecile_ = -1;
};

}  // namespace st
