# Tracking cost per target per frame on rendered frames (the harness from tests/track
# teaches the colours and builds the configuration as a user's clicks would).
st_add_benchmark(track_bench SOURCES track_bench.cpp DEPS track_scenario_harness)
