#include "scenario_harness.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "render/stereo_renderer.h"
#include "track/naive_tracker.h"
#include "vision/teach.h"

namespace st::track::testing {
namespace {

BodyPart partOf(const std::string& name) {
    if (name == "head") return BodyPart::kHead;
    if (name == "left_hand") return BodyPart::kLeftHand;
    if (name == "right_hand") return BodyPart::kRightHand;
    if (name == "left_foot") return BodyPart::kLeftFoot;
    if (name == "right_foot") return BodyPart::kRightFoot;
    return BodyPart::kNone;
}

}  // namespace

ScenarioRun runScenario(const std::string& name, const RunOptions& options) {
    render::ScenarioOptions so;
    so.frameCount = options.frameCount;
    const render::Scenario scenario = render::makeScenario(name, so);
    const render::StereoRenderer renderer(scenario);
    ScenarioRun run;
    run.scenario = name;

    // Targets and their colour classes, in scene order.
    std::vector<int> objectOf;
    std::map<std::string, int> classOf;
    std::vector<int> classTarget;  // per class: the target whose click teaches it
    const auto& objects = scenario.scene.objects;
    for (size_t i = 0; i < objects.size(); ++i) {
        if (objects[i].role != render::Role::kTarget) continue;
        if (!classOf.count(objects[i].colourClass)) {
            classOf[objects[i].colourClass] = int(classTarget.size());
            classTarget.push_back(int(objectOf.size()));
        }
        objectOf.push_back(int(i));
        run.targetNames.push_back(objects[i].name);
    }
    Image left, right;
    render::FrameTruth truth;
    renderer.render(0, left, right, &truth);
    std::array<Image*, 2> images{&left, &right};

    for (int cam = 0; cam < options.cameras; ++cam) {
        // Teach each class from a click on its most visible target in the first frame,
        // against the other classes' clicks.
        std::vector<std::pair<int, int>> clicks;
        for (size_t c = 0; c < classTarget.size(); ++c) {
            int bestObj = objectOf[size_t(classTarget[c])];
            for (size_t t = 0; t < objectOf.size(); ++t) {
                const int o = objectOf[t];
                if (classOf[objects[size_t(o)].colourClass] != int(c)) continue;
                if (truth.objects[size_t(o)].camera[size_t(cam)].visiblePx >
                    truth.objects[size_t(bestObj)].camera[size_t(cam)].visiblePx)
                    bestObj = o;
            }
            const auto& ct = truth.objects[size_t(bestObj)].camera[size_t(cam)];
            clicks.push_back({int(std::lround(ct.u)), int(std::lround(ct.v))});
        }
        renderer.render(0, left, right, nullptr);
        // Hue keys the classes (paper 1 §4.1): the shaded side of a target is as much the
        // target as the lit side, so the intensity limits are left wide.
        TeachOptions teach;
        teach.valMargin = 160;
        const std::vector<TeachResult> taught = teachFromClicks(images[size_t(cam)]->view(), clicks, {}, teach);
        TrackerConfig config = options.base;
        config.width = renderer.width();
        config.height = renderer.height();
        config.segmenter.maxWidth = config.width;
        config.segmenter.maxHeight = config.height;
        config.segmenter.classes.clear();
        for (const TeachResult& r : taught) {
            ColourClass cc;
            cc.model = r.model;
            cc.filter.minArea = 12;
            config.segmenter.classes.push_back(cc);
        }
        config.targets.clear();
        for (size_t t = 0; t < objectOf.size(); ++t) {
            TargetSpec s;
            s.name = run.targetNames[t];
            s.colourClass = classOf[objects[size_t(objectOf[t])].colourClass];
            s.part = partOf(s.name);
            config.targets.push_back(s);
        }
        Tracker tracker(config);
        NaiveTracker naive(config);
        CameraRun cr;
        // T-pose when every target is a body part and the first frame is one; else the
        // clicks (the first frame's projections).
        cr.tposeInitialised = tracker.initialiseFromTPose(images[size_t(cam)]->view());
        for (size_t t = 0; t < objectOf.size(); ++t) {
            const auto& ct = truth.objects[size_t(objectOf[t])].camera[size_t(cam)];
            if (!cr.tposeInitialised) tracker.initialiseAt(int(t), {ct.u, ct.v});
            naive.initialiseAt(int(t), {ct.u, ct.v});
        }
        MetricsAccumulator mt(int(objectOf.size())), mn(int(objectOf.size()));
        std::vector<TruthPoint> tp(objectOf.size());
        double windowPixels = 0;
        const char* trace = std::getenv("TRACK_TRACE");
        for (int f = 0; f < scenario.frameCount; ++f) {
            renderer.render(f, left, right, &truth);
            for (size_t t = 0; t < objectOf.size(); ++t) {
                const auto& ct = truth.objects[size_t(objectOf[t])].camera[size_t(cam)];
                tp[t].position = {ct.u, ct.v};
                tp[t].radius = std::sqrt(ct.silhouettePx / M_PI);
                tp[t].evaluated = ct.inImage && ct.visiblePx > 0;
                tp[t].group = classOf[objects[size_t(objectOf[t])].colourClass];
            }
            const uint64_t before = tracker.stats().windowPixels;
            const auto obs = tracker.update(images[size_t(cam)]->view());
            windowPixels += double(tracker.stats().windowPixels - before);
            for (const Observation& o : obs) cr.maxWindowArea = std::max(cr.maxWindowArea, o.window.area());
            if (trace)
                for (const Observation& o : obs)
                    if (run.targetNames[size_t(o.id)] == trace)
                        std::fprintf(stderr, "f %3d truth %7.2f %7.2f vis %4d est %7.2f %7.2f st %d m %d c %.2f err %.2f\n", f,
                                     tp[size_t(o.id)].position.x, tp[size_t(o.id)].position.y,
                                     truth.objects[size_t(objectOf[size_t(o.id)])].camera[size_t(cam)].visiblePx,
                                     o.position.x, o.position.y, int(o.state), int(o.merged), o.confidence,
                                     std::hypot(o.position.x - tp[size_t(o.id)].position.x,
                                                o.position.y - tp[size_t(o.id)].position.y));
            mt.add(tp, obs);
            if (options.naive) mn.add(tp, naive.update(images[size_t(cam)]->view()));
        }
        cr.tracker = mt.result();
        cr.naive = mn.result();
        cr.meanWindowPixels = windowPixels / scenario.frameCount;
        run.cameras.push_back(cr);
    }
    return run;
}

std::string describe(const ScenarioRun& run) {
    std::string s;
    char line[256];
    for (size_t c = 0; c < run.cameras.size(); ++c) {
        const CameraRun& cr = run.cameras[c];
        std::snprintf(line, sizeof line,
                      "%s cam %zu%s: tracker coverage %.1f%% swaps %d lost %d reacq %d | naive coverage %.1f%% "
                      "swaps %d | max window %lld px, %.0f px/frame\n",
                      run.scenario.c_str(), c, cr.tposeInitialised ? " (T-pose)" : "", 100 * cr.tracker.coverage(),
                      cr.tracker.swaps, cr.tracker.framesLost, cr.tracker.worstReacquisition,
                      100 * cr.naive.coverage(), cr.naive.swaps, (long long)cr.maxWindowArea,
                      cr.meanWindowPixels);
        s += line;
        for (size_t t = 0; t < run.targetNames.size(); ++t) {
            const TargetMetrics& m = cr.tracker.targets[t];
            const TargetMetrics& n = cr.naive.targets[t];
            std::snprintf(line, sizeof line,
                          "    %-12s eval %3d within %3d mean %.2f max %.1f swaps %d lost %d reacq %d/%d | naive "
                          "within %3d mean %.1f swaps %d\n",
                          run.targetNames[t].c_str(), m.evaluatedFrames, m.withinTolerance, m.meanError, m.maxError,
                          m.swaps, m.framesLost, m.reacquisitions, m.worstReacquisition, n.withinTolerance,
                          n.meanError, n.swaps);
            s += line;
        }
    }
    return s;
}

}  // namespace st::track::testing
