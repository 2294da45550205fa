#include "mcu/stm32f4_board.h"

namespace st::fw::board {

namespace {
inline volatile uint32_t& reg(uint32_t address) { return *reinterpret_cast<volatile uint32_t*>(address); }

constexpr uint32_t kRcc = 0x40023800, kGpioA = 0x40020000, kGpioB = 0x40020400;
constexpr uint32_t kCan1 = 0x40006400, kTim3 = 0x40000400, kSysTick = 0xE000E010;
constexpr uint32_t kCoreHz = 16'000'000;
constexpr uint32_t kTicksPerUs = kCoreHz / 1'000'000;

volatile uint32_t gMillis = 0;

void gpioMode(uint32_t port, unsigned pin, uint32_t mode, uint32_t af) {
    reg(port + 0x00) = (reg(port + 0x00) & ~(3u << (pin * 2))) | (mode << (pin * 2));
    const uint32_t afr = port + (pin < 8 ? 0x20 : 0x24);
    const unsigned shift = (pin % 8) * 4;
    reg(afr) = (reg(afr) & ~(0xFu << shift)) | (af << shift);
}
}  // namespace

extern "C" void SysTick_Handler() { gMillis = gMillis + 1; }

void init() {
    reg(kRcc + 0x30) |= (1u << 0) | (1u << 1);    // AHB1ENR: GPIOA, GPIOB
    reg(kRcc + 0x40) |= (1u << 25) | (1u << 1);   // APB1ENR: CAN1, TIM3

    // SysTick: 1 kHz interrupt from the core clock.
    reg(kSysTick + 0x04) = kCoreHz / 1000 - 1;
    reg(kSysTick + 0x08) = 0;
    reg(kSysTick + 0x00) = 0x7;

    // Outputs and pins.
    gpioMode(kGpioA, 5, 1, 0);
    gpioMode(kGpioA, 7, 1, 0);
    gpioMode(kGpioA, 6, 2, 2);  // TIM3_CH1
    gpioMode(kGpioB, 8, 2, 9);  // CAN1_RX
    gpioMode(kGpioB, 9, 2, 9);  // CAN1_TX

    // TIM3: 1 MHz tick, 20 ms period, PWM mode 1 on channel 1.
    reg(kTim3 + 0x28) = kTicksPerUs - 1;   // PSC
    reg(kTim3 + 0x2C) = 20'000 - 1;        // ARR
    reg(kTim3 + 0x18) = (6u << 4) | (1u << 3);  // CCMR1: OC1M = PWM1, OC1PE
    reg(kTim3 + 0x34) = 1500;              // CCR1: centre
    reg(kTim3 + 0x20) = 1u;                // CCER: CC1E
    reg(kTim3 + 0x00) = (1u << 7) | 1u;    // CR1: ARPE, CEN

    // bxCAN1: 500 kbit/s = 16 MHz / (BRP 2 * (1 + BS1 13 + BS2 2)), automatic bus-off
    // recovery (ABOM) so a bus-off controller rejoins after 128 x 11 recessive bits.
    reg(kCan1 + 0x00) = (1u << 0) | (1u << 6);  // MCR: INRQ, ABOM (clears SLEEP)
    while ((reg(kCan1 + 0x04) & 1u) == 0) {
    }
    reg(kCan1 + 0x1C) = (0u << 24) | ((2u - 1) << 20) | ((13u - 1) << 16) | (2u - 1);
    // One 32-bit mask filter accepting everything into FIFO 0: the protocol decoder
    // filters by id range itself.
    reg(kCan1 + 0x200) |= 1u;       // FMR: FINIT
    reg(kCan1 + 0x20C) |= 1u;       // FS1R: 32-bit
    reg(kCan1 + 0x204) &= ~1u;      // FM1R: mask mode
    reg(kCan1 + 0x240) = 0;
    reg(kCan1 + 0x244) = 0;
    reg(kCan1 + 0x21C) |= 1u;       // FA1R: active
    reg(kCan1 + 0x200) &= ~1u;
    reg(kCan1 + 0x00) &= ~1u;       // leave initialisation
    while ((reg(kCan1 + 0x04) & 1u) != 0) {
    }
}

uint32_t micros() {
    uint32_t ms, val;
    do {
        ms = gMillis;
        val = reg(kSysTick + 0x08);
    } while (ms != gMillis);
    return ms * 1000 + (kCoreHz / 1000 - 1 - val) / kTicksPerUs;
}

bool canReceive(proto::CanFrame& out) {
    if ((reg(kCan1 + 0x0C) & 3u) == 0) return false;  // RF0R.FMP0
    const uint32_t rir = reg(kCan1 + 0x1B0);
    const uint32_t dlc = reg(kCan1 + 0x1B4) & 0xFu;
    const uint32_t lo = reg(kCan1 + 0x1B8), hi = reg(kCan1 + 0x1BC);
    reg(kCan1 + 0x0C) = 1u << 5;  // RFOM0: release
    // Extended ids are not part of the protocol: reported as an id the decoder rejects.
    out.id = (rir & (1u << 2)) ? 0xFFFFFFFFu : rir >> 21;
    out.len = uint8_t(dlc > 8 ? 8 : dlc);
    out.fd = false;
    for (int i = 0; i < 4; ++i) {
        out.data[i] = uint8_t(lo >> (8 * i));
        out.data[4 + i] = uint8_t(hi >> (8 * i));
    }
    return true;
}

bool canSend(const proto::CanFrame& f) {
    if (f.fd || f.len > 8) return false;                 // bxCAN is classic CAN only
    if ((reg(kCan1 + 0x08) & (1u << 26)) == 0) return false;  // TSR.TME0
    uint32_t lo = 0, hi = 0;
    for (int i = 0; i < 4; ++i) {
        lo |= uint32_t(f.data[i]) << (8 * i);
        hi |= uint32_t(f.data[4 + i]) << (8 * i);
    }
    reg(kCan1 + 0x184) = f.len;
    reg(kCan1 + 0x188) = lo;
    reg(kCan1 + 0x18C) = hi;
    reg(kCan1 + 0x180) = (f.id << 21) | 1u;  // TIR: standard id, TXRQ
    return true;
}

bool canBusOff() { return (reg(kCan1 + 0x18) & (1u << 2)) != 0; }  // ESR.BOFF

void setJawPulseUs(uint32_t us) { reg(kTim3 + 0x34) = us < 1000 ? 1000 : us > 2000 ? 2000 : us; }
void setJawClosed(bool closed) { reg(kGpioA + 0x18) = closed ? (1u << 5) : (1u << (5 + 16)); }
void setHolding(bool holding) { reg(kGpioA + 0x18) = holding ? (1u << 7) : (1u << (7 + 16)); }

}  // namespace st::fw::board
