#pragma once

#include <memory>
#include <string>

#include "app/config.h"
#include "app/pipeline.h"

namespace st {

// The controller-facing outputs, in the wire protocol of src/link/protocol: classic CAN
// (FrameInfo, then TargetPosition/Velocity/Status per target) on a SocketCAN interface,
// and COBS-framed packets (FrameInfo, then one TargetFd per target) on a serial tty. Both
// transports queue what the bus or tty cannot take now and drop the oldest data when
// full, so write() never blocks the output thread.
// Return nullptr and set `error` (naming the config key and the errno) when the
// interface or device cannot be opened.
std::unique_ptr<PoseSink> openCanSink(const CanOutputConfig& config, std::string& error);
std::unique_ptr<PoseSink> openSerialSink(const SerialOutputConfig& config, std::string& error);
// The serial sink on a tty already open (a pty in tests and benchmarks); takes `fd`.
std::unique_ptr<PoseSink> adoptSerialSink(int fd, const SerialOutputConfig& config, std::string& error);

}  // namespace st
