# libFuzzer smoke run of the protocol decoders (tests/fuzz/protocol_fuzz.cpp): built with
# clang, ASan and UBSan, started from the checked-in seed corpus, for a fixed time so it
# stays alive in CI. The long runs (>= 10 min) are done by hand: see tests/fuzz/README.md.
set -euo pipefail
out=build/fuzz
mkdir -p "$out/corpus"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Wall -Wextra -Werror -Isrc -Ifirmware \
  tests/fuzz/protocol_fuzz.cpp firmware/core/gripper_controller.cpp firmware/core/protocol_receiver.cpp \
  -o "$out/protocol_fuzz"
"$out/protocol_fuzz" -max_total_time="${STEREOTRACK_FUZZ_SECONDS:-20}" -print_final_stats=1 \
  "$out/corpus" tests/fuzz/corpus 2>&1 | tail -15
