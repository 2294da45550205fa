// Prints docs/stereotrack.dbc ("dbc") or the generated part of docs/PROTOCOL.md
// ("markdown") from the protocol's signal table.
#include <cstdio>
#include <cstring>

#include "protocol_docgen.h"

int main(int argc, char** argv) {
    if (argc == 2 && std::strcmp(argv[1], "dbc") == 0) {
        std::fputs(st::test::dbcText().c_str(), stdout);
        return 0;
    }
    if (argc == 2 && std::strcmp(argv[1], "markdown") == 0) {
        std::fputs(st::test::markdownTables().c_str(), stdout);
        return 0;
    }
    std::fprintf(stderr, "usage: %s dbc|markdown\n", argv[0]);
    return 2;
}
