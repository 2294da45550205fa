#include <gpiod.h>

#include <cerrno>
#include <ctime>

#include "gpio/gpio.h"

namespace st {
namespace {

class LibgpiodLine final : public GpioLine {
public:
    explicit LibgpiodLine(gpiod_line* line) : line_(line) {}
    ~LibgpiodLine() override { gpiod_line_release(line_); }

    int set(bool active) override { return gpiod_line_set_value(line_, active ? 1 : 0) < 0 ? -errno : 0; }

    int get(bool& active) override {
        const int v = gpiod_line_get_value(line_);
        if (v < 0) return -errno;
        active = v != 0;
        return 0;
    }

    int waitEdge(int timeoutMs, bool& active) override {
        timespec ts{timeoutMs / 1000, long(timeoutMs % 1000) * 1'000'000};
        const int r = gpiod_line_event_wait(line_, &ts);
        if (r <= 0) return r < 0 ? -errno : 0;
        gpiod_line_event ev{};
        if (gpiod_line_event_read(line_, &ev) < 0) return -errno;
        // logical level: libgpiod already applies active-low to event types
        active = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
        return 1;
    }

private:
    gpiod_line* line_;
};

class LibgpiodChip final : public GpioChip {
public:
    explicit LibgpiodChip(gpiod_chip* chip) : chip_(chip) {}
    ~LibgpiodChip() override { gpiod_chip_close(chip_); }

    int requestOutput(const GpioLineConfig& c, std::unique_ptr<GpioLine>& out) override {
        gpiod_line* line = nullptr;
        if (const int r = lineAt(c.offset, line); r < 0) return r;
        const int flags = c.activeLow ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
        if (gpiod_line_request_output_flags(line, c.consumer.c_str(), flags, c.initial ? 1 : 0) < 0)
            return -errno;
        out = std::make_unique<LibgpiodLine>(line);
        return 0;
    }

    int requestInput(const GpioLineConfig& c, std::unique_ptr<GpioLine>& out) override {
        gpiod_line* line = nullptr;
        if (const int r = lineAt(c.offset, line); r < 0) return r;
        const int flags = c.activeLow ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
        const int r = c.edges ? gpiod_line_request_both_edges_events_flags(line, c.consumer.c_str(), flags)
                              : gpiod_line_request_input_flags(line, c.consumer.c_str(), flags);
        if (r < 0) return -errno;
        out = std::make_unique<LibgpiodLine>(line);
        return 0;
    }

    unsigned lineCount() const override { return gpiod_chip_num_lines(chip_); }
    std::string_view label() const override { return gpiod_chip_label(chip_); }

private:
    int lineAt(unsigned offset, gpiod_line*& line) {
        if (offset >= lineCount()) return -EINVAL;
        line = gpiod_chip_get_line(chip_, offset);
        if (!line) return -errno;
        if (gpiod_line_is_used(line)) return -EBUSY;  // the kernel (e.g. gpio-keys) or a process
        return 0;
    }

    gpiod_chip* chip_;
};

}  // namespace

int openGpioChip(const std::string& name, std::unique_ptr<GpioChip>& chip) {
    gpiod_chip* c = gpiod_chip_open_lookup(name.c_str());
    if (!c) return errno ? -errno : -ENOENT;
    chip = std::make_unique<LibgpiodChip>(c);
    return 0;
}

}  // namespace st
