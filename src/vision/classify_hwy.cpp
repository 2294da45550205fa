// SIMD classification kernels (Google Highway, dynamic dispatch), bit-identical to the
// scalar reference in classify_scalar.cpp. Written for Highway because the same source
// covers SSE4 / AVX2 / AVX-512 on the build hosts and NEON on the ARM boards.
//
// Every format is brought to 16-bit lanes holding one pixel's R, G, B each; RGB24, NV12
// and GREY split a byte vector into its even and odd pixels (no lane crossing), 4:2:2
// and Bayer load 16-bit units directly. The per-class tests accumulate a "violation"
// vector (saturating differences and sign bits) that is zero exactly where the pixel
// belongs, and the resulting lane masks go to the packed rows with StoreMaskBits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vision/classify_hwy.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include <cstring>

#include "hwy/highway.h"
#include "vision/classify_kernels.h"
#include "vision/pixel_colour.h"

HWY_BEFORE_NAMESPACE();
namespace st::kernels {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int64_t Target() { return HWY_TARGET; }

#if HWY_TARGET == HWY_SCALAR
// One lane per vector cannot fill whole mask bytes; CPUs this old use the reference.
void ClassifyRow(const CompiledClass* classes, int count, const RowInput& in, RowOutput out) {
    classifyRowScalar(classes, count, in, out);
}
#else

using D8 = hn::ScalableTag<uint8_t>;
using D16 = hn::Repartition<uint16_t, D8>;
using DI16 = hn::Repartition<int16_t, D8>;
using D32 = hn::Repartition<uint32_t, D8>;
using V8 = hn::Vec<D8>;
using V16 = hn::Vec<D16>;
using VI16 = hn::Vec<DI16>;
using M16 = hn::Mask<D16>;

// Per-pixel values every class shares.
struct Shared {
    V16 r, g, b, vmax, diff255;
    VI16 dr, dg;  // R - B, G - B
    bool haveHs = false;
    V16 h, s;
};

// Built by aggregate initialisation only: GCC will not inline a vector's default
// constructor into an implicitly defined one for the NEON target.
HWY_INLINE Shared shareRgb(V16 r, V16 g, V16 b) {
    const DI16 di;
    const V16 vmax = hn::Max(r, hn::Max(g, b));
    const V16 diff = hn::Sub(vmax, hn::Min(r, hn::Min(g, b)));
    const V16 zero = hn::Zero(D16());
    return Shared{r,
                  g,
                  b,
                  vmax,
                  hn::Sub(hn::ShiftLeft<8>(diff), diff),
                  hn::Sub(hn::BitCast(di, r), hn::BitCast(di, b)),
                  hn::Sub(hn::BitCast(di, g), hn::BitCast(di, b)),
                  false,
                  zero,
                  zero};
}

// One step of restoring division: shift `bit` into the remainder, subtract the divisor
// where it fits, append the quotient bit. Remainders stay below 2 * 765: int16 lanes.
HWY_INLINE void divStep(VI16& rem, VI16& q, VI16 divisor, VI16 bit) {
    const DI16 di;
    rem = hn::Add(hn::Add(rem, rem), bit);
    const auto lt = hn::Lt(rem, divisor);
    rem = hn::Sub(rem, hn::IfThenZeroElse(lt, divisor));
    q = hn::Add(hn::Add(q, q), hn::IfThenZeroElse(lt, hn::Set(di, 1)));
}

// H and S exactly as toHsv(): quotients of 8 bits by long division, rounded half up.
HWY_INLINE void computeHs(Shared& x) {
    const D16 d;
    const DI16 di;
    const VI16 one = hn::Set(di, 1), zero = hn::Zero(di);
    // S = round(255 diff / V): remainder starts at N >> 8 (< V), then N's low 8 bits.
    {
        const VI16 n = hn::BitCast(di, x.diff255);  // up to 65025: treat the bits unsigned
        const VI16 divisor = hn::BitCast(di, hn::Max(x.vmax, hn::Set(d, 1)));
        VI16 rem = hn::BitCast(di, hn::ShiftRight<8>(x.diff255)), q = zero;
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<7>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<6>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<5>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<4>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<3>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<2>(n), one));
        divStep(rem, q, divisor, hn::And(hn::ShiftRight<1>(n), one));
        divStep(rem, q, divisor, hn::And(n, one));
        const auto roundUp = hn::Not(hn::Lt(hn::Add(rem, rem), divisor));
        x.s = hn::BitCast(d, hn::Add(q, hn::IfThenElseZero(roundUp, one)));
    }
    // H = round(128 num / (3 diff)) with num in [0, 6 diff): remainder starts at num >> 1,
    // the next bit is num & 1, then zeros (num << 7 has 7 zero bits).
    {
        const VI16 r = hn::BitCast(di, x.r), g = hn::BitCast(di, x.g), b = hn::BitCast(di, x.b);
        const VI16 vmax = hn::BitCast(di, x.vmax);
        const VI16 diff = hn::BitCast(di, hn::Sub(x.vmax, hn::Min(x.r, hn::Min(x.g, x.b))));
        const auto isR = hn::Eq(vmax, r);
        const auto isG = hn::AndNot(isR, hn::Eq(vmax, g));
        const VI16 diff2 = hn::Add(diff, diff);
        VI16 num = hn::Add(hn::Sub(r, g), hn::Add(diff2, diff2));
        num = hn::IfThenElse(isG, hn::Add(hn::Sub(b, r), diff2), num);
        num = hn::IfThenElse(isR, hn::Sub(g, b), num);
        const VI16 diff6 = hn::Add(diff2, hn::Add(diff2, diff2));
        num = hn::Add(num, hn::IfThenElseZero(hn::Lt(num, zero), diff6));
        const VI16 divisor = hn::Max(hn::Add(diff2, diff), one);
        VI16 rem = hn::ShiftRight<1>(num), q = zero;
        divStep(rem, q, divisor, hn::And(num, one));
        for (int i = 0; i < 7; ++i) divStep(rem, q, divisor, zero);
        const auto roundUp = hn::Not(hn::Lt(hn::Add(rem, rem), divisor));
        q = hn::Add(q, hn::IfThenElseZero(roundUp, one));
        x.h = hn::And(hn::BitCast(d, q), hn::Set(d, 255));
    }
    x.haveHs = true;
}

