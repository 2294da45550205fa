// Calibration files: exact round trips, both layouts, and every kind of damage refused
// with the file, line, key and reason (never a crash, never a silently wrong rig).
#include <gtest/gtest.h>

#include <regex>
#include <sstream>

#include "stereo/calibration_file.h"
#include "stereo_test_util.h"

namespace st {
namespace {

using test::expectFormatError;
using test::makeCalibration;

void expectSameRig(const StereoCalibration& a, const StereoCalibration& b) {
    for (const auto& [x, y] : {std::pair{&a.rig.left, &b.rig.left}, std::pair{&a.rig.right, &b.rig.right}}) {
        EXPECT_EQ(x->fx, y->fx);
        EXPECT_EQ(x->fy, y->fy);
        EXPECT_EQ(x->cx, y->cx);
        EXPECT_EQ(x->cy, y->cy);
        EXPECT_EQ(x->dist, y->dist);
        EXPECT_EQ(x->width, y->width);
        EXPECT_EQ(x->height, y->height);
    }
    EXPECT_EQ(a.rig.leftToRight.R, b.rig.leftToRight.R);
    EXPECT_EQ(a.rig.leftToRight.T, b.rig.leftToRight.T);
    ASSERT_EQ(a.rectification.has_value(), b.rectification.has_value());
    if (a.rectification) {
        EXPECT_EQ(a.rectification->R1, b.rectification->R1);
        EXPECT_EQ(a.rectification->P2, b.rectification->P2);
        EXPECT_EQ(a.rectification->Q, b.rectification->Q);
    }
}

std::string goodYaml() { return serializeStereoCalibration(makeCalibration(), StorageFormat::kYaml); }

// 1-based line of the first line starting with `prefix`.
int lineOf(const std::string& text, const std::string& prefix) {
    std::istringstream in(text);
    int n = 0;
    for (std::string l; std::getline(in, l);) {
        ++n;
        if (l.rfind(prefix, 0) == 0) return n;
    }
    ADD_FAILURE() << "no line starts with " << prefix;
    return 0;
}

// Replaces the YAML entry `key` (its line and its indented continuation) by `entry`.
std::string replaceEntry(const std::string& text, const std::string& key, const std::string& entry) {
    std::istringstream in(text);
    std::string out, l;
    bool skipping = false;
    while (std::getline(in, l)) {
        if (l.rfind(key + ":", 0) == 0) {
            skipping = true;
            out += entry;
            continue;
        }
        if (skipping && !l.empty() && l[0] == ' ') continue;
        skipping = false;
        out += l + "\n";
    }
    return out;
}

std::string matrixEntry(const std::string& key, int rows, int cols, const std::string& data,
                        const char* dt = "d") {
    return key + ": !!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " +
           std::to_string(cols) + "\n   dt: " + dt + "\n   data: [ " + data + " ]\n";
}

StereoCalibration parseText(const std::string& text, const CalibrationLoadOptions& o = {}) {
    return parseStereoCalibration(parseFileStorage(text, "calib.yml"), o);
}

TEST(CalibrationFile, RoundTripIsExactInYamlAndXml) {
    const StereoCalibration c = makeCalibration();
    for (StorageFormat f : {StorageFormat::kYaml, StorageFormat::kXml}) {
        const std::string text = serializeStereoCalibration(c, f);
        const StereoCalibration back = parseStereoCalibration(parseFileStorage(text, "c"));
        expectSameRig(c, back);
        EXPECT_EQ(back.rms, c.rms);
        EXPECT_EQ(back.epipolarError, c.epipolarError);
    }
    const std::string path = test::scratchDir() + "/st_calib_roundtrip.xml";
    saveStereoCalibration(c, path);
    expectSameRig(c, loadStereoCalibration(path, {640, 480}));
}

TEST(CalibrationFile, WithoutRectificationItIsComputed) {
    const StereoCalibration c = makeCalibration(false);
    const StereoCalibration back = parseText(serializeStereoCalibration(c, StorageFormat::kYaml));
    EXPECT_FALSE(back.rectification.has_value());
    const Rectification r = back.rectificationOrComputed();
    EXPECT_LT(rotationAngleBetween(r.R1, multiply(r.R2, c.rig.leftToRight.R)), 1e-12);
}

TEST(CalibrationFile, ReadsTheStereoCalibSamplePair) {
    // The layout OpenCV's stereo_calib writes: M1 D1 (1x14) M2 D2 / R T R1 R2 P1 P2 Q, T in
    // board squares (here 25 mm), no image size.
    StereoCalibration c = makeCalibration();
    const double square = 0.025;
    FileStorageWriter in(StorageFormat::kYaml), ex(StorageFormat::kYaml);
    auto cam = [&](const CameraIntrinsics& k, const char* m, const char* d) {
        const double K[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
        in.matrix(m, 3, 3, K);
        std::vector<double> D(14, 0.0);
        std::copy(k.dist.begin(), k.dist.end(), D.begin());
        in.matrix(d, 1, 14, D);
    };
    cam(c.rig.left, "M1", "D1");
    cam(c.rig.right, "M2", "D2");
    ex.matrix("R", 3, 3, c.rig.leftToRight.R);
    const auto& T = c.rig.leftToRight.T;
    ex.matrix("T", 3, 1, std::vector<double>{T[0] / square, T[1] / square, T[2] / square});
    Rectification r = *c.rectification;
    r.P2[3] /= square;
    r.Q[14] *= square;
    r.Q[15] *= square;
    ex.matrix("R1", 3, 3, r.R1);
    ex.matrix("R2", 3, 3, r.R2);
    ex.matrix("P1", 3, 4, r.P1);
    ex.matrix("P2", 3, 4, r.P2);
    ex.matrix("Q", 4, 4, r.Q);
    const std::string dir = test::scratchDir();
    writeFileAtomically(dir + "/st_intrinsics.yml", in.finish());
    writeFileAtomically(dir + "/st_extrinsics.yml", ex.finish());
    const StereoCalibration back = loadStereoCalibrationPair(dir + "/st_intrinsics.yml",
                                                             dir + "/st_extrinsics.yml", {640, 480, square});
    EXPECT_NEAR(back.rig.leftToRight.T[0], T[0], 1e-15);
    EXPECT_NEAR(back.rectification->P2[3], c.rectification->P2[3], 1e-12);
    EXPECT_EQ(back.rig.left.dist, c.rig.left.dist);
    EXPECT_EQ(back.rig.left.width, 640);
    // Without the camera size the pair cannot be used.
    expectFormatError([&] { loadStereoCalibrationPair(dir + "/st_intrinsics.yml", dir + "/st_extrinsics.yml", {}); },
                      {"st_intrinsics.yml", "no image size"});
    // In square units the baseline is 4.8 "m": plausible, but 25 mm squares given as
    // millimetres are not.
    expectFormatError([&] {
        loadStereoCalibrationPair(dir + "/st_intrinsics.yml", dir + "/st_extrinsics.yml", {640, 480, 25.0});
    }, {"st_extrinsics.yml:", "key 'T'", "is T in metres"});
}

struct Damage {
    const char* name;
    std::function<std::string(const std::string&)> apply;
    std::vector<std::string> expected;  // message fragments; "@KEY" = "calib.yml:<line of KEY>:"
    CalibrationLoadOptions options{};
};

std::string expand(const std::string& fragment, const std::string& text) {
    if (fragment[0] != '@') return fragment;
    return "calib.yml:" + std::to_string(lineOf(text, fragment.substr(1) + ":")) + ":";
}

TEST(CalibrationFile, EveryKindOfDamageIsRefusedClearly) {
    const std::string good = goodYaml();
    const StereoCalibration c = makeCalibration();
    const Mat3 R = c.rig.leftToRight.R;
    auto mat = [](const auto& v) {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatReal(v[i]);
        return s;
    };
    const std::vector<Damage> damages = {
        {"missing key", [](const std::string& t) { return replaceEntry(t, "K2", ""); },
         {"calib.yml", "key 'M2'", "missing"}},
        {"truncated mid-matrix", [](const std::string& t) { return t.substr(0, t.find("data:", t.find("R:")) + 12); },
         {"file ends inside a '['"}},
        {"truncated before the last keys", [](const std::string& t) { return t.substr(0, t.find("T:")); },
         {"key 'T'", "missing"}},
        {"wrong shape", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 4, "700, 0, 320, 0, 0, 700, 240, 0, 0, 0, 1, 0")); },
         {"@K1", "key 'K1'", "expected a 3x3 camera matrix, found a 3x4 matrix"}},
        {"data count", [](const std::string& t) { return replaceEntry(t, "T", matrixEntry("T", 3, 1, "-0.12, 0")); },
         {"'data' has 2 values, but rows*cols = 3*1 = 3"}},
        {"not a number", [](const std::string& t) { return replaceEntry(t, "T", matrixEntry("T", 3, 1, "-0.12, zero, 0")); },
         {"key 'T'", "must be a number", "'zero'"}},
        {"nan", [](const std::string& t) { return replaceEntry(t, "D1", matrixEntry("D1", 1, 5, "-0.2, .nan, 0, 0, 0")); },
         {"@D1", "key 'D1'", "element (0,1) is .Nan"}},
        {"infinite", [](const std::string& t) { return replaceEntry(t, "K2", matrixEntry("K2", 3, 3, "1e999, 0, 320, 0, 700, 240, 0, 0, 1")); },
         {"key 'K2'", "must be finite"}},
        {"scaled rotation", [&](const std::string& t) {
             Mat3 s = R;
             for (double& v : s) v *= 1.001;
             return replaceEntry(t, "R", matrixEntry("R", 3, 3, mat(s)));
         }, {"@R", "key 'R'", "not a rotation"}},
        {"reflection", [&](const std::string& t) {
             Mat3 s = R;
             for (int i = 0; i < 3; ++i) s[i] = -s[i];
             return replaceEntry(t, "R", matrixEntry("R", 3, 3, mat(s)));
         }, {"key 'R'", "reflection"}},
        {"cameras facing apart", [](const std::string& t) {
             return replaceEntry(t, "R", matrixEntry("R", 3, 3, "-1, 0, 0, 0, 1, 0, 0, 0, -1"));
         }, {"key 'R'", "180 degrees apart"}},
        {"image size mismatch", [](const std::string& t) { return t; },
         {"@image_width", "calibration is for 640x480 images, but the cameras deliver 1280x720"}, {1280, 720}},
        {"image size not a number", [](const std::string& t) { return std::regex_replace(t, std::regex("image_width: 640"), "image_width: 640px"); },
         {"@image_width", "key 'image_width'", "expected an integer"}},
        {"image size implausible", [](const std::string& t) { return std::regex_replace(t, std::regex("image_height: 480"), "image_height: 4"); },
         {"@image_height", "outside 16..32768"}},
        {"no image size", [](const std::string& t) { return replaceEntry(replaceEntry(t, "image_width", ""), "image_height", ""); },
         {"key 'image_width'", "missing"}},
        {"principal point outside", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 3, "700, 0, 900, 0, 700, 240, 0, 0, 1")); },
         {"@K1", "principal point (900, 240) lies outside the 640x480 image"}},
        {"negative focal", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 3, "-700, 0, 320, 0, 700, 240, 0, 0, 1")); },
         {"key 'K1'", "must be positive"}},
        {"focal implausible", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 3, "7, 0, 320, 0, 7, 240, 0, 0, 1")); },
         {"key 'K1'", "implausible"}},
        {"skew", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 3, "700, 1.5, 320, 0, 700, 240, 0, 0, 1")); },
         {"key 'K1'", "skew"}},
        {"not a camera matrix", [](const std::string& t) { return replaceEntry(t, "K1", matrixEntry("K1", 3, 3, "700, 0, 320, 0, 700, 240, 0, 0, 2")); },
         {"key 'K1'", "[fx 0 cx; 0 fy cy; 0 0 1]"}},
        {"folding distortion", [](const std::string& t) { return replaceEntry(t, "D2", matrixEntry("D2", 1, 5, "-2.5, 0, 0, 0, 0")); },
         {"@D2", "key 'D2'", "cannot be inverted"}},
        {"distortion count", [](const std::string& t) { return replaceEntry(t, "D2", matrixEntry("D2", 1, 6, "0, 0, 0, 0, 0, 0")); },
         {"key 'D2'", "4, 5, 8, 12 or 14"}},
        {"thin prism", [](const std::string& t) { return replaceEntry(t, "D2", matrixEntry("D2", 1, 12, "0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0")); },
         {"key 'D2'", "thin-prism"}},
        {"baseline in millimetres", [](const std::string& t) { return replaceEntry(t, "T", matrixEntry("T", 3, 1, "-120, 0, 0")); },
         {"@T", "key 'T'", "is T in metres"}},
        {"swapped cameras", [](const std::string& t) { return replaceEntry(t, "T", matrixEntry("T", 3, 1, "0.12, 0, 0")); },
         {"key 'T'", "swapped"}},
        {"vertical rig", [](const std::string& t) { return replaceEntry(t, "T", matrixEntry("T", 3, 1, "0, -0.12, 0")); },
         {"key 'T'", "vertically"}},
        {"rectification of another rig", [&](const std::string& t) {
             return replaceEntry(t, "R1", matrixEntry("R1", 3, 3, mat(rotationFromVector({0.01, 0.02, 0}))));
         }, {"key 'R2'", "R2 * R must equal R1"}},
        {"P2 baseline disagrees", [&](const std::string& t) {
             auto P2 = c.rectification->P2;
             P2[3] *= 1.01;
             return replaceEntry(t, "P2", matrixEntry("P2", 3, 4, mat(P2)));
         }, {"@P2", "key 'P2'", "disagrees with R2*T"}},
        {"P2 not a rectified projection", [&](const std::string& t) {
             auto P2 = c.rectification->P2;
             P2[1] = 3;
             return replaceEntry(t, "P2", matrixEntry("P2", 3, 4, mat(P2)));
         }, {"key 'P2'", "form [f 0 cx tx"}},
        {"Q inconsistent", [&](const std::string& t) {
             auto Q = c.rectification->Q;
             Q[11] *= 2;
             return replaceEntry(t, "Q", matrixEntry("Q", 4, 4, mat(Q)));
         }, {"@Q", "key 'Q'", "Q[2][3]", "does not match P1/P2"}},
        {"partial rectification", [](const std::string& t) { return replaceEntry(t, "P2", ""); },
         {"key 'P2'", "needs all of R1, R2, P1 and P2"}},
        {"duplicate key", [](const std::string& t) { return t + "K1: !!opencv-matrix\n   rows: 1\n   cols: 1\n   dt: d\n   data: [ 1 ]\n"; },
         {"key 'K1'", "duplicate key (first defined at line"}},
        {"two names for one matrix", [](const std::string& t) {
             return t + matrixEntry("M1", 3, 3, "700, 0, 320, 0, 700, 240, 0, 0, 1");
         }, {"key 'M1'", "given together with 'K1'"}},
        {"rms not a number", [](const std::string& t) { return replaceEntry(t, "rms", "rms: low\n"); },
         {"@rms", "key 'rms'", "expected a number"}},
        {"negative epipolar error", [](const std::string& t) { return replaceEntry(t, "epipolar_error", "epipolar_error: -1\n"); },
         {"key 'epipolar_error'", "0..100"}},
        {"unsupported dt", [](const std::string& t) {
             return replaceEntry(t, "T", matrixEntry("T", 3, 1, "-0.12, 0, 0", "2f"));
         }, {"key 'T'", "'dt' must be one of"}},
        {"garbage line", [](const std::string& t) { return t.substr(0, t.find("K2:")) + "@@@@\n" + t.substr(t.find("K2:")); },
         {"expected 'key: value'"}},
        {"bad indentation", [](const std::string& t) { return std::regex_replace(t, std::regex("\n   cols: 3\n"), "\n     cols: 3\n", std::regex_constants::format_first_only); },
         {"unexpected indentation"}},
    };
    for (const Damage& d : damages) {
        SCOPED_TRACE(d.name);
        const std::string text = d.apply(good);
        std::vector<std::string> expected;
        for (const auto& f : d.expected) expected.push_back(expand(f, good));
        try {
            parseText(text, d.options);
            ADD_FAILURE() << d.name << ": accepted";
        } catch (const FileFormatError& e) {
            for (const auto& f : expected)
                EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
                    << d.name << ": message '" << e.what() << "' lacks '" << f << "'";
        }
    }
    EXPECT_GE(damages.size(), 30u);
}

