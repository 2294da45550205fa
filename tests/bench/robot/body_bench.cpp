// Mocap profile per frame: end effectors -> skeleton (with and without smoothing), BVH
// channel values, JSON line.
#include <benchmark/benchmark.h>

#include <random>

#include "../../body/body_pose_generator.h"
#include "body/bvh_writer.h"

namespace st::body {
namespace {

std::vector<EndEffectors> sequence(bool mirror) {
    const SkeletonModel m;
    std::mt19937 rng(1);
    std::vector<EndEffectors> seq;
    for (int i = 0; i < 256; ++i) {
        auto s = testing::randomPose(rng, m, mirror);
        s.effectors.timestampNs = i * 33'333'333LL;
        seq.push_back(s.effectors);
    }
    return seq;
}

void BM_BodySolve(benchmark::State& state) {
    const bool smooth = state.range(0), mirror = state.range(1);
    BodySolver::Options o;
    o.smooth = smooth;
    BodySolver solver(SkeletonModel{}, o);
    const auto seq = sequence(mirror);
    BodyPose pose;
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(solver.solve(seq[i++ % seq.size()], pose));
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations());
}
// mirror=1: poses the priors explain (no heading search); 0: random asymmetric poses.
BENCHMARK(BM_BodySolve)->ArgNames({"smooth", "prior_consistent"})->Args({0, 1})->Args({1, 1})->Args({0, 0});

void BM_TwoBoneIk(benchmark::State& state) {
    TwoBoneProblem p{Vec3::Zero(), Vec3(0.3, 0.2, 0.1), 0.3, 0.3, Vec3(0, 1, 0), Vec3::UnitZ(), 150, 0.04};
    for (auto _ : state) {
        p.target.x() += 1e-9;
        benchmark::DoNotOptimize(solveTwoBone(p));
    }
}
BENCHMARK(BM_TwoBoneIk);

void BM_BvhFrameAndJson(benchmark::State& state) {
    BodySolver solver(SkeletonModel{});
    BodyPose pose;
    solver.solve(sequence(true)[0], pose);
    std::array<double, kBvhChannelCount> v;
    char line[2048];
    for (auto _ : state) {
        bvhFrameValues(pose, BvhOptions{}, v);
        benchmark::DoNotOptimize(formatPoseJson(pose, line, sizeof line));
        benchmark::DoNotOptimize(v.data());
    }
}
BENCHMARK(BM_BvhFrameAndJson);

}  // namespace
}  // namespace st::body

BENCHMARK_MAIN();
