#include "cli/validators.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "io/output_file.h"
#include "media/video.h"
#include "pipeline/memory_limit.h"
#include "render/view.h"
#include "sim/simulation.h"

namespace flurry::cli {
namespace {

// The whole text as a finite double, or NaN when it is not one (a NaN given is refused alike).
double finiteValue(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || !std::isfinite(v)) return std::nan("");
  return v;
}

std::string shortNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

CLI::Validator finiteCheck(std::string description, bool (*ok)(double), std::string wanted) {
  return CLI::Validator(
      [ok, wanted](std::string& text) -> std::string {
        const double v = finiteValue(text);
        if (std::isnan(v)) return "'" + text + "' is not a finite number; give " + wanted;
        if (!ok(v)) return text + " is not " + wanted;
        return {};
      },
      std::move(description));
}

}  // namespace

const CLI::Validator& positiveNumber() {
  static const CLI::Validator v = finiteCheck(
      "POSITIVE", [](double x) { return x > 0; }, "a positive number");
  return v;
}

const CLI::Validator& nonNegativeNumber() {
  static const CLI::Validator v = finiteCheck(
      "NONNEGATIVE", [](double x) { return x >= 0; }, "a number >= 0");
  return v;
}

CLI::Validator numberIn(double lo, double hi) {
  const std::string range = shortNumber(lo) + " to " + shortNumber(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const double v = finiteValue(text);
        if (std::isnan(v) || v < lo || v > hi) return "'" + text + "' is not in " + range;
        return {};
      },
      "[" + range + "]");
}

const CLI::Validator& byteSize() {
  static const CLI::Validator v(
      [](std::string& text) -> std::string {
        if (!std::isnan(pipeline::parseByteSize(text))) return {};
        return "'" + text + "' is not a size; give bytes, or a number with K, M, G or T (1024s)";
      },
      "SIZE");
  return v;
}

CLI::Validator fileNameEnding(std::string extension, std::string format) {
  return CLI::Validator(
      [extension, format](std::string& text) -> std::string {
        if (text.ends_with(extension)) return {};
        return text + ": writes " + format + "; give a name ending in " + extension;
      },
      "FILE" + extension);
}

const CLI::Validator& replaceableOutput() {
  static const CLI::Validator v(
      [](std::string& path) -> std::string {
        Status ok = io::checkOutputTarget(path);
        return ok ? std::string() : ok.error().message;
      },
      "");  // no word in the help: the option's own text says what it writes
  return v;
}

const CLI::Validator& framesFolder() {
  static const CLI::Validator v(
      [](std::string& path) -> std::string {
        const std::string container = media::containerFor(path);
        const bool png = std::filesystem::path(path).extension() == ".png";
        if (container.empty() && !png) return {};
        return path + " names a " + (png ? std::string("PNG") : "." + container) +
               " file, but --frames writes a folder of PNGs; give -o " + path + " for " +
               (png ? "one still" : "a video") + ", or a folder name for --frames";
      },
      "DIR");
  return v;
}

}  // namespace flurry::cli
