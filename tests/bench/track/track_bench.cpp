// Tracking cost per target per frame (µs): the tracker (search windows around each
// predicted target, overlap handling) against the naive baseline (whole-frame
// segmentation, nearest blob), on the same pre-rendered VGA frames of a scenario.
// Run by hand on a quiet machine (docs/PERFORMANCE.md gives the command).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/stereo_renderer.h"
#include "scenario_harness.h"
#include "track/naive_tracker.h"
#include "track/tracker.h"

namespace {

using namespace st;
using namespace st::track;

struct Sequence {
    TrackerConfig config;
    std::vector<Point2> first;
    std::vector<Image> frames;
};

// Frames rendered once per scenario (rendering is not what is measured).
const Sequence& sequence(const std::string& name, int frames) {
    static std::map<std::string, std::unique_ptr<Sequence>> cache;
    auto& s = cache[name];
    if (!s) {
        s = std::make_unique<Sequence>();
        render::ScenarioOptions o;
        o.frameCount = frames;
        const render::StereoRenderer renderer(render::makeScenario(name, o));
        s->config = testing::taughtConfig(renderer, 0, {}, &s->first);
        Image right;
        for (int f = 0; f < frames; ++f) {
            s->frames.emplace_back();
            renderer.render(f, s->frames.back(), right);
        }
    }
    return *s;
}

template <class T>
void runSequence(benchmark::State& state, const char* name) {
    const Sequence& s = sequence(name, 120);
    const double targets = double(s.config.targets.size());
    int64_t frames = 0;
    for (auto _ : state) {
        state.PauseTiming();
        T t(s.config);
        for (size_t i = 0; i < s.first.size(); ++i) t.initialiseAt(int(i), s.first[i]);
        state.ResumeTiming();
        for (const Image& f : s.frames) benchmark::DoNotOptimize(t.update(f.view()).data());
        frames += int64_t(s.frames.size());
    }
    // Seconds per (target x frame), shown in µs.
    state.counters["us_per_target_frame"] = benchmark::Counter(
        double(frames) * targets * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.SetItemsProcessed(frames);
}

void BM_Tracker_TposeHandsCrossFace(benchmark::State& s) { runSequence<Tracker>(s, "tpose_hands_cross_face"); }
void BM_Naive_TposeHandsCrossFace(benchmark::State& s) { runSequence<NaiveTracker>(s, "tpose_hands_cross_face"); }
void BM_Tracker_ThreeMerge(benchmark::State& s) { runSequence<Tracker>(s, "three_merge"); }
void BM_Naive_ThreeMerge(benchmark::State& s) { runSequence<NaiveTracker>(s, "three_merge"); }
void BM_Tracker_FastSwings(benchmark::State& s) { runSequence<Tracker>(s, "fast_swings"); }
void BM_Naive_FastSwings(benchmark::State& s) { runSequence<NaiveTracker>(s, "fast_swings"); }

BENCHMARK(BM_Tracker_TposeHandsCrossFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Naive_TposeHandsCrossFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tracker_ThreeMerge)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Naive_ThreeMerge)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Tracker_FastSwings)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Naive_FastSwings)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
