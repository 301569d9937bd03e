// `flurry encode 'DIR/frame_%05d.png' -o clip.mp4 [--fps 30 --quality --crf --preset --codec]`:
// a PNG sequence rendered earlier (or elsewhere) through the same encoder and pipeline as
// `flurry render`. A gap in the numbering or a frame of another size is an error, not a skip.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <regex>
#include <set>

#include "base/plural.h"
#include "cli/commands.h"
#include "cli/encode_options.h"
#include "cli/interrupt.h"
#include "cli/validators.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/progress.h"

namespace flurry::cli {
namespace {

namespace fs = std::filesystem;

struct EncodeCommandOptions {
  std::string input;
  pipeline::EncodeOptions video;
  double fps = 30;
  bool quiet = false;
};

// The frame files of a printf pattern with one %d or %0Nd, by number. Empty with a message
// when the pattern is malformed, nothing matches or the numbering has a gap.
// The name of frame k under the conversion %d, %Nd or %0Nd, written out here and never through
// printf: a '%' elsewhere in the user's folder or name is a character like any other.
std::string frameName(const std::smatch& conversion, std::int64_t k) {
  std::string digits = std::to_string(k);
  const std::size_t width = conversion[2].length() ? std::stoul(conversion[2].str()) : 0;
  if (digits.size() < width)
    digits.insert(0, width - digits.size(), conversion[1].length() ? '0' : ' ');
  return conversion.prefix().str() + digits + conversion.suffix().str();
}

std::vector<std::string> findSequence(const std::string& pattern, std::string& error) {
  const std::regex conversion(R"(%(0?)(\d*)d)");
  const fs::path dir = fs::path(pattern).parent_path();
  const std::string name = fs::path(pattern).filename().string();
  std::smatch m;
  if (!std::regex_search(name, m, conversion) ||
      std::regex_search(m.suffix().first, name.cend(), conversion) || m[2].length() > 3) {
    error = pattern + ": the pattern needs one frame number conversion, e.g. frame_%05d.png";
    return {};
  }
  auto escape = [](const std::string& text) {
    return std::regex_replace(text, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
  };
  const std::regex files(escape(m.prefix().str()) + "(\\d+)" + escape(m.suffix().str()));
  std::set<std::int64_t> numbers;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir.empty() ? "." : dir, ec)) {
    std::smatch f;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, f, files)) continue;
    if (f[1].length() > 15) continue;  // no frame number of this sequence
    const std::int64_t k = std::stoll(f[1].str());
    if (file == frameName(m, k)) numbers.insert(k);
  }
  if (ec || numbers.empty()) {
    error = pattern + ": no frames match" + (ec ? " (" + ec.message() + ")" : "");
    return {};
  }
  std::vector<std::string> paths;
  for (std::int64_t k = *numbers.begin(); k <= *numbers.rbegin(); ++k) {
    const std::string path = (dir / frameName(m, k)).string();
    if (!numbers.count(k)) {
      error = path + ": missing, a gap in the sequence of " +
              counted(std::int64_t(numbers.size()), "frame") + " numbered " +
              std::to_string(*numbers.begin()) + ".." + std::to_string(*numbers.rbegin()) +
              "; every frame between the first and the last must be there";
      return {};
    }
    paths.push_back(path);
  }
  return paths;
}

int runEncode(EncodeCommandOptions o) {
  catchInterrupts();  // before the video's temporary is opened: Ctrl-C never leaves it behind
  std::string error;
  std::string pattern = o.input;
  if (pattern.find('%') == std::string::npos && !fs::is_directory(pattern)) {
    std::cerr << "flurry encode: " << pattern
              << ": no such folder; give the folder `flurry render --frames` wrote, or a "
                 "pattern such as out/f/frame_%05d.png\n";
    return kBadInput;
  }
  if (fs::is_directory(pattern)) pattern = (fs::path(pattern) / "frame_%05d.png").string();
  const std::vector<std::string> paths = findSequence(pattern, error);
  if (paths.empty()) {
    std::cerr << "flurry encode: " << error << "\n";
    return kBadInput;
  }
  Result<media::Image> read = media::readImage(paths.front());
  if (!read) {  // bad input to encode (2), whatever compare would call it
    std::cerr << "flurry encode: " << read.error().message << "\n";
    return kBadInput;
  }
  const media::Image first = std::move(*read);
  if (o.video.output.empty()) {
    std::cerr << "flurry encode: -o FILE is required: a " << media::videoExtensions(" or ")
              << " to write\n";
    return kBadInput;
  }
  auto video =
      pipeline::openVideo(o.video, first.width, first.height, o.fps, o.video.draft(), error);
  if (!video) {
    std::cerr << "flurry encode: " << error << "\n";
    return kBadInput;
  }
  media::VideoEncoder* clip = video.get();
  pipeline::FramePipeline pipeline(std::move(video), "", first.width, first.height);
  pipeline::Progress progress("flurry encode", std::int64_t(paths.size()), o.quiet);
  bool stopped = false;
  for (std::size_t k = 0; k < paths.size() && error.empty(); ++k) {
    if ((stopped = interrupted())) break;
    media::Image* image = pipeline.acquire();
    if (!image) break;
    if (Result<media::Image> frame = media::readImage(paths[k]); frame) {
      *image = std::move(*frame);
    } else {
      error = frame.error().message;
      break;
    }
    if (image->width != first.width || image->height != first.height)
      error = paths[k] + ": is " + std::to_string(image->width) + "x" +
              std::to_string(image->height) + ", the first frame " + paths.front() + " is " +
              std::to_string(first.width) + "x" + std::to_string(first.height) +
              "; every frame must have the same size";
    else
      pipeline.submit(image, std::int64_t(k));
    progress.update(pipeline.written());
  }
  progress.end();
  if (!error.empty()) {
    std::cerr << "flurry encode: " << error << "\n";
    return kBadInput;  // the pipeline abandons the video: nothing under the final name
  }
  std::string target;
  const int finished = finishClip(pipeline, "flurry encode", o.video.output, stopped, target);
  if (finished != kOk) return finished;
  if (!o.quiet)
    std::fprintf(stderr, "flurry encode: %s, in %.1f s\n",
                 pipeline::describeVideo(target, *clip).c_str(), progress.seconds());
  return kOk;
}

}  // namespace

void addEncodeCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<EncodeCommandOptions>();
  CLI::App* cmd = app.add_subcommand("encode", "Encode a PNG sequence into a video");
  cmd->add_option("input", o->input, "Frames: a pattern such as 'DIR/frame_%05d.png', or DIR")
      ->required();
  addEncodeOptions(cmd, o->video,
                   "Video file: " + media::videoExtensionList(" or ") + " (required)");
  cmd->add_option("--fps", o->fps, "Frames per second of the video")
      ->check(positiveNumber())
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", o->quiet, "No progress or summary lines");
  cmd->callback([o, exitCode] { *exitCode = runEncode(*o); });
}

}  // namespace flurry::cli
