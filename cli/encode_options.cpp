#include "cli/encode_options.h"

#include <cinttypes>
#include <cstdio>
#include <filesystem>

#include "base/plural.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "pipeline/progress.h"

namespace flurry::cli {

namespace fs = std::filesystem;

void addEncodeOptions(CLI::App* cmd, pipeline::EncodeOptions& o, const std::string& outputHelp) {
  cmd->add_option("-o,--output", o.output, outputHelp)->check(replaceableOutput());
  cmd->add_option("--quality", o.quality,
                  "draft: half size, x264 veryfast CRF 23 (VP9 realtime CRF 36); final: x264 "
                  "slow CRF 19 tune ssim (VP9 good CRF 30)")
      ->check(CLI::IsMember({"draft", "final"}))
      ->capture_default_str();
  cmd->add_option("--crf", o.crf, "Constant rate factor, replaces the quality's (lower: better)")
      ->check(numberIn(0, 63))
      ->default_str("by --quality");
  cmd->add_option("--preset", o.preset,
                  "x264/x265 preset (ultrafast..veryslow) or VP9 deadline (realtime|good|best)")
      ->default_str("by --quality");
  cmd->add_option("--codec", o.codec, "Encoder: " + media::videoCodecList())
      ->default_str("by extension");
}

int reportInterruptedBeforeFrames(const char* command) {
  std::fprintf(stderr, "%s: interrupted before the first frame; nothing was written\n", command);
  return kInterruptedExit;
}

int finishClip(pipeline::FramePipeline& pipeline, const char* command, const std::string& output,
               bool interrupted, std::string& path) {
  path = interrupted && !output.empty() ? pipeline::partialPath(output) : output;
  // No frame at all: a .partial clip would have no video stream (the pipeline's destructor
  // abandons the temporary).
  if (interrupted && pipeline.drain() && pipeline.written() == 0)
    return reportInterruptedBeforeFrames(command);
  if (Status finished = pipeline.finish(path); !finished) return report(finished.error(), command);
  if (!interrupted) return kOk;
  std::fprintf(stderr, "%s: interrupted after %s", command,
               counted(pipeline.written(), "frame").c_str());
  if (!output.empty())
    std::fprintf(stderr, "; they are in %s (playable), the full clip was not written",
                 path.c_str());
  std::fputc('\n', stderr);
  return kInterruptedExit;
}

}  // namespace flurry::cli
