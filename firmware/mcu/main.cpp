// Reference gripper controller main loop: poll CAN, run the control law at 1 kHz, drive
// the jaw servo and status outputs, and send Arm requests to the box. The Cartesian
// position command is published in gArmCommand for the arm's joint-space interface,
// which is specific to each arm and not part of this reference.
#include "core/gripper_controller.h"
#include "core/protocol_receiver.h"
#include "mcu/stm32f4_board.h"

namespace {
constexpr uint32_t kControlPeriodUs = 1000;
}

// Read by the arm interface (or a debugger over SWD).
volatile st::fw::ControllerOutput gArmCommand;

int main() {
    using namespace st::fw;
    board::init();
    GripperController controller(defaultControllerConfig());
    ProtocolReceiver receiver(defaultReceiverConfig(), controller);

    uint32_t lastStep = board::micros();
    for (;;) {
        const uint32_t now = board::micros();
        st::proto::CanFrame frame{};
        while (board::canReceive(frame)) receiver.onCanFrame(now, frame);
        if (receiver.pollOutgoing(now, frame)) (void)board::canSend(frame);

        const uint32_t dt = now - lastStep;
        if (dt < kControlPeriodUs) continue;
        lastStep = now;
        const ControllerOutput& out = controller.step(now, dt);
        const int32_t maxWidth = controller.config().maxJawWidth;
        board::setJawPulseUs(1000 + uint32_t(int64_t(out.jawWidth) * 1000 / (maxWidth > 0 ? maxWidth : 1)));
        board::setJawClosed(out.jaw == JawState::kClosed || out.jaw == JawState::kClosing);
        board::setHolding(out.hold != kHoldNone);
        gArmCommand.position.x = out.position.x;
        gArmCommand.position.y = out.position.y;
        gArmCommand.position.z = out.position.z;
        gArmCommand.hold = out.hold;
    }
}