// Zero exactly where the pixel satisfies class c.
HWY_INLINE V16 violation(const CompiledClass& c, Shared& x) {
    const D16 d;
    const DI16 di;
    switch (c.kind) {
        case CompiledClass::Kind::kHueWindow: {
            const VI16 f1 = hn::Add(hn::Mul(hn::Set(di, c.a1), x.dr), hn::Mul(hn::Set(di, c.b1), x.dg));
            const VI16 f2 = hn::Add(hn::Mul(hn::Set(di, c.a2), x.dr), hn::Mul(hn::Set(di, c.b2), x.dg));
            const VI16 neg = c.anyOf ? hn::And(f1, f2) : hn::Or(f1, f2);  // sign bit: outside
            const V16 sign = hn::BitCast(d, hn::ShiftRight<15>(neg));
            const V16 thr = hn::Max(hn::Mul(x.vmax, hn::Set(d, c.satMin)), hn::Set(d, 1));
            V16 v = hn::Or(sign, hn::SaturatedSub(thr, x.diff255));
            if (c.valMin > 0 || c.valMax < 255)
                v = hn::Or(v, hn::Or(hn::SaturatedSub(hn::Set(d, c.valMin), x.vmax),
                                     hn::SaturatedSub(x.vmax, hn::Set(d, c.valMax))));
            return v;
        }
        case CompiledClass::Kind::kHueSatRadius: {
            if (!x.haveHs) computeHs(x);
            const VI16 k128 = hn::Set(di, 128);
            const VI16 dh = hn::Sub(
                hn::And(hn::Add(hn::Sub(hn::BitCast(di, x.h), hn::Set(di, c.hue)), k128),
                        hn::Set(di, 255)),
                k128);
            const VI16 ds = hn::Sub(hn::BitCast(di, x.s), hn::Set(di, c.sat));
            const V16 d2 = hn::SaturatedAdd(hn::BitCast(d, hn::Mul(dh, dh)),
                                            hn::BitCast(d, hn::Mul(ds, ds)));
            V16 v = hn::SaturatedSub(d2, hn::Set(d, c.radius2));
            if (c.valMin > 0 || c.valMax < 255)
                v = hn::Or(v, hn::Or(hn::SaturatedSub(hn::Set(d, c.valMin), x.vmax),
                                     hn::SaturatedSub(x.vmax, hn::Set(d, c.valMax))));
            return v;
        }
        case CompiledClass::Kind::kRgbBox: {
            V16 v = hn::Or(hn::SaturatedSub(hn::Set(d, c.lo[0]), x.r), hn::SaturatedSub(x.r, hn::Set(d, c.hi[0])));
            v = hn::Or(v, hn::Or(hn::SaturatedSub(hn::Set(d, c.lo[1]), x.g), hn::SaturatedSub(x.g, hn::Set(d, c.hi[1]))));
            v = hn::Or(v, hn::Or(hn::SaturatedSub(hn::Set(d, c.lo[2]), x.b), hn::SaturatedSub(x.b, hn::Set(d, c.hi[2]))));
            return v;
        }
        case CompiledClass::Kind::kRgbDistance: {
            const VI16 e0 = hn::Sub(hn::BitCast(di, x.r), hn::Set(di, c.centre[0]));
            const VI16 e1 = hn::Sub(hn::BitCast(di, x.g), hn::Set(di, c.centre[1]));
            const VI16 e2 = hn::Sub(hn::BitCast(di, x.b), hn::Set(di, c.centre[2]));
            V16 sum = hn::SaturatedAdd(hn::BitCast(d, hn::Mul(e0, e0)), hn::BitCast(d, hn::Mul(e1, e1)));
            sum = hn::SaturatedAdd(sum, hn::BitCast(d, hn::Mul(e2, e2)));
            return hn::SaturatedSub(sum, hn::Set(d, c.radius2));
        }
    }
    return hn::Set(d, 1);
}

