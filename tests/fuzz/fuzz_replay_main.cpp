// Runs the fuzz target without libFuzzer (the g++ builds): every file of the seed corpus,
// then a fixed number of pseudo-random inputs and mutations of the seeds, so the target
// keeps compiling and its properties keep holding in every ctest run. The real fuzzing
// is the clang build in scripts/ci.d/35-fuzz.sh.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR [RUNS]\n", argv[0]);
        return 2;
    }
    std::vector<std::vector<uint8_t>> seeds;
    for (const auto& e : std::filesystem::directory_iterator(argv[1])) {
        std::ifstream in(e.path(), std::ios::binary);
        seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (seeds.empty()) {
        std::fprintf(stderr, "%s: no seed files\n", argv[1]);
        return 1;
    }
    for (const auto& s : seeds) LLVMFuzzerTestOneInput(s.data(), s.size());
    const long runs = argc > 2 ? std::atol(argv[2]) : 20000;
    std::mt19937 rng(20261214);
    for (long i = 0; i < runs; ++i) {
        std::vector<uint8_t> in = seeds[rng() % seeds.size()];
        const int edits = 1 + int(rng() % 8);
        for (int k = 0; k < edits; ++k) {
            const unsigned op = rng() % 4;
            if (op == 0 && !in.empty()) in[rng() % in.size()] ^= uint8_t(1u << (rng() % 8));
            if (op == 1 && !in.empty()) in[rng() % in.size()] = uint8_t(rng());
            if (op == 2) in.insert(in.begin() + long(in.empty() ? 0 : rng() % in.size()), uint8_t(rng()));
            if (op == 3 && in.size() > 1) in.erase(in.begin() + long(rng() % in.size()));
        }
        LLVMFuzzerTestOneInput(in.data(), in.size());
    }
    std::printf("%zu seeds, %ld mutated inputs: no property violated\n", seeds.size(), runs);
    return 0;
}
