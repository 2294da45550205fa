# Reference gripper-controller firmware for Cortex-M4 (no FPU), built with arm-none-eabi;
# reports flash and RAM use and fails if any soft-float routine got linked in (the
# control law is fixed-point by design).
set -euo pipefail
build=build/firmware
cmake -S firmware -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$PWD/toolchains/arm-none-eabi.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel
cmake --build "$build"
elf="$build/stereotrack_gripper.elf"
read -r text data bss _ < <(arm-none-eabi-size -B -d "$elf" | tail -1)
echo "firmware size: flash $((text + data)) B (text $text + data $data), RAM $((data + bss)) B (data $data + bss/stack $bss)"
if arm-none-eabi-nm "$elf" | grep -E ' __aeabi_(d|f)[a-z0-9]+$|__(add|sub|mul|div)(s|d)f3'; then
  echo "error: floating-point routines linked into the firmware" >&2
  exit 1
fi