// BT.601 limited-range decode with exactly the arithmetic of yuvToRgb().
struct Chroma {
    VI16 rv, gUv, bu;  // Q6 chroma terms incl. offsets: R, G (-U -V), B
};

HWY_INLINE Chroma chromaTerms(V16 u, V16 v) {
    const D16 d;
    const DI16 di;
    const V16 u8 = hn::ShiftLeft<8>(u), v8 = hn::ShiftLeft<8>(v);
    return Chroma{
        hn::Add(hn::BitCast(di, hn::MulHigh(v8, hn::Set(d, uint16_t(yuv::kCrv)))), hn::Set(di, int16_t(yuv::kOffR))),
        hn::Sub(hn::Set(di, int16_t(yuv::kOffG)),
                hn::Add(hn::BitCast(di, hn::MulHigh(u8, hn::Set(d, uint16_t(yuv::kCgu)))),
                        hn::BitCast(di, hn::MulHigh(v8, hn::Set(d, uint16_t(yuv::kCgv)))))),
        hn::Add(hn::BitCast(di, hn::MulHigh(u8, hn::Set(d, uint16_t(yuv::kCbu)))), hn::Set(di, int16_t(yuv::kOffB)))};
}

HWY_INLINE V16 clampQ6(VI16 q6) {
    const DI16 di;
    const VI16 x = hn::ShiftRight<6>(hn::SaturatedAdd(q6, hn::Set(di, 32)));
    return hn::BitCast(D16(), hn::Min(hn::Max(x, hn::Zero(di)), hn::Set(di, 255)));
}

HWY_INLINE void decodeYuv(V16 y, const Chroma& c, V16& r, V16& g, V16& b) {
    const D16 d;
    const DI16 di;
    const V16 y8 = hn::ShiftLeft<8>(hn::Max(y, hn::Set(d, 16)));
    const VI16 yq = hn::Add(hn::BitCast(di, hn::MulHigh(y8, hn::Set(d, uint16_t(yuv::kCy)))), hn::Set(di, int16_t(yuv::kOffY)));
    r = clampQ6(hn::Add(yq, c.rv));
    g = clampQ6(hn::Add(yq, c.gUv));
    b = clampQ6(hn::SaturatedAdd(yq, c.bu));  // may exceed int16 only where B clamps to 255
}

