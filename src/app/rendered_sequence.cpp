#include "app/rendered_sequence.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "capture/netpbm.h"
#include "render/stereo_renderer.h"
#include "render/truth_io.h"

namespace st {
namespace fs = std::filesystem;

std::string renderCacheDir() {
    if (const char* x = getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/stereotrack";
    if (const char* h = getenv("HOME"); h && *h) return std::string(h) + "/.cache/stereotrack";
    return "/tmp/stereotrack-cache";
}

namespace {

// What identifies a rendering: a folder holding this stamp was completed for it.
std::string stampOf(const std::string& scenario, int frames, int width, int height) {
    std::ostringstream s;
    s << "scenario=" << scenario << " frames=" << frames << " size=" << width << "x" << height << " v2\n";
    return s.str();
}

void readTruth(const render::StereoRenderer& renderer, const std::vector<int>& targets, RenderedSequence& out) {
    out.truth.assign(size_t(out.frames), {});
    for (int f = 0; f < out.frames; ++f) {
        const render::FrameTruth t = renderer.truth(f);
        for (int i : targets) {
            const auto& c = t.objects[size_t(i)].centre;
            out.truth[size_t(f)].push_back({c.x(), c.y(), c.z()});
        }
    }
}

}  // namespace

bool renderSequence(const std::string& scenario, int frames, int width, int height, const std::string& dir,
                    RenderedSequence& out, std::string& error) {
    render::Scenario sc;
    try {
        render::ScenarioOptions o;
        o.width = width;
        o.height = height;
        o.frameCount = frames;
        sc = render::makeScenario(scenario, o);
    } catch (const std::exception& e) {
        error = e.what();
        return false;
    }
    out.dir = dir;
    out.config = dir + "/stereotrackd.toml";
    out.frames = sc.frameCount;
    std::vector<int> targets;
    for (size_t i = 0; i < sc.scene.objects.size(); ++i)
        if (sc.scene.objects[i].role == render::Role::kTarget) targets.push_back(int(i));
    for (int i : targets) out.targets.push_back(sc.scene.objects[size_t(i)].name);
    const render::StereoRenderer renderer(sc);

    const std::string stamp = stampOf(scenario, sc.frameCount, width, height);
    {
        std::ifstream in(dir + "/.rendered");
        std::stringstream s;
        s << in.rdbuf();
        if (s.str() == stamp) {
            readTruth(renderer, targets, out);
            return true;
        }
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
    for (const char* side : {"left", "right"}) fs::create_directories(dir + "/" + side, ec);
    if (ec) {
        error = "cannot create " + dir + ": " + ec.message();
        return false;
    }

    // Frames are independent: two threads render alternate frames.
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::string threadError;
    auto work = [&] {
        Image left(width, height, PixelFormat::kRgb24), right(width, height, PixelFormat::kRgb24);
        std::string e;
        for (int f; (f = next.fetch_add(1)) < sc.frameCount && !failed;) {
            renderer.render(f, left, right);
            char name[32];
            snprintf(name, sizeof name, "%06d.ppm", f);
            if (writeNetpbm(dir + "/left/" + name, left.view(), e) < 0 ||
                writeNetpbm(dir + "/right/" + name, right.view(), e) < 0) {
                if (!failed.exchange(true)) threadError = e;
            }
        }
    };
    std::thread helper(work);
    work();
    helper.join();
    if (failed) {
        error = threadError;
        return false;
    }

    std::ofstream(dir + "/calibration.yml") << [&] {
        std::ostringstream s;
        render::writeCalibrationYaml(s, sc.rig);
        return s.str();
    }();
    {
        std::ofstream truth(dir + "/truth.csv");
        render::writeTruthCsvHeader(truth);
        for (int f = 0; f < sc.frameCount; ++f) render::writeTruthCsvRows(truth, sc, renderer.truth(f));
    }
    readTruth(renderer, targets, out);

    // Each target is taught by a click on its projection in the first left frame where
    // it is fully in view (the first frame, for the scenarios that start in view).
    std::ofstream toml(out.config);
    toml << "# " << sc.name << ": " << sc.description << "\n# Rendered by `stereotrack demo`; replays "
         << "the frames next to this file.\n\n";
    for (const char* side : {"left", "right"})
        toml << "[[camera]]\nname = \"" << side << "\"\nsource = \"replay\"\ndevice = \"" << side
             << "\"\nwidth = " << width << "\nheight = " << height << "\nformat = \"rgb24\"\nfps = "
             << int(std::lround(sc.fps)) << "\n\n";
    toml << "[calibration]\nfile = \"calibration.yml\"\n\n";
    const render::FrameTruth first = renderer.truth(0);
    for (int i : targets) {
        const auto& cam = first.objects[size_t(i)].camera[0];
        toml << "[[target]]\nname = \"" << sc.scene.objects[size_t(i)].name << "\"\n";
        if (!sc.scene.objects[size_t(i)].colourClass.empty())
            toml << "colour_class = \"" << sc.scene.objects[size_t(i)].colourClass << "\"\n";
        if (cam.inImage && cam.visibleFraction() > 0.5)
            toml << "click = [" << int(std::lround(cam.u)) << ", " << int(std::lround(cam.v)) << "]\n\n";
        else {
            // not in view at first: its colour under full light (the renderer's sRGB)
            const auto& a = sc.scene.objects[size_t(i)].albedo;
            auto srgb = [](float lin) {
                const double c = std::clamp(double(lin), 0.0, 1.0);
                return int(std::lround(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055)));
            };
            toml << "rgb = [" << srgb(a[0]) << ", " << srgb(a[1]) << ", " << srgb(a[2]) << "]\n\n";
        }
    }
    toml << "[output.jsonl]\npath = \"-\"\n";
    toml.close();
    std::ofstream(dir + "/.rendered") << stamp;
    return true;
}

}  // namespace st
