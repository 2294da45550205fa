#pragma once
// The few STM32F405 peripherals the reference controller uses, by register: SysTick as the
// microsecond clock, bxCAN1 (PB8 RX / PB9 TX, 500 kbit/s, polled), TIM3 CH1 on PA6 as a
// hobby-servo PWM for the jaw, PA5 as the "jaw closed" output and PA7 as the "holding"
// indicator. Clock: the reset default, HSI 16 MHz (APB1 = 16 MHz).
#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::fw::board {

void init();
uint32_t micros();  // free-running, wraps after ~71 minutes
bool canReceive(proto::CanFrame& out);
bool canSend(const proto::CanFrame& f);  // false if no mailbox free (frame not sent)
bool canBusOff();
void setJawPulseUs(uint32_t us);  // 1000..2000
void setJawClosed(bool closed);
void setHolding(bool holding);

}  // namespace st::fw::board
