// Calibration on rendered views of boards with a known rig (so that the metric answer is
// known exactly): chessboard and both circle grids, outlier rejection, live capture
// through FrameSource, and the grey conversion of every camera format.
#include <gtest/gtest.h>

#include <cerrno>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "calib/live_capture.h"
#include "calib/stereo_calibrator.h"
#include "stereo/geometry.h"

namespace st {
namespace {

constexpr double kTexelsPerMetre = 4000;  // board texture resolution (4 px/mm)

// The board drawn in its own plane: origin at the first point, x along columns.
cv::Mat boardTexture(const PatternSpec& s, cv::Point2d& originTexels) {
    const double sp = s.spacingM * kTexelsPerMetre;
    const double margin = 1.5 * sp;
    const double width = (s.kind == PatternKind::kAsymmetricCircles ? 2 * s.columns : s.columns + 1) * sp + 2 * margin;
    const double height = (s.rows + 1) * sp + 2 * margin;
    cv::Mat tex(int(height), int(width), CV_8UC1, cv::Scalar(255));
    originTexels = {margin + sp, margin + sp};
    if (s.kind == PatternKind::kChessboard) {
        for (int j = -1; j < s.rows; ++j)
            for (int i = -1; i < s.columns; ++i)
                if ((i + j) % 2 == 0)
                    cv::rectangle(tex, cv::Rect2d(originTexels.x + i * sp, originTexels.y + j * sp, sp, sp), cv::Scalar(0),
                                  cv::FILLED);
    } else {
        for (const cv::Point3f& p : patternObjectPoints(s))
            cv::circle(tex, cv::Point(int(originTexels.x + p.x * kTexelsPerMetre), int(originTexels.y + p.y * kTexelsPerMetre)),
                       int(sp * (s.kind == PatternKind::kCircles ? 0.3 : 0.35)), cv::Scalar(0), cv::FILLED, cv::LINE_AA);
    }
    cv::GaussianBlur(tex, tex, cv::Size(0, 0), 2.0);  // against aliasing when resampled
    return tex;
}

struct SyntheticRig {
    cv::Matx33d K[2] = {{600, 0, 322, 0, 598, 236, 0, 0, 1}, {604, 0, 316, 0, 603, 243, 0, 0, 1}};
    std::vector<double> D[2] = {{-0.12, 0.05, 0, 0, 0}, {-0.09, 0.03, 0, 0, 0}};
    cv::Matx33d R = cv::Matx33d(rotationFromVector({0.01, -0.03, 0.005}).data());
    cv::Vec3d T = cv::Vec3d(-0.1, 0.001, 0.002);
    cv::Size size{640, 480};
    std::vector<cv::Point2f> rays[2];  // undistorted normalised coordinates of every pixel

    SyntheticRig() {
        std::vector<cv::Point2f> pixels;
        for (int y = 0; y < size.height; ++y)
            for (int x = 0; x < size.width; ++x) pixels.emplace_back(float(x), float(y));
        for (int k = 0; k < 2; ++k)
            cv::undistortPoints(pixels, rays[k], K[k], D[k], cv::noArray(), cv::noArray(),
                                cv::TermCriteria(cv::TermCriteria::COUNT, 20, 0));
    }

