#include "stereo/calibration_file.h"

#include <cmath>
#include <functional>
#include <string_view>
#include <vector>

#include "stereo/calibration_checks.h"

namespace st {
namespace {

// Reads typed values out of one document, failing with the file, line and key.
class KeyReader {
public:
    explicit KeyReader(const FsDocument& doc) : doc_(doc) {}

    const FsDocument& doc() const { return doc_; }
    const FsNode* find(std::string_view key) const { return doc_.root.find(key); }

    // The first of `names` present; refuses files that give more than one.
    const FsNode* findAlias(std::initializer_list<std::string_view> names, std::string& used) const {
        const FsNode* found = nullptr;
        for (std::string_view n : names) {
            const FsNode* node = find(n);
            if (!node) continue;
            if (found)
                doc_.fail(*node, n, "given together with '" + used + "' (line " +
                                        std::to_string(found->line) + "): keep only one");
            found = node;
            used = std::string(n);
        }
        return found;
    }

    FsMatrix matrix(const FsNode& node, std::string_view key) const {
        FsMatrix m = toMatrix(doc_, node, key);
        for (size_t i = 0; i < m.data.size(); ++i)
            if (!std::isfinite(m.data[i]))
                doc_.fail(node, key,
                          "element (" + std::to_string(i / m.cols) + "," + std::to_string(i % m.cols) +
                              ") is " + formatReal(m.data[i]) + ": values must be finite");
        return m;
    }

    // A matrix of exactly rows x cols (vectors: either orientation when `anyOrientation`).
    std::vector<double> shaped(std::string_view key, int rows, int cols, const char* what,
                               bool anyOrientation = false) const {
        const FsNode* node = find(key);
        if (!node) doc_.fail(key, std::string("missing (expected ") + what + ")");
        return shapedNode(*node, key, rows, cols, what, anyOrientation);
    }
    std::vector<double> shapedNode(const FsNode& node, std::string_view key, int rows, int cols,
                                   const char* what, bool anyOrientation = false) const {
        const FsMatrix m = matrix(node, key);
        const bool ok = (m.rows == rows && m.cols == cols) ||
                        (anyOrientation && m.rows == cols && m.cols == rows);
        if (!ok)
            doc_.fail(node, key, std::string("expected ") + what + ", found a " +
                                     std::to_string(m.rows) + "x" + std::to_string(m.cols) + " matrix");
        return m.data;
    }

    // Distortion: 4, 5, 8, 12 or 14 coefficients as a row or column.
    std::array<double, 8> distortion(const FsNode& node, std::string_view key) const {
        const FsMatrix m = matrix(node, key);
        const size_t n = m.data.size();
        if ((m.rows != 1 && m.cols != 1) || !(n == 4 || n == 5 || n == 8 || n == 12 || n == 14))
            doc_.fail(node, key, "expected 4, 5, 8, 12 or 14 distortion coefficients (k1 k2 p1 p2 "
                                 "[k3 [k4 k5 k6 [s1..s4 [tx ty]]]]) as a row or column, found a " +
                                     std::to_string(m.rows) + "x" + std::to_string(m.cols) + " matrix");
        for (size_t i = 8; i < n; ++i)
            if (m.data[i] != 0)
                doc_.fail(node, key,
                          std::string(i < 12 ? "thin-prism (s1..s4)" : "tilted-sensor (tx, ty)") +
                              " coefficients are not supported by the stereo stage; coefficient " +
                              std::to_string(i + 1) + " is " + formatReal(m.data[i]));
        std::array<double, 8> d{};
        for (size_t i = 0; i < std::min<size_t>(n, 8); ++i) d[i] = m.data[i];
        return d;
    }

