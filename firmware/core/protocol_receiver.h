#pragma once
// Turns what arrives from the box (CAN frames or serial bytes) into controller inputs,
// and produces the few commands the controller sends back (arm requests). Decoding is
// the shared protocol header's; this class adds the controller's policy: which node it
// follows, which messages matter, what counts as a box fault.

#include <cstdint>

#include "core/gripper_controller.h"
#include "link/protocol/serial_framing.h"
#include "link/protocol/stereotrack_protocol.h"

namespace st::fw {

struct ReceiverConfig {
    uint16_t baseId;
    uint8_t boxNode;             // the box this controller follows
    uint32_t armRetryUs;         // interval between Arm commands while the box is disarmed
};

constexpr ReceiverConfig defaultReceiverConfig() {
    return ReceiverConfig{proto::kDefaultBaseId, 0, 500'000};
}

// Box error bits that make poses untrustworthy: the controller holds while any is set.
inline constexpr uint16_t kBoxFaultErrors =
    proto::kErrorCameraLeftLost | proto::kErrorCameraRightLost | proto::kErrorCalibration;

class ProtocolReceiver {
public:
    struct Counters {
        uint32_t accepted;         // decoded and used or deliberately ignored
        uint32_t rejected;         // failed to decode (length, value, version, type)
        uint32_t otherNode;        // valid, but from another box
        uint32_t notForUs;         // id outside the protocol's block
        uint32_t heartbeatsMissed; // gaps in the heartbeat counter
        uint32_t posesUnavailable; // gripper pose with a "not available" axis
        uint32_t commandsSent;
    };

    ProtocolReceiver(const ReceiverConfig& config, GripperController& controller);

    void onCanFrame(uint32_t nowUs, const proto::CanFrame& frame);
    void onSerialByte(uint32_t nowUs, uint8_t byte);

    // Whether the controller wants the box armed (it sends Arm until the box reports it).
    void setWantArmed(bool want) { wantArmed_ = want; }
    // A command frame to send now, if any.
    bool pollOutgoing(uint32_t nowUs, proto::CanFrame& out);

    const Counters& counters() const { return counters_; }
    const proto::SerialDeframer& serial() const { return deframer_; }
    // The last heartbeat's data, for a status display.
    const proto::Heartbeat& lastHeartbeat() const { return lastHeartbeat_; }

private:
    void dispatch(uint32_t nowUs, const proto::Message& m);
    void onPose(uint32_t nowUs, uint8_t objectId, const proto::Vec3& p);
    void onGrip(proto::GripAction action, uint16_t width);

    ReceiverConfig cfg_;
    GripperController& controller_;
    proto::SerialDeframer deframer_;
    Counters counters_{};
    proto::Heartbeat lastHeartbeat_{};
    bool haveHeartbeat_ = false;
    bool wantArmed_ = true;
    bool armSentOnce_ = false;
    uint32_t lastArmSentUs_ = 0;
};

}  // namespace st::fw
