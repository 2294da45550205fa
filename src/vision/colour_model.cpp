#include "vision/colour_model.h"

#include <cstdio>

namespace st {
namespace {

std::string format(const char* fmt, auto... args) {
    char buf[160];
    std::snprintf(buf, sizeof buf, fmt, args...);
    return buf;
}

struct Describe {
    std::string operator()(const HueWindow& m) const {
        return format("hue %d..%d sat>=%d val %d..%d", m.hueLo, m.hueHi, m.satMin, m.valMin,
                      m.valMax);
    }
    std::string operator()(const HueSatRadius& m) const {
        return format("(h,s)=(%d,%d) r=%d val %d..%d", m.hue, m.sat, m.radius, m.valMin,
                      m.valMax);
    }
    std::string operator()(const RgbBox& m) const {
        return format("rgb %d..%d %d..%d %d..%d", m.lo.r, m.hi.r, m.lo.g, m.hi.g, m.lo.b,
                      m.hi.b);
    }
    std::string operator()(const RgbDistance& m) const {
        return format("rgb (%d,%d,%d) r=%d", m.centre.r, m.centre.g, m.centre.b, m.radius);
    }
};

}  // namespace

std::string describe(const ColourModel& model) { return std::visit(Describe{}, model); }

}  // namespace st