// The packed rows being written, one per class, as bytes.
struct BitWriter {
    RowOutput out;
    int count;
    uint8_t* row(int k) const { return reinterpret_cast<uint8_t*>(out[k]); }
};

// Even/odd 16-bit masks of a byte vector's pixels -> that vector's lane mask.
HWY_INLINE hn::Mask<D8> interleaveMasks(M16 even, M16 odd) {
    const D8 d8;
    const D16 d;
    const V16 v = hn::Or(hn::And(hn::VecFromMask(d, even), hn::Set(d, 0x00FF)),
                         hn::And(hn::VecFromMask(d, odd), hn::Set(d, 0xFF00)));
    return hn::MaskFromVec(hn::BitCast(d8, v));
}

// Stores the mask bits of `lanes` pixels at pixel x; when `valid` < lanes only that many
// bits are written (the tail).
template <class D, class M>
HWY_INLINE void storeBits(D d, M m, uint8_t* row, int x, int valid, int lanes) {
    if (valid >= lanes) {
        hn::StoreMaskBits(d, m, row + x / 8);
        return;
    }
    uint8_t tmp[16] = {};  // StoreMaskBits writes at most 64 lanes / 8 bytes
    hn::StoreMaskBits(d, m, tmp);
    const int n = (valid + 7) / 8;
    if (valid & 7) tmp[n - 1] &= uint8_t((1u << (valid & 7)) - 1);
    std::memcpy(row + x / 8, tmp, size_t(n));
}

// Pixels split into even and odd 16-bit halves (RGB24/BGR24, NV12): classify both halves
// and store the interleaved mask.
HWY_INLINE void classifyEvenOdd(const CompiledClass* classes, int count, Shared& even, Shared& odd,
                                const BitWriter& w, int x, int valid) {
    const D8 d8;
    const D16 d;
    for (int k = 0; k < count; ++k) {
        const M16 me = hn::Eq(violation(classes[k], even), hn::Zero(d));
        const M16 mo = hn::Eq(violation(classes[k], odd), hn::Zero(d));
        storeBits(d8, interleaveMasks(me, mo), w.row(k), x, valid, int(hn::Lanes(d8)));
    }
}

HWY_INLINE void rgbBlock(const CompiledClass* classes, int count, const uint8_t* p, bool bgr,
                         const BitWriter& w, int x, int valid) {
    const D8 d8;
    const D16 d;
    V8 c0, c1, c2;
    hn::LoadInterleaved3(d8, p, c0, c1, c2);
    const V8 r8 = bgr ? c2 : c0, b8 = bgr ? c0 : c2;
    const V16 mask = hn::Set(d, 0x00FF);
    const V16 r = hn::BitCast(d, r8), g = hn::BitCast(d, c1), b = hn::BitCast(d, b8);
    Shared even = shareRgb(hn::And(r, mask), hn::And(g, mask), hn::And(b, mask));
    Shared odd = shareRgb(hn::ShiftRight<8>(r), hn::ShiftRight<8>(g), hn::ShiftRight<8>(b));
    classifyEvenOdd(classes, count, even, odd, w, x, valid);
}

HWY_INLINE void nv12Block(const CompiledClass* classes, int count, const uint8_t* py,
                          const uint8_t* puv, const BitWriter& w, int x, int valid) {
    const D8 d8;
    const D16 d;
    const V16 y = hn::BitCast(d, hn::LoadU(d8, py));
    const V16 uv = hn::BitCast(d, hn::LoadU(d8, puv));
    const V16 mask = hn::Set(d, 0x00FF);
    const Chroma c = chromaTerms(hn::And(uv, mask), hn::ShiftRight<8>(uv));
    V16 r, g, b;
    decodeYuv(hn::And(y, mask), c, r, g, b);
    Shared even = shareRgb(r, g, b);
    decodeYuv(hn::ShiftRight<8>(y), c, r, g, b);
    Shared odd = shareRgb(r, g, b);
    classifyEvenOdd(classes, count, even, odd, w, x, valid);
}

