#include "calib/calibrate_command.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "calib/progress_bar.h"
#include "calib/stereo_calibrator.h"
#include "stereo/calibration_file.h"

namespace st {
namespace {

std::string usageText(const std::string& prog) {
    const std::string pad(prog.size(), ' ');
    return "usage: " + prog + " (--list FILE | --folder DIR) --square METRES --output FILE.yml|.xml\n"
    "       " + pad + " [--pattern chessboard|circles|acircles] [--cols 9] [--rows 6]\n"
    "       " + pad + " [--model independent|sample] [--fit-k3] [--no-reject] [--outlier-factor 2.5]\n"
    "       " + pad + " [--min-views 6] [--alpha -1]\n"
    "       " + prog + " --check FILE [--size WxH]\n"
    "       " + prog + " --check-pair INTRINSICS EXTRINSICS --size WxH [--unit METRES]\n"
    "Calibrates a stereo rig from image pairs of a calibration pattern (OpenCV, Zhang's\n"
    "method), or checks calibration files the way the daemon loads them.\n"
    "Exit status: 0 done, 1 calibration or check failed, 2 usage error.\n";
}

struct Usage {
    std::string prog;
    int operator()(const std::string& problem) const {
        std::fprintf(stderr, "%s: %s\n%s", prog.c_str(), problem.c_str(), usageText(prog).c_str());
        return 2;
    }
};

bool parseNumber(const std::string& s, double& v) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0';
}

bool parseSize(const std::string& s, int& w, int& h) {
    return std::sscanf(s.c_str(), "%dx%d", &w, &h) == 2 && w > 0 && h > 0;
}

}  // namespace


int runCalibrateCommand(const std::string& prog, int argc, char** argv) {
    const Usage usage{prog};
    std::map<std::string, std::string> opt;
    std::vector<std::string> pairArgs;
    for (int i = 0; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(usageText(prog).c_str(), stdout);
            return 0;
        }
        if (a == "--no-reject" || a == "--fit-k3") {
            opt[a] = "1";
        } else if (a == "--check-pair") {
            if (i + 2 >= argc) return usage("--check-pair needs two files");
            pairArgs = {argv[i + 1], argv[i + 2]};
            i += 2;
        } else if (a.rfind("--", 0) == 0) {
            if (i + 1 >= argc) return usage(a + " needs a value");
            opt[a] = argv[++i];
        } else {
            return usage("unexpected argument '" + a + "'");
        }
    }
    CalibrationLoadOptions load;
    if (opt.count("--size") && !parseSize(opt["--size"], load.imageWidth, load.imageHeight))
        return usage("--size: expected WIDTHxHEIGHT, got '" + opt["--size"] + "'");
    if (opt.count("--unit") && !parseNumber(opt["--unit"], load.lengthUnitMetres))
        return usage("--unit: expected metres per unit");
    try {
        if (opt.count("--check") || !pairArgs.empty()) {
            const StereoCalibration c =
                pairArgs.empty() ? loadStereoCalibration(opt["--check"], load)
                                 : loadStereoCalibrationPair(pairArgs[0], pairArgs[1], load);
            std::printf("%s: valid; %dx%d, baseline %.4f m, %s rectification\n", c.source.c_str(), c.rig.left.width,
                        c.rig.left.height,
                        std::sqrt(c.rig.leftToRight.T[0] * c.rig.leftToRight.T[0] +
                                  c.rig.leftToRight.T[1] * c.rig.leftToRight.T[1] +
                                  c.rig.leftToRight.T[2] * c.rig.leftToRight.T[2]),
                        c.rectification ? "stored" : "computed");
            return 0;
        }
    } catch (const FileFormatError& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }

    CalibrationSettings s;
    if (opt.count("--pattern")) {
        const auto kind = parsePatternKind(opt["--pattern"]);
        if (!kind) return usage("--pattern: expected chessboard, circles or acircles");
        s.pattern.kind = *kind;
    }
    double v;
    for (const char* key : {"--cols", "--rows", "--min-views"}) {
        if (!opt.count(key)) continue;
        if (!parseNumber(opt[key], v) || v != std::floor(v) || v < 2) return usage(std::string(key) + ": expected an integer >= 2");
        (std::strcmp(key, "--cols") == 0 ? s.pattern.columns : std::strcmp(key, "--rows") == 0 ? s.pattern.rows : s.minViews) = int(v);
    }
    if (!opt.count("--square") || !parseNumber(opt["--square"], s.pattern.spacingM) || !(s.pattern.spacingM > 0))
        return usage("--square: the pattern's square size (or circle spacing) in metres is required");
    if (opt.count("--alpha") && !parseNumber(opt["--alpha"], s.alpha)) return usage("--alpha: expected a number");
    if (opt.count("--outlier-factor") && (!parseNumber(opt["--outlier-factor"], s.outlierFactor) || !(s.outlierFactor > 1)))
        return usage("--outlier-factor: expected a number > 1");
    if (opt.count("--model")) {
        if (opt["--model"] == "sample")
            s.model = CameraModel::kOpenCvSample;
        else if (opt["--model"] == "independent")
            s.model = CameraModel::kIndependent;
        else
            return usage("--model: expected sample or independent");
    }
    s.rejectOutliers = !opt.count("--no-reject");
    s.fitK3 = opt.count("--fit-k3") > 0;
    if (!opt.count("--output")) return usage("--output is required");
    if (opt.count("--list") == opt.count("--folder")) return usage("give exactly one of --list and --folder");

    ProgressBar bar(stderr);
    s.progress = [&](const CalibrationProgress& p) { bar.update(p); };
    try {
        const auto pairs = opt.count("--list") ? imagePairsFromList(opt["--list"])
                                               : imagePairsFromFolder(opt["--folder"]);
        const CalibrationReport report = calibrateImagePairs(pairs, s);
        bar.finish();
        std::fputs(report.summary().c_str(), stdout);
        saveStereoCalibration(report.calibration, opt["--output"]);
        std::printf("written %s\n", opt["--output"].c_str());
    } catch (const std::exception& e) {
        bar.finish();
        std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
        return 1;
    }
    return 0;
}

}  // namespace st