TEST(CalibrationFile, XmlDamageNamesTheLine) {
    const std::string xml = serializeStereoCalibration(makeCalibration(), StorageFormat::kXml);
    const std::string truncated = xml.substr(0, xml.find("<R2"));
    expectFormatError([&] { parseStereoCalibration(parseFileStorage(truncated, "c.xml")); },
                      {"c.xml:", "file ends inside <opencv_storage> opened at line 2"});
    std::string bad = xml;
    bad.replace(bad.find("<rows>3</rows>"), 14, "<rows>4</rows>");
    expectFormatError([&] { parseStereoCalibration(parseFileStorage(bad, "c.xml")); },
                      {"c.xml:" + std::to_string(lineOf(xml, "<K1") + 4) + ":", "key 'K1'", "rows*cols = 4*3"});
}

TEST(CalibrationFile, SavingRefusesAnInvalidCalibration) {
    StereoCalibration c = makeCalibration();
    c.rig.left.fx = std::nan("");
    const std::string path = test::scratchDir() + "/st_bad_save.yml";
    expectFormatError([&] { saveStereoCalibration(c, path); }, {"st_bad_save.yml", "key 'K1'", "non-finite"});
    EXPECT_THROW(readFileStorage(path), FileFormatError);  // nothing was written
}

}  // namespace
}  // namespace st