HWY_INLINE void packed422Block(const CompiledClass* classes, int count, const uint8_t* p,
                               bool uyvy, const BitWriter& w, int x, int valid) {
    const D8 d8;
    const D16 d;
    const D32 d32;
    const V16 v = hn::BitCast(d, hn::LoadU(d8, p));
    const auto w32 = hn::BitCast(d32, v);  // one 4:2:2 pair per 32-bit lane
    const auto byte = hn::Set(d32, 0xFF);
    const auto u32 = uyvy ? hn::And(w32, byte) : hn::And(hn::ShiftRight<8>(w32), byte);
    const auto v32 = uyvy ? hn::And(hn::ShiftRight<16>(w32), byte) : hn::ShiftRight<24>(w32);
    const V16 u = hn::BitCast(d, hn::Or(u32, hn::ShiftLeft<16>(u32)));  // both pixels of the pair
    const V16 vv = hn::BitCast(d, hn::Or(v32, hn::ShiftLeft<16>(v32)));
    const V16 y = uyvy ? hn::ShiftRight<8>(v) : hn::And(v, hn::Set(d, 0x00FF));
    V16 r, g, b;
    decodeYuv(y, chromaTerms(u, vv), r, g, b);
    Shared x16 = shareRgb(r, g, b);
    for (int k = 0; k < count; ++k) {
        const M16 m = hn::Eq(violation(classes[k], x16), hn::Zero(d));
        storeBits(d, m, w.row(k), x, valid, int(hn::Lanes(d)));
    }
}

// Bayer: 16-bit lane i holds cell i's two samples of a row; each cell decides for its
// two pixels, so the 16-bit mask read as bytes is already in pixel order.
HWY_INLINE void bayerBlock(const CompiledClass* classes, int count, const uint8_t* p0,
                           const uint8_t* p1, int ri, int bi, const BitWriter& w, int x, int valid) {
    const D8 d8;
    const D16 d;
    const V16 a = hn::BitCast(d, hn::LoadU(d8, p0)), c = hn::BitCast(d, hn::LoadU(d8, p1));
    const V16 lo = hn::Set(d, 0x00FF);
    const V16 site[4] = {hn::And(a, lo), hn::ShiftRight<8>(a), hn::And(c, lo), hn::ShiftRight<8>(c)};
    const V16 sum = hn::Add(hn::Add(site[0], site[1]), hn::Add(site[2], site[3]));
    const V16 g = hn::ShiftRight<1>(hn::Add(hn::Sub(sum, hn::Add(site[ri], site[bi])), hn::Set(d, 1)));
    Shared x16 = shareRgb(site[ri], g, site[bi]);
    for (int k = 0; k < count; ++k) {
        const M16 m = hn::Eq(violation(classes[k], x16), hn::Zero(d));
        storeBits(d8, hn::MaskFromVec(hn::BitCast(d8, hn::VecFromMask(d, m))), w.row(k), x, valid,
                  int(hn::Lanes(d8)));
    }
}

HWY_INLINE void greyBlock(const CompiledClass* classes, int count, const uint8_t* p,
                          const BitWriter& w, int x, int valid) {
    const D8 d8;
    const V8 y = hn::LoadU(d8, p);
    for (int k = 0; k < count; ++k) {
        const CompiledClass& c = classes[k];
        const V8 v = hn::Or(hn::SaturatedSub(hn::Set(d8, c.greyLo), y),
                            hn::SaturatedSub(y, hn::Set(d8, c.greyHi)));
        auto m = hn::Eq(v, hn::Zero(d8));
        if (c.greyLo > c.greyHi) m = hn::FirstN(d8, 0);
        storeBits(d8, m, w.row(k), x, valid, int(hn::Lanes(d8)));
    }
}

