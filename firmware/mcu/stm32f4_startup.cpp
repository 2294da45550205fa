// Reset and vector table for the STM32F405 (Cortex-M4). Only the handlers the firmware
// uses are named; everything else traps in DefaultHandler so a stray interrupt is visible
// in a debugger instead of silently returning.
#include <cstdint>

extern "C" {
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void Reset_Handler();
void SysTick_Handler();
}

extern "C" [[noreturn]] void DefaultHandler() {
    for (;;) {
    }
}

extern "C" void Reset_Handler() {
    const uint32_t* src = &_sidata;
    for (uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    for (auto fn = __init_array_start; fn < __init_array_end; ++fn) (*fn)();
    main();
    DefaultHandler();
}

namespace {
using Handler = void (*)();
constexpr int kVectors = 16 + 82;  // core exceptions + STM32F405 interrupts
}  // namespace

// Index 0 is the initial stack pointer; 1 reset; 15 SysTick.
__attribute__((section(".isr_vector"), used)) const Handler kVectorTable[kVectors] = {
    reinterpret_cast<Handler>(&_estack), Reset_Handler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, nullptr, nullptr, nullptr, nullptr,
    DefaultHandler, DefaultHandler, nullptr, DefaultHandler, SysTick_Handler,
    // Peripheral interrupts are not used (CAN is polled): all default.
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
    DefaultHandler, DefaultHandler, DefaultHandler};