    // Renders what camera k sees of the board at pose (Rb, tb) in the left camera frame.
    cv::Mat render(int k, const cv::Mat& tex, cv::Point2d origin, const cv::Matx33d& Rb, const cv::Vec3d& tb) const {
        cv::Matx33d Rc = Rb;
        cv::Vec3d tc = tb;
        if (k == 1) {
            Rc = R * Rb;
            tc = R * tb + T;
        }
        // Board plane: X = Rc * (u, v, 0) + tc; a ray d hits it where n . (s d - tc) = 0.
        const cv::Vec3d n(Rc(0, 2), Rc(1, 2), Rc(2, 2));
        cv::Mat mapx(size, CV_32FC1), mapy(size, CV_32FC1);
        for (int y = 0; y < size.height; ++y)
            for (int x = 0; x < size.width; ++x) {
                const cv::Point2f r = rays[k][size_t(y * size.width + x)];
                const cv::Vec3d d(r.x, r.y, 1);
                const double s = n.dot(tc) / n.dot(d);
                const cv::Vec3d local = Rc.t() * (s * d - tc);
                mapx.at<float>(y, x) = float(origin.x + local[0] * kTexelsPerMetre);
                mapy.at<float>(y, x) = float(origin.y + local[1] * kTexelsPerMetre);
            }
        cv::Mat img;
        cv::remap(tex, img, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
        return img;
    }

    // Board poses spread over depth and tilt, the board's centre near the rig's axis.
    std::vector<std::pair<cv::Matx33d, cv::Vec3d>> poses(const PatternSpec& s, int n) const {
        std::mt19937 rng(8);
        std::uniform_real_distribution<double> u(-1, 1);
        const double w = (s.kind == PatternKind::kAsymmetricCircles ? 2 * s.columns : s.columns) * s.spacingM;
        const double h = s.rows * s.spacingM;
        std::vector<std::pair<cv::Matx33d, cv::Vec3d>> out;
        for (int i = 0; i < n; ++i) {
            const Mat3 r = rotationFromVector({0.45 * u(rng), 0.45 * u(rng), 0.3 * u(rng)});
            const cv::Matx33d Rb(r.data());
            const double z = 0.45 + 0.25 * std::fabs(u(rng));
            const cv::Vec3d centre(0.05 + 0.04 * u(rng), 0.03 * u(rng), z);
            out.emplace_back(Rb, centre - Rb * cv::Vec3d(w / 2, h / 2, 0));
        }
        return out;
    }
};

const SyntheticRig& rig() {
    static const SyntheticRig r;
    return r;
}

void expectRecovers(const CalibrationReport& r, double tolerance) {
    const StereoCalibration& c = r.calibration;
    const auto& T = c.rig.leftToRight.T;
    EXPECT_NEAR(T[0], rig().T[0], tolerance * 0.1);
    EXPECT_NEAR(c.rig.left.fx, rig().K[0](0, 0), tolerance * 600);
    EXPECT_NEAR(c.rig.right.fy, rig().K[1](1, 1), tolerance * 600);
    EXPECT_LT(rotationAngleBetween(c.rig.leftToRight.R, rotationFromVector({0.01, -0.03, 0.005})), tolerance);
    EXPECT_LT(r.stereoRmsPx, 0.2);
}

class SyntheticBoards : public ::testing::TestWithParam<PatternKind> {};

TEST_P(SyntheticBoards, RecoverTheKnownRig) {
    PatternSpec spec{GetParam(), 9, 6, 0.025};
    if (GetParam() == PatternKind::kCircles) spec = {GetParam(), 7, 5, 0.03};
    if (GetParam() == PatternKind::kAsymmetricCircles) spec = {GetParam(), 4, 11, 0.02};
    cv::Point2d origin;
    const cv::Mat tex = boardTexture(spec, origin);
    CalibrationSettings s;
    s.pattern = spec;
    s.model = CameraModel::kIndependent;
    StereoCalibrator calibrator(s);
    int kept = 0;
    for (const auto& [Rb, tb] : rig().poses(spec, 10))
        kept += calibrator.addView(rig().render(0, tex, origin, Rb, tb), rig().render(1, tex, origin, Rb, tb), "view");
    EXPECT_GE(kept, 8);
    const CalibrationReport r = calibrator.calibrate();
    std::printf("%s: %d views, RMS %.3f px, baseline %.5f m (true 0.1), fx %.2f (600)\n", name(spec.kind).data(),
                r.usedViews, r.stereoRmsPx, -r.calibration.rig.leftToRight.T[0], r.calibration.rig.left.fx);
    expectRecovers(r, 5e-3);
}

INSTANTIATE_TEST_SUITE_P(Patterns, SyntheticBoards,
                         ::testing::Values(PatternKind::kChessboard, PatternKind::kCircles,
                                           PatternKind::kAsymmetricCircles),
                         [](const auto& info) { return std::string(name(info.param)); });

// A camera that serves prepared images, standing in below FrameSource.
class ImageSource : public FrameSource {
public:
    ImageSource(std::vector<cv::Mat> frames, PixelFormat format) : frames_(std::move(frames)), format_(format) {}
    int start() override {
        started_ = true;
        return 0;
    }
    void stop() override { started_ = false; }
    int next(Frame& f, int) override {
        if (!started_) return -EINVAL;
        if (next_ >= frames_.size()) return -EPIPE;
        const cv::Mat& m = frames_[next_];
        f = Frame{};
        f.image = ImageView{m.data, m.cols / (format_ == PixelFormat::kYuyv ? 2 : 1), m.rows, int(m.step), format_};
        f.timestampNs = int64_t(next_) * 33'333'333 + 1'000'000;
        f.sequence = next_;
        f.bufferId = int(next_++);
        ++outstanding_;
        return 0;
    }
    void release(const Frame&) override { --outstanding_; }
    SourceCounters counters() const override { return {}; }
    std::string_view name() const override { return "images"; }
    int outstanding_ = 0;

private:
    std::vector<cv::Mat> frames_;
    PixelFormat format_;
    size_t next_ = 0;
    bool started_ = false;
};

cv::Mat greyToYuyv(const cv::Mat& g) {
    cv::Mat out(g.rows, g.cols * 2, CV_8UC1);
    for (int y = 0; y < g.rows; ++y)
        for (int x = 0; x < g.cols; ++x) {
            out.at<uint8_t>(y, 2 * x) = g.at<uint8_t>(y, x);
            out.at<uint8_t>(y, 2 * x + 1) = 128;
        }
    return out;
}

TEST(LiveCapture, KeepsMovedBoardsFromTwoCamerasAndCalibrates) {
    const PatternSpec spec{PatternKind::kChessboard, 9, 6, 0.025};
    cv::Point2d origin;
    const cv::Mat tex = boardTexture(spec, origin);
    std::vector<cv::Mat> left, right;
    for (const auto& [Rb, tb] : rig().poses(spec, 9)) {
        for (int repeat = 0; repeat < 2; ++repeat) {  // the board held still for two frames
            left.push_back(rig().render(0, tex, origin, Rb, tb));
            right.push_back(greyToYuyv(rig().render(1, tex, origin, Rb, tb)));
        }
    }
    left.push_back(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)));  // nobody holding a board
    right.push_back(greyToYuyv(left.back()));
    ImageSource l(left, PixelFormat::kGrey), r(right, PixelFormat::kYuyv);
    CalibrationSettings s;
    s.pattern = spec;
    s.model = CameraModel::kIndependent;
    int progressCalls = 0;
    s.progress = [&](const CalibrationProgress& p) { progressCalls += p.stage == "capture"; };
    StereoCalibrator calibrator(s);
    LiveCaptureOptions o;
    o.views = 50;
    o.minBoardMotionPx = 10;
    const LiveCaptureResult res = captureCalibrationViews(l, r, calibrator, o);
    EXPECT_EQ(res.error, 0);
    EXPECT_EQ(res.pairs, 19u);
    EXPECT_EQ(res.notFound + res.tooSimilar + uint64_t(res.views), 19u);
    EXPECT_GE(res.tooSimilar, 8u);  // every repeated frame
    EXPECT_GE(res.views, 7);
    EXPECT_EQ(progressCalls, res.views);
    EXPECT_EQ(l.outstanding_, 0);  // every frame given back
    EXPECT_EQ(r.outstanding_, 0);
    expectRecovers(calibrator.calibrate(), 5e-3);
}

TEST(Calibration, RejectsAnOutlierViewAndSaysWhy) {
    const PatternSpec spec{PatternKind::kChessboard, 9, 6, 0.025};
    cv::Point2d origin;
    const cv::Mat tex = boardTexture(spec, origin);
    CalibrationSettings s;
    s.pattern = spec;
    s.model = CameraModel::kIndependent;
    StereoCalibrator calibrator(s);
    std::vector<cv::Point2f> badLeft, badRight;
    int i = 0;
    for (const auto& [Rb, tb] : rig().poses(spec, 10)) {
        const cv::Mat a = rig().render(0, tex, origin, Rb, tb), b = rig().render(1, tex, origin, Rb, tb);
        ASSERT_TRUE(calibrator.addView(a, b, "view" + std::to_string(i++)));
        if (badLeft.empty()) {
            detectPattern(a, spec, badLeft);
            detectPattern(b, spec, badRight);
        }
    }
    // A view whose right corners are off by up to 3 px (a board that moved mid-exposure).
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0, 2.0);
    for (cv::Point2f& p : badRight) p += cv::Point2f(float(noise(rng)), float(noise(rng)));
    calibrator.addDetectedView(badLeft, badRight, cv::Size(640, 480), "smeared");
    calibrator.addFailedView("missing.png", "missing.png: no such image");
    const CalibrationReport r = calibrator.calibrate();
    EXPECT_EQ(r.rejectedViews, 1);
    EXPECT_EQ(r.usedViews, 10);
    bool found = false;
    for (const ViewReport& v : r.views)
        if (v.label == "smeared") {
            found = true;
            EXPECT_FALSE(v.used);
            EXPECT_NE(v.note.find("rejected in round 1: RMS"), std::string::npos) << v.note;
            EXPECT_GT(v.rmsRightPx, 1.0);
        }
    EXPECT_TRUE(found);
    EXPECT_NE(r.summary().find("missing.png: no such image"), std::string::npos);
    expectRecovers(r, 5e-3);

