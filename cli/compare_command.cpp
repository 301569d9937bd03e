// `flurry compare A.png B.png [--diff D.png] [--warn T] [--warnpercent P] [--fail T]
//  [--failpercent P] [--hardfail T] [--json]`: exit 0 pass, 1 warning, 2 failure, 3 sizes
// differ, 4 a file cannot be read (OpenImageIO idiff's conventions).
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "media/compare.h"
#include "media/image.h"

namespace flurry::cli {
namespace {

struct CompareOptions {
  std::string a, b, diff;
  media::CompareThresholds t;
  bool json = false;
};

constexpr int kSizesDiffer = 3;  // a verdict of compare's, not an error

int runCompare(const CompareOptions& o) {
  Result<media::Image> readA = media::readImage(o.a);
  Result<media::Image> readB = readA ? media::readImage(o.b) : readA;
  if (!readB) return report(readB.error(), "flurry compare");  // Unreadable: 4
  const media::Image& a = *readA;
  const media::Image& b = *readB;
  if (a.width != b.width || a.height != b.height) {
    std::cerr << "flurry compare: sizes differ: " << o.a << " is " << a.width << "x" << a.height
              << ", " << o.b << " is " << b.width << "x" << b.height << "\n";
    return kSizesDiffer;
  }
  const media::CompareResult r = media::compareImages(a, b, o.t);
  // An output that cannot be opened is bad input (2), like a bad option; 4 is for inputs; a
  // write that fails midway (a full disk) is an I/O error (74).
  if (!o.diff.empty())
    if (Status written = media::writePng(media::errorHeatMap(a, b), o.diff); !written) {
      if (written.error().kind == ErrorKind::Io) return report(written.error(), "flurry compare");
      std::cerr << "flurry compare: " << written.error().message
                << "; choose a writable path for --diff\n";
      return kBadInput;
    }
  if (o.json) {
    std::cout << media::toJson(r) << "\n";
  } else {
    static const char* channels = "RGBA";
    std::printf(
        "%s: %s vs %s\n  mean error %.6g, RMS %.6g, PSNR %.2f dB (over %s)\n"
        "  max error %.6g at (%d, %d) channel %c\n"
        "  %lld of %lld pixels above warn %.4g, %lld above fail %.4g\n",
        media::verdictName(r.verdict), o.a.c_str(), o.b.c_str(), r.meanError, r.rmsError, r.psnr,
        r.statChannels == 3 ? "R, G, B: both opaque" : "R, G, B, A", r.maxError, r.maxX, r.maxY,
        channels[r.maxChannel], r.warnPixels, r.pixels, o.t.warn, r.failPixels, o.t.fail);
  }
  return int(r.verdict);
}

}  // namespace

void addCompareCommand(CLI::App& app, int* exitCode) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare two images: exit 0 pass, 1 warning, 2 fail, 3 sizes differ, 4 unreadable");
  cmd->add_option("a", o->a, "First image")->required();
  cmd->add_option("b", o->b, "Second image")->required();
  cmd->add_option("--diff", o->diff, "Write a heat map of the error (PNG, errors x20)")
      ->check(replaceableOutput());
  cmd->add_option("--warn", o->t.warn, "Per-channel error above which a pixel warns (0..1)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--warnpercent", o->t.warnPercent, "Percent of pixels allowed above --warn")
      ->check(numberIn(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--fail", o->t.fail, "Per-channel error above which a pixel fails (0..1)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--failpercent", o->t.failPercent, "Percent of pixels allowed above --fail")
      ->check(numberIn(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--hardfail", o->t.hardFail, "Any pixel above this fails (0..1)")
      ->check(numberIn(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the figures as one JSON object");
  cmd->callback([o, exitCode] { *exitCode = runCompare(*o); });
}

}  // namespace flurry::cli
