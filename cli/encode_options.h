// The video options of `flurry render` and `flurry encode` on the command line, and how both end
// a clip (pipeline/encode_options.h: the options and the encoder they open).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "pipeline/encode_options.h"
#include "pipeline/frame_pipeline.h"

namespace flurry::cli {

using pipeline::EncodeOptions;

// -o/--output, --quality, --crf, --preset, --codec on cmd.
void addEncodeOptions(CLI::App* cmd, pipeline::EncodeOptions& o, const std::string& outputHelp);

// "flurry render: interrupted before the first frame; nothing was written" on stderr; returns
// kInterruptedExit.
int reportInterruptedBeforeFrames(const char* command);

// After the frame loop of `command` ("flurry render"): drains the pipeline and finishes its
// video under `output` (empty: the pipeline has none), or under partialPath(output) when
// `interrupted`. Prints why it failed, or what an interruption kept. Returns kOk,
// kInterruptedExit or kBadInput; `path` is where the video went.
int finishClip(pipeline::FramePipeline& pipeline, const char* command, const std::string& output,
               bool interrupted, std::string& path);

}  // namespace flurry::cli