    // Too few views is an error, not a guess.
    StereoCalibrator few(s);
    few.addDetectedView(badLeft, badRight, cv::Size(640, 480), "one");
    EXPECT_THROW(few.calibrate(), std::runtime_error);
}

TEST(LiveCapture, GreyFromEveryCameraFormat) {
    cv::Mat grey(8, 12, CV_8UC1);
    cv::randu(grey, 0, 256);
    auto view = [](const cv::Mat& m, int width, PixelFormat f) { return ImageView{m.data, width, m.rows, int(m.step), f}; };
    EXPECT_EQ(cv::norm(toGrey(view(grey, 12, PixelFormat::kGrey)), grey, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(toGrey(view(greyToYuyv(grey), 12, PixelFormat::kYuyv)), grey, cv::NORM_INF), 0);
    cv::Mat uyvy(8, 24, CV_8UC1, cv::Scalar(128));
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 12; ++x) uyvy.at<uint8_t>(y, 2 * x + 1) = grey.at<uint8_t>(y, x);
    EXPECT_EQ(cv::norm(toGrey(view(uyvy, 12, PixelFormat::kUyvy)), grey, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(toGrey(view(grey, 12, PixelFormat::kNv12)), grey, cv::NORM_INF), 0);
    cv::Mat rgb;
    cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
    EXPECT_LE(cv::norm(toGrey(view(rgb, 12, PixelFormat::kRgb24)), grey, cv::NORM_INF), 1);
    EXPECT_LE(cv::norm(toGrey(view(rgb, 12, PixelFormat::kBgr24)), grey, cv::NORM_INF), 1);
    // A grey scene seen through any Bayer mosaic demosaics back to (nearly) the same grey.
    const cv::Mat flat(8, 12, CV_8UC1, cv::Scalar(77));
    for (PixelFormat f : {PixelFormat::kBayerRggb, PixelFormat::kBayerBggr, PixelFormat::kBayerGrbg, PixelFormat::kBayerGbrg})
        EXPECT_LE(cv::norm(toGrey(view(flat, 12, f)), flat, cv::NORM_INF), 1);
}

}  // namespace
}  // namespace st
