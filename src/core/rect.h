#pragma once

#include <algorithm>
#include <cstdint>

namespace st {

// Axis-aligned pixel rectangle [x, x+width) x [y, y+height).
struct Rect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;

    constexpr bool empty() const { return width <= 0 || height <= 0; }
    constexpr int64_t area() const { return empty() ? 0 : int64_t(width) * height; }
    constexpr int right() const { return x + width; }    // one past the last column
    constexpr int bottom() const { return y + height; }  // one past the last row
    constexpr bool contains(int px, int py) const {
        return px >= x && px < right() && py >= y && py < bottom();
    }
    constexpr bool operator==(const Rect&) const = default;
};

constexpr Rect intersect(const Rect& a, const Rect& b) {
    const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
    const int x1 = std::min(a.right(), b.right()), y1 = std::min(a.bottom(), b.bottom());
    if (x1 <= x0 || y1 <= y0) return Rect{};
    return Rect{x0, y0, x1 - x0, y1 - y0};
}

// Smallest rectangle holding both (an empty input is ignored).
constexpr Rect unite(const Rect& a, const Rect& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
    const int x1 = std::max(a.right(), b.right()), y1 = std::max(a.bottom(), b.bottom());
    return Rect{x0, y0, x1 - x0, y1 - y0};
}

// Grow (or shrink, for negative `by`) the rectangle on every side.
constexpr Rect inflate(const Rect& r, int by) {
    return Rect{r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by};
}

// Round the rectangle outwards so that it starts and ends on multiples of (ax, ay).
constexpr Rect alignOutwards(const Rect& r, int ax, int ay) {
    auto down = [](int v, int a) { return v >= 0 ? v / a * a : -((-v + a - 1) / a) * a; };
    const int x0 = down(r.x, ax), y0 = down(r.y, ay);
    const int x1 = -down(-r.right(), ax), y1 = -down(-r.bottom(), ay);
    return Rect{x0, y0, x1 - x0, y1 - y0};
}

}  // namespace st
