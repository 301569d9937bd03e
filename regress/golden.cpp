#include "regress/golden.h"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "io/output_file.h"
#include "json/json.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

std::string thresholdsJson(const Thresholds& t) {
  const media::CompareThresholds& c = t.compare;
  std::string out =
      "{\"warn\": " + json::exact(c.warn) + ", \"warnpercent\": " + json::exact(c.warnPercent) +
      ", \"fail\": " + json::exact(c.fail) + ", \"failpercent\": " + json::exact(c.failPercent) +
      ", \"hardfail\": " + json::exact(c.hardFail);
  if (t.maxMean) out += ", \"mean\": " + json::exact(*t.maxMean);
  if (t.minSsim) out += ", \"ssim\": " + json::exact(*t.minSsim);
  return out + ", \"reason\": " + json::quote(t.reason) + "}";
}

const json::Value& member(const json::Value& v, const char* key, json::Value::Type type,
                          const std::string& name) {
  const json::Value* m = v.find(key);
  if (!m || m->type != type)
    throw badInput(name + ": the sidecar lacks '" + key + "' or it has the wrong type");
  return *m;
}

// The largest image side and the most frames of a clip, as `flurry render` checks them.
constexpr double kMaxSide = 16384, kMaxFrames = 1e7;

// The number `key`, whole when `whole`, in [lo, hi]: a sidecar is edited text, and a value read
// here becomes an int or is compared with the frame drawn.
double bounded(const json::Value& v, const char* key, double lo, double hi, bool whole,
               const std::string& name) {
  const double x = member(v, key, json::Value::Type::Number, name).number;
  if (!(x >= lo && x <= hi) || (whole && x != std::floor(x))) {
    char range[96];
    std::snprintf(range, sizeof range, "%s %.17g to %.17g", whole ? "a whole number" : "a number",
                  lo, hi);
    throw badInput(name + ": '" + key + "' must be " + range +
                   "; write the golden again with "
                   "--update=all");
  }
  return x;
}

// Each threshold in the range a suite may give it (regress/suite.cpp).
void readThresholds(const json::Value& t, Thresholds& out, const std::string& name) {
  auto get = [&](const char* key, double lo, double hi, double& to) {
    if (t.find(key)) to = bounded(t, key, lo, hi, false, name);
  };
  get("warn", 0, 1, out.compare.warn), get("warnpercent", 0, 100, out.compare.warnPercent);
  get("fail", 0, 1, out.compare.fail), get("failpercent", 0, 100, out.compare.failPercent);
  get("hardfail", 0, 1, out.compare.hardFail);
  if (t.find("mean")) out.maxMean = bounded(t, "mean", 0, 1, false, name);
  if (t.find("ssim")) out.minSsim = bounded(t, "ssim", -1, 1, false, name);
  if (t.find("reason")) out.reason = member(t, "reason", json::Value::Type::String, name).string;
}

}  // namespace

std::string toJson(const Sidecar& s) {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, s.stateHash);
  return "{\n  \"state_hash\": \"" + std::string(hash) +
         "\",\n  \"flurry_version\": " + json::quote(s.flurryVersion) +
         ",\n  \"gl_renderer\": " + json::quote(s.glRenderer) +
         ",\n  \"gl_version\": " + json::quote(s.glVersion) +
         ",\n  \"width\": " + std::to_string(s.width) +
         ",\n  \"height\": " + std::to_string(s.height) +
         ",\n  \"frame\": " + std::to_string(s.frame) + ",\n  \"time\": " + json::exact(s.time) +
         ",\n  \"thresholds\": " + thresholdsJson(s.thresholds) + "\n}\n";
}

// The JSON reader returns errors; a missing member throws one here, caught once below.
Result<Sidecar> parseSidecar(const std::string& text, const std::string& name) {
  Result<json::Value> parsed = json::parse(text, name);
  if (!parsed) return parsed.error();
  using Type = json::Value::Type;
  try {
    Sidecar s;
    const std::string hash = member(*parsed, "state_hash", Type::String, name).string;
    if (hash.size() != 16 || hash.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      throw badInput(name + ": 'state_hash' is not 16 hex digits");
    s.stateHash = std::strtoull(hash.c_str(), nullptr, 16);
    s.flurryVersion = member(*parsed, "flurry_version", Type::String, name).string;
    s.glRenderer = member(*parsed, "gl_renderer", Type::String, name).string;
    s.glVersion = member(*parsed, "gl_version", Type::String, name).string;
    s.width = int(bounded(*parsed, "width", 1, kMaxSide, true, name));
    s.height = int(bounded(*parsed, "height", 1, kMaxSide, true, name));
    s.frame = std::int64_t(bounded(*parsed, "frame", 0, kMaxFrames, true, name));
    s.time = bounded(*parsed, "time", 0, std::numeric_limits<double>::max(), false, name);
    readThresholds(member(*parsed, "thresholds", Type::Object, name), s.thresholds, name);
    return s;
  } catch (const Error& e) {
    return e;
  }
}

std::string rendererSlug(const std::string& renderer) {
  std::string out;
  for (const char c : renderer) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.';
    if (keep)
      out += char(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

GoldenPaths findGolden(const std::string& folder, const std::string& name,
                       const std::string& slug) {
  GoldenPaths p;
  const fs::path variant = fs::path(folder) / (name + "." + slug + ".png");
  std::error_code ec;
  p.variant = !slug.empty() && fs::exists(variant, ec);
  p.png = p.variant ? variant.string() : (fs::path(folder) / (name + ".png")).string();
  p.sidecar = fs::path(p.png).replace_extension(".json").string();
  p.exists = fs::exists(p.png, ec) && fs::exists(p.sidecar, ec);
  return p;
}

Result<Golden> readGolden(const GoldenPaths& paths) {
  Golden g;
  Result<media::Image> image = media::readImage(paths.png);
  if (!image) return Error{ErrorKind::Unreadable, "corrupt golden: " + image.error().message, {}};
  g.image = std::move(*image);
  Result<std::vector<unsigned char>> bytes = io::readFile(paths.sidecar);
  if (!bytes) return Error{ErrorKind::Unreadable, "golden sidecar: " + bytes.error().message, {}};
  Result<Sidecar> sidecar = parseSidecar(std::string(bytes->begin(), bytes->end()), paths.sidecar);
  if (!sidecar) return Error{ErrorKind::Unreadable, sidecar.error().message, {}};
  g.sidecar = *sidecar;
  if (g.sidecar.width != g.image.width || g.sidecar.height != g.image.height)
    return Error{ErrorKind::Unreadable,
                 paths.sidecar + ": its golden is " + std::to_string(g.sidecar.width) + "x" +
                     std::to_string(g.sidecar.height) + ", where " + paths.png + " is " +
                     std::to_string(g.image.width) + "x" + std::to_string(g.image.height) +
                     ": not the pair --update wrote; write it again with --update=all",
                 {}};
  return g;
}

Status writeGolden(const media::Image& image, const Sidecar& sidecar, const GoldenPaths& paths) {
  std::error_code ec;
  fs::create_directories(fs::path(paths.png).parent_path(), ec);
  io::TempPath png(paths.png);
  if (Status written = media::writePng(image, png.path()); !written) return written;
  const std::string text = toJson(sidecar);
  io::TempPath json(paths.sidecar);
  if (Status ok = io::writeFileAtomically(json.path(),
                                          std::vector<unsigned char>(text.begin(), text.end()));
      !ok)
    return ok;
  if (Status ok = png.commit(); !ok) return ok;
  return json.commit();
}

}  // namespace flurry::regress
