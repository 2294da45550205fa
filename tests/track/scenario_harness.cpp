#include "scenario_harness.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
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

// Where a user clicks on a target: its centre's projection, unless that is outside the
// image (a target cut by the frame's edge), then the centroid of the part that shows.
// (A click outside the image teaches the colour from no pixels at all.)
Point2 clickOn(const render::CameraTruth& ct) {
    if (ct.inImage || ct.ownPx == 0) return {ct.u, ct.v};
    return {ct.ownU, ct.ownV};
}

}  // namespace

ScenarioTargets targetsOf(const render::Scenario& scenario) {
    ScenarioTargets st;
    const auto& objects = scenario.scene.objects;
    for (size_t i = 0; i < objects.size(); ++i) {
        if (objects[i].role != render::Role::kTarget) continue;
        if (!st.classOf.count(objects[i].colourClass)) {
            st.classOf[objects[i].colourClass] = int(st.classTarget.size());
            st.classTarget.push_back(int(st.objectOf.size()));
        }
        st.objectOf.push_back(int(i));
        st.names.push_back(objects[i].name);
    }
    return st;
}

TrackerConfig taughtConfig(const render::StereoRenderer& renderer, int cam, const TrackerConfig& base,
                           std::vector<Point2>* firstPositions) {
    const render::Scenario& scenario = renderer.scenario();
    const ScenarioTargets st = targetsOf(scenario);
    const auto& objects = scenario.scene.objects;
    Image image;
    render::FrameTruth truth;
    renderer.renderView(cam, 0, image, &truth);
    // Teach each class from a click on its most visible target in the first frame,
    // against the other classes' clicks.
    std::vector<std::pair<int, int>> clicks;
    for (size_t c = 0; c < st.classTarget.size(); ++c) {
        int bestObj = st.objectOf[size_t(st.classTarget[c])];
        for (size_t t = 0; t < st.objectOf.size(); ++t) {
            const int o = st.objectOf[t];
            if (st.classOf.at(objects[size_t(o)].colourClass) != int(c)) continue;
            if (truth.objects[size_t(o)].camera[size_t(cam)].visiblePx >
                truth.objects[size_t(bestObj)].camera[size_t(cam)].visiblePx)
                bestObj = o;
        }
        const Point2 click = clickOn(truth.objects[size_t(bestObj)].camera[size_t(cam)]);
        clicks.push_back({int(std::lround(click.x)), int(std::lround(click.y))});
    }
    // Hue keys the classes (paper 1 §4.1): the shaded side of a target is as much the
    // target as the lit side, so the intensity limits are left wide.
    TeachOptions teach;
    teach.valMargin = 160;
    teach.hueMargin = 8;
    teach.satMargin = 40;
    const std::vector<TeachResult> taught = teachFromClicks(image.view(), clicks, {}, teach);
    TrackerConfig config = base;
    config.width = renderer.width();
    config.height = renderer.height();
    config.segmenter.maxWidth = config.width;
    config.segmenter.maxHeight = config.height;
    config.segmenter.classes.clear();
    // The vision stage's sub-pixel refinement assumes one colour inside the blob; on a
    // shaded sphere the dark side's edge reads as background and the centroid moves
    // ~1 px towards the light. The binary mask's centroid is unbiased here.
    config.segmenter.refineCentroids = false;
    for (const TeachResult& r : taught) {
        ColourClass cc;
        cc.model = r.model;
        cc.filter.minArea = 12;
        config.segmenter.classes.push_back(cc);
    }
    config.targets.clear();
    if (firstPositions) firstPositions->clear();
    for (size_t t = 0; t < st.objectOf.size(); ++t) {
        TargetSpec s;
        s.name = st.names[t];
        s.colourClass = st.classOf.at(objects[size_t(st.objectOf[t])].colourClass);
        s.part = partOf(s.name);
        config.targets.push_back(s);
        if (firstPositions) firstPositions->push_back(clickOn(truth.objects[size_t(st.objectOf[t])].camera[size_t(cam)]));
    }
    return config;
}

