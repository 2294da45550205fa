#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace st {

// One requested GPIO line. Values are logical: `true` is the line's active level (an
// active-low line is driven/read low when active). Calls return 0 or -errno.
class GpioLine {
public:
    virtual ~GpioLine() = default;
    [[nodiscard]] virtual int set(bool active) = 0;      // outputs
    [[nodiscard]] virtual int get(bool& active) = 0;     // inputs, and outputs read back
    // Inputs requested with edges: waits up to timeoutMs for an edge. 1 and `active`
    // the level after it, 0 timeout, -errno.
    [[nodiscard]] virtual int waitEdge(int timeoutMs, bool& active) = 0;
};

struct GpioLineConfig {
    unsigned offset = 0;          // line number on the chip
    bool activeLow = false;
    bool initial = false;         // outputs: level right after the request
    bool edges = false;           // inputs: report both edges through waitEdge
    std::string consumer = "stereotrack";  // shown by gpioinfo / debugfs
};

// A GPIO controller (a /dev/gpiochipN). The board profile names chip and lines.
class GpioChip {
public:
    virtual ~GpioChip() = default;
    // 0, -EBUSY (another user holds the line: the kernel or a process), -EINVAL (no
    // such line), -errno.
    [[nodiscard]] virtual int requestOutput(const GpioLineConfig& c, std::unique_ptr<GpioLine>& line) = 0;
    [[nodiscard]] virtual int requestInput(const GpioLineConfig& c, std::unique_ptr<GpioLine>& line) = 0;
    virtual unsigned lineCount() const = 0;
    virtual std::string_view label() const = 0;
};

// The Linux GPIO character device through libgpiod (v1 API). `name` is a path
// (/dev/gpiochip0), a chip name (gpiochip0), label ("pl061") or number. 0 or -errno
// (-ENOENT: no such chip).
[[nodiscard]] int openGpioChip(const std::string& name, std::unique_ptr<GpioChip>& chip);

}  // namespace st
