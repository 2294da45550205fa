#!/usr/bin/env bash
# Prints the ninja targets the tests whose labels match LABEL_REGEX run in a configured
# build folder: each test's executable and every program it is handed on its command line
# (a tool the test drives), so that a CI stage builds only what its tests run (benchmarks,
# other tools and other labels' tests are skipped).
# Usage: scripts/test-targets.sh BUILD_DIR LABEL_REGEX
set -euo pipefail
build=$1
label=$2
known=$(mktemp)
trap 'rm -f "$known"' EXIT
ninja -C "$build" -t targets all | sed 's/: .*//' > "$known"
ctest --test-dir "$build" -L "$label" --show-only=json-v1 |
  /usr/bin/python3 -c '
import json, os, sys
build = os.path.realpath(sys.argv[1])
known = set(open(sys.argv[2]).read().split())
seen = set()
for test in json.load(sys.stdin)["tests"]:
    for arg in test.get("command", []):
        for word in arg.split("="):  # also --tool=PATH
            path = os.path.realpath(word)
            if not path.startswith(build + os.sep):
                continue
            target = os.path.relpath(path, build)
            if target in known and target not in seen:
                seen.add(target)
                print(target)
' "$build" "$known"
