// Development tool: prints the tracker-vs-naive metrics of the named scenarios.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenario_harness.h"

int main(int argc, char** argv) {
    st::track::testing::RunOptions o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--both") {
            o.cameras = 2;
            continue;
        }
        if (a.rfind("--frames=", 0) == 0) {
            o.frameCount = std::atoi(a.c_str() + 9);
            continue;
        }
        std::fputs(st::track::testing::describe(st::track::testing::runScenario(a, o)).c_str(), stdout);
    }
    return 0;
}
