#pragma once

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
std::unique_ptr<FrameSource> makeSource(const Config& config, int side, std::string& error);
std::unique_ptr<PairProcessor> makeProcessor(const Config& config, std::string& error);
std::vector<std::unique_ptr<PoseSink>> makeSinks(const Config& config, std::string& error);

PipelineOptions pipelineOptions(const Config& config);

}  // namespace st
