// stereotrack-render: renders a scenario of the library to left/right PNG folders with the
// calibration (OpenCV YAML) and exact ground truth, for tests, demos and checking a box.
#include <atomic>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "render/scenario.h"
#include "render/stereo_renderer.h"
#include "render/truth_io.h"

namespace {

constexpr const char* kUsage = R"(usage: stereotrack-render --scenario NAME --out DIR [options]
       stereotrack-render --list

Renders a synthetic stereo sequence with exact ground truth. Writes
  DIR/left/000000.png ...   DIR/right/000000.png ...   (RGB, 8 bit)
  DIR/calibration.yml       K1 D1 K2 D2 R T image_width image_height (OpenCV YAML)
  DIR/truth.csv             per frame and object: 3-D centre (left camera frame, m),
                            projections, visibility, touching objects
  DIR/objects.csv           objects, colours and a click position per object
  DIR/scenario.txt          description, fps, frame count

options:
  --frames N      number of frames (default: the scenario's)
  --width W       image width (default 640; the focal length scales with it)
  --height H      image height (default 480)
  --noise SIGMA   sensor noise, grey levels per channel (default 2)
  --samples N     samples per pixel: anti-aliasing and motion blur (default 4)
  --exposure E    shutter open fraction of the frame interval, 0 = no blur
                  (default: the scenario's)
  --seed S        noise seed (default 1)
  --labels        also write DIR/left_labels, DIR/right_labels (1 + object index)
  --threads N     rendering threads (default: all cores)
  --list          list the scenarios and exit
)";

[[noreturn]] void fail(const std::string& message) {
    std::cerr << "stereotrack-render: " << message << "\n" << kUsage;
    std::exit(2);
}

template <typename T>
T parseNumber(const std::string& option, const std::string& text) {
    T value{};
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end) fail(option + " expects a number, got '" + text + "'");
    return value;
}

void writePng(const std::filesystem::path& path, const st::Image& rgb) {
    const cv::Mat view(rgb.height(), rgb.width(), CV_8UC3, const_cast<uint8_t*>(rgb.view().data),
                       size_t(rgb.stride()));
    cv::Mat bgr;
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    if (!cv::imwrite(path.string(), bgr, {cv::IMWRITE_PNG_COMPRESSION, 1}))
        throw std::runtime_error("cannot write " + path.string());
}

void writeLabels(const std::filesystem::path& path, const st::Plane& labels) {
    const cv::Mat view(labels.height(), labels.width(), CV_8UC1, labels.view().data,
                       size_t(labels.stride()));
    if (!cv::imwrite(path.string(), view, {cv::IMWRITE_PNG_COMPRESSION, 1}))
        throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
    std::string scenarioName, outDir;
    st::render::ScenarioOptions options;
    st::render::RenderOptions render;
    bool labels = false;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) fail(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--help" || arg == "-h") {
            std::cout << kUsage;
            return 0;
        } else if (arg == "--list") {
            for (std::string_view name : st::render::scenarioNames()) {
                const auto s = st::render::makeScenario(name);
                std::cout << name << " (" << s.frameCount << " frames)\n    " << s.description << "\n";
            }
            return 0;
        } else if (arg == "--scenario") {
            scenarioName = value();
        } else if (arg == "--out") {
            outDir = value();
        } else if (arg == "--frames") {
            options.frameCount = parseNumber<int>(arg, value());
        } else if (arg == "--width") {
            options.width = parseNumber<int>(arg, value());
        } else if (arg == "--height") {
            options.height = parseNumber<int>(arg, value());
        } else if (arg == "--noise") {
            render.noiseSigma = parseNumber<double>(arg, value());
        } else if (arg == "--samples") {
            render.samplesPerPixel = parseNumber<int>(arg, value());
        } else if (arg == "--exposure") {
            render.exposure = parseNumber<double>(arg, value());
        } else if (arg == "--seed") {
            render.seed = parseNumber<uint64_t>(arg, value());
        } else if (arg == "--threads") {
            threads = std::max(1u, parseNumber<unsigned>(arg, value()));
        } else if (arg == "--labels") {
            labels = true;
        } else {
            fail("unknown option '" + arg + "'");
        }
    }
    if (scenarioName.empty()) fail("--scenario is required (see --list)");
    if (outDir.empty()) fail("--out is required");
    if (render.noiseSigma < 0) fail("--noise must not be negative");
    if (render.samplesPerPixel < 1 || render.samplesPerPixel > 256) fail("--samples must be 1..256");
    if (options.frameCount < 0) fail("--frames must be positive");

    try {
        const st::render::StereoRenderer renderer(st::render::makeScenario(scenarioName, options), render);
        const auto& scenario = renderer.scenario();
        namespace fs = std::filesystem;
        const fs::path out(outDir);
        for (const char* sub : {"left", "right"}) fs::create_directories(out / sub);
        if (labels)
            for (const char* sub : {"left_labels", "right_labels"}) fs::create_directories(out / sub);

        std::vector<st::render::FrameTruth> truths(scenario.frameCount);
        std::atomic<int> next{0}, done{0};
        std::atomic<bool> failed{false};
        std::string error;
        std::mutex errorMutex;
        auto worker = [&] {
            st::Image left, right;
            st::Plane leftLabels, rightLabels;
            for (int f; (f = next++) < scenario.frameCount && !failed;) {
                try {
                    renderer.render(f, left, right, &truths[f], labels ? &leftLabels : nullptr,
                                    labels ? &rightLabels : nullptr);
                    char name[32];
                    std::snprintf(name, sizeof name, "%06d.png", f);
                    writePng(out / "left" / name, left);
                    writePng(out / "right" / name, right);
                    if (labels) {
                        writeLabels(out / "left_labels" / name, leftLabels);
                        writeLabels(out / "right_labels" / name, rightLabels);
                    }
                } catch (const std::exception& e) {
                    std::lock_guard lock(errorMutex);
                    error = e.what();
                    failed = true;
                }
                const int n = ++done;
                if (n % 10 == 0 || n == scenario.frameCount)
                    std::fprintf(stderr, "\rrendered %d/%d frames", n, scenario.frameCount);
            }
        };
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
        for (auto& t : pool) t.join();
        std::fprintf(stderr, "\n");
        if (failed) throw std::runtime_error(error);

        std::ofstream calibration(out / "calibration.yml");
        st::render::writeCalibrationYaml(calibration, scenario.rig);
        std::ofstream truth(out / "truth.csv");
        st::render::writeTruthCsvHeader(truth);
        for (const auto& t : truths) st::render::writeTruthCsvRows(truth, scenario, t);
        std::ofstream objects(out / "objects.csv");
        st::render::writeObjectsCsv(objects, scenario, truths.front());
        std::ofstream info(out / "scenario.txt");
        info << "name: " << scenario.name << "\ndescription: " << scenario.description
             << "\nfps: " << scenario.fps << "\nframes: " << scenario.frameCount
             << "\nexposure: " << (render.exposure < 0 ? scenario.exposure : render.exposure)
             << "\nnoise_sigma: " << render.noiseSigma << "\nsamples_per_pixel: " << render.samplesPerPixel
             << "\nseed: " << render.seed << "\n";
        if (!calibration || !truth || !objects || !info) throw std::runtime_error("cannot write to " + outDir);
    } catch (const std::exception& e) {
        std::cerr << "stereotrack-render: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
