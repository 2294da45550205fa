#include "calib/progress_bar.h"

#include <unistd.h>

#include <algorithm>

namespace st {

ProgressBar::ProgressBar(std::FILE* out) : out_(out), terminal_(isatty(fileno(out)) == 1) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::render(const CalibrationProgress& p, int width) {
    std::string stage(p.stage);
    stage.resize(std::max<size_t>(stage.size(), 9), ' ');
    const size_t total = std::max<size_t>(p.total, 1);
    const int filled = int(std::min(p.done, total) * size_t(width) / total);
    std::string bar = stage + " [" + std::string(size_t(filled), '#') + std::string(size_t(width - filled), '-') + "] ";
    char count[48];
    std::snprintf(count, sizeof count, "%3zu/%zu", p.done, p.total);
    return bar + count;
}

void ProgressBar::update(const CalibrationProgress& p) {
    if (stage_ != p.stage) {
        finish();
        stage_ = std::string(p.stage);
        lastDecile_ = -1;
    }
    if (terminal_) {
        std::fprintf(out_, "\r%s", render(p).c_str());
        open_ = true;
    } else {
        const int decile = int(std::min(p.done, std::max<size_t>(p.total, 1)) * 10 / std::max<size_t>(p.total, 1));
        if (decile == lastDecile_) return;
        lastDecile_ = decile;
        std::fprintf(out_, "%s\n", render(p).c_str());
    }
    std::fflush(out_);
}

void ProgressBar::finish() {
    if (open_) std::fputc('\n', out_);
    open_ = false;
    std::fflush(out_);
}

}  // namespace st
