// The configuration's colour keys against the vision stage's models, and teaching from
// clicks as `stereotrack teach` does it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/taught_colour.h"
#include "app/teach_command.h"
#include "core/image.h"

namespace st {
namespace {

const char kConfigHead[] =
    "[[camera]]\nname = \"l\"\nsource = \"test-pattern\"\n"
    "[[camera]]\nname = \"r\"\nsource = \"test-pattern\"\n"
    "[calibration]\nfile = \"rig.yml\"\n";

// The configuration's name, beside a calibration file it can name (only its presence
// is checked when the configuration is parsed).
std::string configName() {
    static const std::string name = [] {
        const auto dir = std::filesystem::temp_directory_path() / ("st-taught-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        std::ofstream(dir / "rig.yml") << "%YAML:1.0\n";
        return (dir / "taught.toml").string();
    }();
    return name;
}

ColourModel throughConfigFile(const ColourTeach& c) {
    const std::string text = std::string(kConfigHead) + "[[target]]\nname = \"t\"\n" + tomlOf(c) + "[output.jsonl]\n";
    const Config config = parseConfig(text, configName());
    EXPECT_EQ(config.targets.size(), 1u);
    return colourModelOf(config.targets.at(0).colour);
}

TEST(TaughtColour, EveryHueWindowSurvivesTheConfigurationBinForBin) {
    // colourTeachOf -> colourModelOf on every window of hue bins, satMin and value limits
    for (int lo = 0; lo < 256; ++lo)
        for (int hi = 0; hi < 256; ++hi) {
            const HueWindow w{uint8_t(lo), uint8_t(hi), uint8_t(1 + (lo * 7 + hi) % 255), uint8_t((lo * 3) % 128),
                              uint8_t(128 + (hi * 5) % 128)};
            TeachResult r;
            r.model = w;
            const ColourModel back = colourModelOf(colourTeachOf(r, {}, {}));
            ASSERT_EQ(std::get<HueWindow>(back), w) << lo << ".." << hi;
        }
    // and through the text the teach command prints and the daemon parses
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const HueWindow w{uint8_t(rng()), uint8_t(rng()), uint8_t(1 + rng() % 255), uint8_t(rng() % 100),
                          uint8_t(i == 0 ? 255 : 150 + rng() % 106)};
        TeachResult r;
        r.model = w;
        EXPECT_EQ(std::get<HueWindow>(throughConfigFile(colourTeachOf(r, {}, {}))), w);
    }
}

TEST(TaughtColour, RgbToleranceKeepsTheTargetAndRefusesTheBackground) {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 6);
    auto around = [&](int r, int g, int b) {
        std::vector<Rgb> v;
        for (int i = 0; i < 400; ++i)
            v.push_back(Rgb{uint8_t(std::clamp(r + noise(rng), 0.0, 255.0)), uint8_t(std::clamp(g + noise(rng), 0.0, 255.0)),
                            uint8_t(std::clamp(b + noise(rng), 0.0, 255.0))});
        return v;
    };
    const std::vector<Rgb> target = around(120, 120, 120), near = around(120, 120, 160);
    TeachResult r;
    r.model = RgbBox{};
    r.mean = Rgb{120, 120, 120};
    const ColourTeach wide = colourTeachOf(r, target, {});
    const ColourTeach tight = colourTeachOf(r, target, near);
    ASSERT_EQ(wide.kind, ColourTeach::Kind::kRgb);
    EXPECT_EQ(wide.rgb, (std::array<int, 3>{120, 120, 120}));
    auto accepted = [](const ColourTeach& c, const std::vector<Rgb>& s) {
        const auto m = std::get<RgbDistance>(colourModelOf(c));
        int n = 0;
        for (const Rgb& p : s) {
            const int dr = p.r - m.centre.r, dg = p.g - m.centre.g, db = p.b - m.centre.b;
            n += dr * dr + dg * dg + db * db <= int(m.radius) * m.radius;
        }
        return n;
    };
    EXPECT_GE(accepted(wide, target), 390);  // >= 95 % of the target's own samples
    EXPECT_LT(tight.tolerance, wide.tolerance);
    EXPECT_EQ(accepted(tight, near), 0);      // the background nearest the target is refused
    EXPECT_GE(accepted(tight, target), 300);  // and most of the target still kept
    EXPECT_EQ(std::get<RgbDistance>(throughConfigFile(tight)), std::get<RgbDistance>(colourModelOf(tight)));
}

// Two saturated discs and a grey one on a dark table.
Image threeDiscs() {
    Image img(160, 120, PixelFormat::kRgb24);
    struct Disc {
        double x, y, r;
        Rgb c;
    };
    const Disc discs[] = {{40, 40, 14, {210, 40, 40}}, {110, 70, 18, {40, 170, 60}}, {60, 95, 12, {150, 150, 150}}};
    for (int y = 0; y < img.height(); ++y) {
        uint8_t* row = img.mutableRow(y);
        for (int x = 0; x < img.width(); ++x) {
            Rgb c{30, 30, 36};
            for (const Disc& d : discs)
                if (std::hypot(x - d.x, y - d.y) <= d.r) c = d.c;
            row[3 * x] = c.r, row[3 * x + 1] = c.g, row[3 * x + 2] = c.b;
        }
    }
    return img;
}

TEST(Teach, EachClickedTargetGetsAModelThatFindsItAtTheClick) {
    const Image img = threeDiscs();
    const std::vector<TeachClick> clicks = {{"red", 40, 40}, {"green", 112, 68}, {"grey", 60, 95}};
    const auto taught = teachTargets(img.view(), clicks);
    ASSERT_EQ(taught.size(), 3u);
    const double centres[3][2] = {{40, 40}, {110, 70}, {60, 95}};
    for (size_t i = 0; i < 3; ++i) {
        SCOPED_TRACE(clicks[i].name);
        ASSERT_TRUE(taught[i].found);
        EXPECT_NEAR(taught[i].blob.cx, centres[i][0], 0.5);
        EXPECT_NEAR(taught[i].blob.cy, centres[i][1], 0.5);
        EXPECT_EQ(taught[i].taught.backgroundAccepted, 0);
    }
    // hue where there is one, RGB for the grey disc, which has none
    EXPECT_EQ(taught[0].colour.kind, ColourTeach::Kind::kHsi);
    EXPECT_EQ(taught[1].colour.kind, ColourTeach::Kind::kHsi);
    EXPECT_EQ(taught[2].colour.kind, ColourTeach::Kind::kRgb);
    const std::string toml = targetsToml(taught, "discs.ppm");
    const Config config = parseConfig(std::string(kConfigHead) + toml + "[output.jsonl]\n", configName());
    ASSERT_EQ(config.targets.size(), 3u);
    EXPECT_EQ(config.targets[1].name, "green");
    // a click outside the image is refused, naming the target
    try {
        (void)teachTargets(img.view(), std::vector<TeachClick>{{"green", 20, 10}, {"off", 160, 10}});
        FAIL() << "taught from a click off the image";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("off: click (160, 10) is outside the"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace st