    std::optional<double> optionalNumber(std::string_view key) const {
        const FsNode* node = find(key);
        if (!node) return std::nullopt;
        if (!node->isNumber())
            doc_.fail(*node, key, "expected a number, found '" + node->text + "'");
        return node->real;
    }

private:
    const FsDocument& doc_;
};

void setCamera(CameraIntrinsics& cam, const std::vector<double>& K, const std::array<double, 8>& D) {
    cam.fx = K[0];
    cam.fy = K[4];
    cam.cx = K[2];
    cam.cy = K[5];
    cam.dist = D;
}

// The camera-matrix entries that must be fixed numbers; checked where lines are known.
void checkCameraMatrixForm(const KeyReader& r, const std::string& key, const std::vector<double>& K) {
    const FsNode& node = *r.find(key);
    if (K[1] != 0)
        r.doc().fail(node, key, "skew K[0][1] = " + formatReal(K[1]) + " is not supported (must be 0)");
    if (K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
        r.doc().fail(node, key, "a camera matrix has the form [fx 0 cx; 0 fy cy; 0 0 1]");
}

struct ImageSize {
    int width = 0, height = 0;
    int line = 0;
};

std::optional<ImageSize> readImageSize(const KeyReader& r) {
    const FsNode* w = r.find("image_width");
    const FsNode* h = r.find("image_height");
    const FsNode* both = r.find("image_size");
    std::optional<ImageSize> size;
    auto intValue = [&](const FsNode& n, std::string_view key) {
        if (n.kind != FsNode::Kind::kInt)
            r.doc().fail(n, key, "expected an integer number of pixels, found '" + n.text + "'");
        if (n.integer < 16 || n.integer > 32768)
            r.doc().fail(n, key, "image dimension " + n.text + " is outside 16..32768 pixels");
        return int(n.integer);
    };
    if (w || h) {
        if (!w) r.doc().fail(*h, "image_width", "missing (image_height is given)");
        if (!h) r.doc().fail(*w, "image_height", "missing (image_width is given)");
        size = ImageSize{intValue(*w, "image_width"), intValue(*h, "image_height"), w->line};
    }
    if (both) {
        if (both->kind != FsNode::Kind::kSeq || both->items.size() != 2)
            r.doc().fail(*both, "image_size", "expected [width, height]");
        const ImageSize s{intValue(both->items[0], "image_size"), intValue(both->items[1], "image_size"),
                          both->line};
        if (size && (size->width != s.width || size->height != s.height))
            r.doc().fail(*both, "image_size", "disagrees with image_width/image_height");
        size = s;
    }
    return size;
}

void checkExpectedSize(const FsDocument& doc, const ImageSize& size, const CalibrationLoadOptions& o,
                       std::string_view key) {
    if (o.imageWidth == 0 && o.imageHeight == 0) return;
    if (size.width != o.imageWidth || size.height != o.imageHeight)
        throw FileFormatError(doc.file, size.line, std::string(key),
                              "calibration is for " + std::to_string(size.width) + "x" +
                                  std::to_string(size.height) + " images, but the cameras deliver " +
                                  std::to_string(o.imageWidth) + "x" + std::to_string(o.imageHeight));
}

// R1 R2 P1 P2 (all or none) and Q (optional, checked against P1/P2 later).
std::optional<Rectification> readRectification(const KeyReader& r, bool& hasQ) {
    const char* keys[] = {"R1", "R2", "P1", "P2"};
    int present = 0;
    for (const char* k : keys) present += r.find(k) != nullptr;
    hasQ = r.find("Q") != nullptr;
    if (present == 0) {
        if (hasQ) r.doc().fail(*r.find("Q"), "Q", "given without R1, R2, P1, P2");
        return std::nullopt;
    }
    if (present < 4)
        for (const char* k : keys)
            if (!r.find(k))
                r.doc().fail(k, "missing: a rectification needs all of R1, R2, P1 and P2");
    Rectification rect;
    auto copy = [](const std::vector<double>& v, auto& dst) {
        for (size_t i = 0; i < dst.size(); ++i) dst[i] = v[i];
    };
    copy(r.shaped("R1", 3, 3, "a 3x3 rotation"), rect.R1);
    copy(r.shaped("R2", 3, 3, "a 3x3 rotation"), rect.R2);
    copy(r.shaped("P1", 3, 4, "a 3x4 projection matrix"), rect.P1);
    copy(r.shaped("P2", 3, 4, "a 3x4 projection matrix"), rect.P2);
    if (hasQ) copy(r.shaped("Q", 4, 4, "a 4x4 disparity-to-depth matrix"), rect.Q);
    return rect;
}

Mat3 readRotation(const KeyReader& r) {
    const FsNode* node = r.find("R");
    if (!node) r.doc().fail("R", "missing (expected the 3x3 rotation from left to right camera)");
    const FsMatrix m = r.matrix(*node, "R");
    if (m.data.size() == 3 && (m.rows == 1 || m.cols == 1))  // a Rodrigues rotation vector
        return rotationFromVector({m.data[0], m.data[1], m.data[2]});
    const std::vector<double> v = r.shapedNode(*node, "R", 3, 3, "a 3x3 rotation or a rotation vector");
    Mat3 R;
    for (int i = 0; i < 9; ++i) R[i] = v[i];
    return R;
}

void scaleLengths(StereoCalibration& c, double unit, const FsDocument& doc) {
    if (!(unit > 0) || !std::isfinite(unit))
        throw FileFormatError(doc.file, 0, "T", "length unit must be a positive number of metres");
    if (unit == 1.0) return;
    for (double& t : c.rig.leftToRight.T) t *= unit;
    if (c.rectification) {
        c.rectification->P2[3] *= unit;
        c.rectification->P2[7] *= unit;
        c.rectification->Q[14] /= unit;
        c.rectification->Q[15] /= unit;
    }
}

// Key origins for validation messages: which document holds a key and on which line.
KeyOrigin originIn(std::initializer_list<const FsDocument*> docs, std::string_view key) {
    for (const FsDocument* d : docs)
        if (const FsNode* n = d->root.find(key)) return {d->file, n->line, std::string(key)};
    // stereo_calib's names for the camera matrices.
    const std::string_view alias = key == "K1" ? "M1" : key == "K2" ? "M2" : "";
    if (!alias.empty())
        for (const FsDocument* d : docs)
            if (const FsNode* n = d->root.find(alias)) return {d->file, n->line, std::string(alias)};
    return {(*docs.begin())->file, 0, std::string(key)};
}

}  // namespace

StereoCalibration parseStereoCalibrationPair(const FsDocument& intrinsics, const FsDocument& extrinsics,
                                             const CalibrationLoadOptions& options) {
    const KeyReader in(intrinsics), ex(extrinsics);
    StereoCalibration c;
    c.source = intrinsics.file == extrinsics.file ? intrinsics.file
                                                  : intrinsics.file + " + " + extrinsics.file;
    std::string k1 = "K1", k2 = "K2";
    const FsNode* K1 = in.findAlias({"K1", "M1"}, k1);
    const FsNode* K2 = in.findAlias({"K2", "M2"}, k2);
    if (!K1) intrinsics.fail("M1", "missing (expected the left 3x3 camera matrix, M1 or K1)");
    if (!K2) intrinsics.fail("M2", "missing (expected the right 3x3 camera matrix, M2 or K2)");
    const FsNode* D1 = in.find("D1");
    const FsNode* D2 = in.find("D2");
    if (!D1) intrinsics.fail("D1", "missing (expected the left distortion coefficients)");
    if (!D2) intrinsics.fail("D2", "missing (expected the right distortion coefficients)");
    const auto K1v = in.shapedNode(*K1, k1, 3, 3, "a 3x3 camera matrix");
    const auto K2v = in.shapedNode(*K2, k2, 3, 3, "a 3x3 camera matrix");
    checkCameraMatrixForm(in, k1, K1v);
    checkCameraMatrixForm(in, k2, K2v);
    setCamera(c.rig.left, K1v, in.distortion(*D1, "D1"));
    setCamera(c.rig.right, K2v, in.distortion(*D2, "D2"));

    std::optional<ImageSize> size = readImageSize(in);
    if (!size) size = readImageSize(ex);
    if (size) {
        checkExpectedSize(intrinsics, *size, options, "image_width");
    } else if (options.imageWidth > 0 && options.imageHeight > 0) {
        size = ImageSize{options.imageWidth, options.imageHeight, 0};
    } else {
        intrinsics.fail("image_width",
                        "missing: the file holds no image size and none was given for the cameras");
    }
    for (CameraIntrinsics* cam : {&c.rig.left, &c.rig.right}) {
        cam->width = size->width;
        cam->height = size->height;
    }

    c.rig.leftToRight.R = readRotation(ex);
    const auto T = ex.shaped("T", 3, 1, "a 3x1 translation", true);
    c.rig.leftToRight.T = {T[0], T[1], T[2]};
    bool hasQ = false;
    c.rectification = readRectification(ex, hasQ);
    if (c.rectification && !hasQ)
        c.rectification->Q = disparityToDepthMatrix(c.rectification->P1, c.rectification->P2);
    if (auto v = ex.optionalNumber("rms")) c.rms = *v;
    if (auto v = ex.optionalNumber("epipolar_error")) c.epipolarError = *v;
    scaleLengths(c, options.lengthUnitMetres, extrinsics);

    const auto origin = [&](std::string_view key) { return originIn({&intrinsics, &extrinsics}, key); };
    checkCalibration(c, hasQ, origin);
    return c;
}

StereoCalibration parseStereoCalibration(const FsDocument& doc, const CalibrationLoadOptions& options) {
    const KeyReader r(doc);
    if (!readImageSize(r) && options.imageWidth == 0)
        doc.fail("image_width", "missing (expected image_width and image_height of the calibration)");
    return parseStereoCalibrationPair(doc, doc, options);
}

StereoCalibration loadStereoCalibration(const std::string& path, const CalibrationLoadOptions& options) {
    return parseStereoCalibration(readFileStorage(path), options);
}

StereoCalibration loadStereoCalibrationPair(const std::string& intrinsicsPath,
                                            const std::string& extrinsicsPath,
                                            const CalibrationLoadOptions& options) {
    return parseStereoCalibrationPair(readFileStorage(intrinsicsPath), readFileStorage(extrinsicsPath),
                                      options);
}

void validateStereoCalibration(const StereoCalibration& calibration, const std::string& source) {
    checkCalibration(calibration, calibration.rectification.has_value(),
                     [&](std::string_view) { return KeyOrigin{source, 0, {}}; });
}

std::string serializeStereoCalibration(const StereoCalibration& c, StorageFormat format) {
    FileStorageWriter w(format);
    w.comment("stereotrack stereo calibration (OpenCV FileStorage).");
    w.comment("X_right = R * X_left + T, T in metres; K/D as cv::calibrateCamera "
              "(k1 k2 p1 p2 k3 [k4 k5 k6]).");
    w.integer("image_width", c.rig.left.width);
    w.integer("image_height", c.rig.left.height);
    auto camera = [&](const CameraIntrinsics& cam, const char* kKey, const char* dKey) {
        const double K[9] = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
        w.matrix(kKey, 3, 3, K);
        const bool rational = cam.dist[5] != 0 || cam.dist[6] != 0 || cam.dist[7] != 0;
        w.matrix(dKey, 1, rational ? 8 : 5, std::span<const double>(cam.dist.data(), rational ? 8 : 5));
    };
    camera(c.rig.left, "K1", "D1");
    camera(c.rig.right, "K2", "D2");
    w.matrix("R", 3, 3, c.rig.leftToRight.R);
    w.matrix("T", 3, 1, c.rig.leftToRight.T);
    if (c.rectification) {
        w.matrix("R1", 3, 3, c.rectification->R1);
        w.matrix("R2", 3, 3, c.rectification->R2);
        w.matrix("P1", 3, 4, c.rectification->P1);
        w.matrix("P2", 3, 4, c.rectification->P2);
        w.matrix("Q", 4, 4, c.rectification->Q);
    }
    if (std::isfinite(c.rms)) w.real("rms", c.rms);
    if (std::isfinite(c.epipolarError)) w.real("epipolar_error", c.epipolarError);
    return w.finish();
}

void saveStereoCalibration(const StereoCalibration& calibration, const std::string& path) {
    const StorageFormat format = storageFormatFromName(path);
    validateStereoCalibration(calibration, path);
    writeFileAtomically(path, serializeStereoCalibration(calibration, format));
}

}  // namespace st
