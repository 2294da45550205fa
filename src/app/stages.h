#pragma once

#include <array>
#include <memory>
#include <string>

#include "app/config.h"
#include "app/pipeline.h"
#include "capture/frame_source.h"

namespace st {

// Where the configuration turns into the pipeline's parts: a FrameSource per camera,
// the PairProcessor (vision -> track -> stereo), and the output sinks.
// Each returns nullptr and sets `error` (naming the config key) when the part cannot be
// made, so the daemon refuses to start rather than running wrong.
std::array<std::unique_ptr<FrameSource>, 2> makeSources(const Config& config, std::string& error);
// Why a source's start() failed, in its own words (replay: the file; V4L2: the driver).
std::string startError(const FrameSource& source);
std::unique_ptr<PairProcessor> makeProcessor(const Config& config, std::string& error);
std::vector<std::unique_ptr<PoseSink>> makeSinks(const Config& config, std::string& error);

PipelineOptions pipelineOptions(const Config& config);

}  // namespace st