void ClassifyRow(const CompiledClass* classesIn, int count, const RowInput& in, RowOutput out) {
    const D8 d8;
    const int n8 = int(hn::Lanes(d8));
    const int words = (in.width + 63) / 64;
    // The tail writes only its own bytes; the rest of the last word must read zero.
    for (int k = 0; k < count; ++k) out[k][words - 1] = 0;
    // A local copy, so that stores to the rows cannot alias the models; left
    // uninitialised past `count` (default-initialising all eight cost more than a
    // 64-pixel row's classification).
    union LocalClasses {
        LocalClasses() {}
        CompiledClass c[kMaxClasses];
    } local;
    std::memcpy(local.c, classesIn, sizeof(CompiledClass) * size_t(count));
    const CompiledClass* classes = local.c;
    const BitWriter w{out, count};
    // Whole vectors straight from the row; the tail from a zero-padded copy.
    alignas(64) uint8_t buf0[HWY_MAX_BYTES * 3], buf1[HWY_MAX_BYTES];
    const int width = in.width;
    switch (in.format) {
        case PixelFormat::kRgb24:
        case PixelFormat::kBgr24: {
            const bool bgr = in.format == PixelFormat::kBgr24;
            int x = 0;
            for (; x + n8 <= width; x += n8) rgbBlock(classes, count, in.row + 3 * x, bgr, w, x, n8);
            if (x < width) {
                std::memset(buf0, 0, sizeof buf0);
                std::memcpy(buf0, in.row + 3 * x, size_t(3 * (width - x)));
                rgbBlock(classes, count, buf0, bgr, w, x, width - x);
            }
            break;
        }
        case PixelFormat::kNv12: {
            int x = 0;
            for (; x + n8 <= width; x += n8) nv12Block(classes, count, in.row + x, in.row1 + x, w, x, n8);
            if (x < width) {
                std::memset(buf0, 0, sizeof buf0);
                std::memset(buf1, 0, sizeof buf1);
                std::memcpy(buf0, in.row + x, size_t(width - x));
                std::memcpy(buf1, in.row1 + x, size_t((width - x + 1) & ~1));
                nv12Block(classes, count, buf0, buf1, w, x, width - x);
            }
            break;
        }
        case PixelFormat::kYuyv:
        case PixelFormat::kUyvy: {
            const bool uyvy = in.format == PixelFormat::kUyvy;
            const int n = n8 / 2;  // pixels per vector
            int x = 0;
            for (; x + n <= width; x += n) packed422Block(classes, count, in.row + 2 * x, uyvy, w, x, n);
            if (x < width) {
                std::memset(buf0, 0, sizeof buf0);
                std::memcpy(buf0, in.row + 2 * x, size_t(2 * ((width - x + 1) & ~1)));  // whole pairs
                packed422Block(classes, count, buf0, uyvy, w, x, width - x);
            }
            break;
        }
        case PixelFormat::kGrey: {
            int x = 0;
            for (; x + n8 <= width; x += n8) greyBlock(classes, count, in.row + x, w, x, n8);
            if (x < width) {
                std::memset(buf0, 0, sizeof buf0);
                std::memcpy(buf0, in.row + x, size_t(width - x));
                greyBlock(classes, count, buf0, w, x, width - x);
            }
            break;
        }
        default: {
            const int ri = bayerRedSite(in.format), bi = bayerBlueSite(in.format);
            int x = 0;
            for (; x + n8 <= width; x += n8)
                bayerBlock(classes, count, in.row + x, in.row1 + x, ri, bi, w, x, n8);
            const int cells = (width - x) / 2;  // an odd last column has no complete cell
            if (x < width) {
                std::memset(buf0, 0, sizeof buf0);
                std::memset(buf1, 0, sizeof buf1);
                std::memcpy(buf0, in.row + x, size_t(2 * cells));
                std::memcpy(buf1, in.row1 + x, size_t(2 * cells));
                bayerBlock(classes, count, buf0, buf1, ri, bi, w, x, 2 * cells);
            }
            break;
        }
    }
}
#endif  // HWY_TARGET == HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace st::kernels
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace st::kernels {

HWY_EXPORT(ClassifyRow);
HWY_EXPORT(Target);

void classifyRowSimd(const CompiledClass* classes, int count, const RowInput& in, RowOutput out) {
    if (in.width <= 0) return;
    HWY_DYNAMIC_DISPATCH(ClassifyRow)(classes, count, in, out);
}

const char* simdTargetName() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(Target)()); }

int64_t compiledTargets() { return HWY_TARGETS; }

}  // namespace st::kernels
#endif