ScenarioRun runScenario(const std::string& name, const RunOptions& options) {
    render::ScenarioOptions so;
    so.frameCount = options.frameCount;
    const render::Scenario scenario = render::makeScenario(name, so);
    const render::StereoRenderer renderer(scenario);
    ScenarioRun run;
    run.scenario = name;
    const ScenarioTargets targets = targetsOf(scenario);
    const std::vector<int>& objectOf = targets.objectOf;
    const std::map<std::string, int>& classOf = targets.classOf;
    const auto& objects = scenario.scene.objects;
    run.targetNames = targets.names;
    Image image;
    render::FrameTruth truth;

    for (int cam = 0; cam < options.cameras; ++cam) {
        std::vector<Point2> first;
        const TrackerConfig config = taughtConfig(renderer, cam, options.base, &first);
        renderer.renderView(cam, 0, image, &truth);
        Tracker tracker(config);
        NaiveTracker naive(config);
        CameraRun cr;
        // T-pose when every target is a body part and the first frame is one; else the
        // clicks (clickOn() in the first frame).
        cr.tposeInitialised = tracker.initialiseFromTPose(image.view());
        for (size_t t = 0; t < objectOf.size(); ++t) {
            if (!cr.tposeInitialised) tracker.initialiseAt(int(t), first[t]);
            naive.initialiseAt(int(t), first[t]);
        }
        const size_t nt = objectOf.size();
        // Which objects share a target's colour class (merges among them matter).
        std::vector<uint32_t> sameClass(nt, 0);
        for (size_t t = 0; t < nt; ++t)
            for (size_t o = 0; o < objects.size(); ++o)
                if (o != size_t(objectOf[t]) && objects[o].colourClass == objects[size_t(objectOf[t])].colourClass)
                    sameClass[t] |= 1u << o;
        std::vector<std::vector<TruthPoint>> truthFrames;
        std::vector<std::vector<Observation>> trackerFrames, naiveFrames;
        std::vector<std::vector<double>> offX(nt), offY(nt);
        std::vector<bool> isBox(nt);  // truth per frame (below), not centre plus offset
        for (size_t t = 0; t < nt; ++t) isBox[t] = objects[size_t(objectOf[t])].shape.kind == render::ShapeKind::kBox;
        double windowPixels = 0;
        const char* trace = std::getenv("TRACK_TRACE");
        for (int f = 0; f < scenario.frameCount; ++f) {
            // Only this camera's view: the other's would be rendered and thrown away.
            renderer.renderView(cam, f, image, &truth);
            std::vector<TruthPoint> tp(nt);
            for (size_t t = 0; t < nt; ++t) {
                const size_t o = size_t(objectOf[t]);
                const auto& ct = truth.objects[o].camera[size_t(cam)];
                // A sphere's centre is seen from any part of its outline (the tracker
                // completes cut discs), so its truth is the centre's projection (plus the
                // median offset below, < 0.2 px). A box's centre is not: the face it shows
                // and its own leg over it move its visible centroid by several pixels as
                // it steps, so its truth is the centroid of its own region (its silhouette
                // less what its own leg hides; not what the other foot or the other leg
                // hides): where a centroid tracker should put it through those.
                tp[t].position = isBox[t] && ct.ownPx > 0 ? Point2{ct.ownU, ct.ownV} : Point2{ct.u, ct.v};
                tp[t].radius = std::sqrt(ct.silhouettePx / M_PI);
                tp[t].evaluated = ct.inImage && ct.visiblePx > 0;
                tp[t].group = classOf.at(objects[o].colourClass);
                if (ct.inImage && (ct.touches & sameClass[t]) == 0 && ct.visibleFraction() > 0.5 && ct.ownPx > 0) {
                    offX[t].push_back(ct.ownU - ct.u);
                    offY[t].push_back(ct.ownV - ct.v);
                }
            }
            const uint64_t before = tracker.stats().windowPixels;
            const auto obs = tracker.update(image.view());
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
            truthFrames.push_back(tp);
            trackerFrames.emplace_back(obs.begin(), obs.end());
            if (options.naive) {
                const auto n = naive.update(image.view());
                naiveFrames.emplace_back(n.begin(), n.end());
            }
        }
        auto median = [](std::vector<double> v) {
            if (v.empty()) return 0.0;
            std::nth_element(v.begin(), v.begin() + ptrdiff_t(v.size() / 2), v.end());
            return v[v.size() / 2];
        };
        cr.offset.resize(nt);
        for (size_t t = 0; t < nt; ++t) cr.offset[t] = {median(offX[t]), median(offY[t])};
        MetricsAccumulator mt{int(nt)}, mn{int(nt)};
        for (size_t f = 0; f < truthFrames.size(); ++f) {
            for (size_t t = 0; t < nt; ++t)
                if (!isBox[t]) {
                    truthFrames[f][t].position.x += cr.offset[t].x;
                    truthFrames[f][t].position.y += cr.offset[t].y;
                }
            mt.add(truthFrames[f], trackerFrames[f]);
            if (options.naive) mn.add(truthFrames[f], naiveFrames[f]);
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
                          "    %-12s offset %5.2f %5.2f eval %3d within %3d mean %.2f max %.1f swaps %d lost %d reacq %d/%d | naive "
                          "within %3d mean %.1f swaps %d\n",
                          run.targetNames[t].c_str(), cr.offset[t].x, cr.offset[t].y, m.evaluatedFrames, m.withinTolerance, m.meanError, m.maxError,
                          m.swaps, m.framesLost, m.reacquisitions, m.worstReacquisition, n.withinTolerance,
                          n.meanError, n.swaps);
            s += line;
        }
    }
    return s;
}

}  // namespace st::track::testing
