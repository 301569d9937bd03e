#include "regress/report.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "io/output_file.h"
#include "json/json.h"
#include "regress/judge.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

std::string hex(std::uint64_t v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, v);
  return buffer;
}

std::string metricsJson(const FrameResult& r) {
  if (!r.compared) return "null";
  const media::CompareResult& m = r.metrics;
  return "{\"mean_error\": " + json::number(m.meanError) +
         ", \"rms_error\": " + json::number(m.rmsError) + ", \"psnr_db\": " + json::number(m.psnr) +
         ", \"max_error\": " + json::number(m.maxError) +
         ", \"warn_pixels\": " + std::to_string(m.warnPixels) +
         ", \"fail_pixels\": " + std::to_string(m.failPixels) +
         ", \"pixels\": " + std::to_string(m.pixels) + ", \"ssim\": " + json::number(r.ssim) + "}";
}

// Appended, not "\"" + hex(v): GCC 12 takes that for an overlapping memcpy (-Wrestrict).
std::string hexOrNull(const std::optional<std::uint64_t>& v) {
  if (!v) return "null";
  std::string out = "\"";
  out += hex(*v);
  return out += "\"";
}
std::string quoteOrNull(const std::string& text) {
  return text.empty() ? "null" : json::quote(text);
}

std::string thresholdsJson(const Thresholds& t) {
  const media::CompareThresholds& c = t.compare;
  return "{\"warn\": " + json::number(c.warn) +
         ", \"warnpercent\": " + json::number(c.warnPercent) +
         ", \"fail\": " + json::number(c.fail) +
         ", \"failpercent\": " + json::number(c.failPercent) +
         ", \"hardfail\": " + json::number(c.hardFail) +
         ", \"mean\": " + (t.maxMean ? json::number(*t.maxMean) : "null") +
         ", \"ssim\": " + (t.minSsim ? json::number(*t.minSsim) : "null") +
         ", \"reason\": " + json::quote(t.reason) + "}";
}

std::string frameJson(const RunInfo& run, const FrameResult& r) {
  return "    {\"name\": " + json::quote(r.name) + ", \"case\": " + json::quote(r.caseName) +
         ", \"scene\": " + json::quote(r.scene) +
         ", \"frame\": " + (r.frame ? std::to_string(*r.frame) : "null") +
         ", \"time\": " + (r.time ? json::number(*r.time) : "null") +
         ", \"verdict\": " + json::quote(verdictName(r.verdict)) +
         ", \"why\": " + json::quote(r.why) + ",\n     \"state_hash\": " + hexOrNull(r.stateHash) +
         ", \"golden_hash\": " + hexOrNull(r.goldenHash) +
         ", \"golden\": " + quoteOrNull(r.golden) +
         ",\n     \"reproduce\": " + quoteOrNull(r.reproduce) +
         ",\n     \"update\": " + json::quote(updateCommand(run, r.caseName)) +
         ",\n     \"metrics\": " + metricsJson(r) +
         ",\n     \"thresholds\": " + thresholdsJson(r.thresholds) +
         ",\n     \"images\": {\"golden\": " + quoteOrNull(r.goldenImage) +
         ", \"new\": " + quoteOrNull(r.newImage) + ", \"diff\": " + quoteOrNull(r.diff) + "}}";
}

// The cases in the order of their first frame in `sorted`, each with its frames' share of the
// time summed: the time is the case's, given once (a frame's own would count the case's
// simulation once per frame). Null for a case none of whose frames was drawn.
std::string casesJson(const RunInfo& run, const std::vector<FrameResult>& sorted) {
  std::vector<std::string> names;
  std::map<std::string, std::pair<double, bool>> time;  // seconds, any frame drawn
  std::map<std::string, std::string> scene;
  for (const FrameResult& r : sorted) {
    if (!time.count(r.caseName)) names.push_back(r.caseName);
    auto& [seconds, drawn] = time[r.caseName];
    seconds += r.seconds;
    drawn = drawn || r.frame.has_value();
    scene[r.caseName] = r.scene;
  }
  std::string out;
  for (const std::string& name : names)
    out += std::string(out.empty() ? "" : ",\n") + "    {\"name\": " + json::quote(name) +
           ", \"scene\": " + json::quote(scene[name]) +
           ", \"seconds\": " + (time[name].second ? json::number(time[name].first) : "null") +
           ", \"update\": " + json::quote(updateCommand(run, name)) + "}";
  return out;
}

int count(const std::vector<FrameResult>& results, bool (*pick)(Verdict)) {
  return int(std::count_if(results.begin(), results.end(),
                           [&](const FrameResult& r) { return pick(r.verdict); }));
}
bool couldNotRun(Verdict v) {
  return v == Verdict::CouldNotRun;
}
bool isWarning(Verdict v) {
  return v == Verdict::Warning;
}

// Frames that fail the suite: failures, and warnings under --strict.
int failures(const RunInfo& run, const std::vector<FrameResult>& results) {
  return int(std::count_if(results.begin(), results.end(), [&](const FrameResult& r) {
    return failsSuite(r.verdict, run.strict);
  }));
}

// The length of the UTF-8 sequence at text[i] when it is well formed and a character XML 1.0
// allows (no surrogate, no overlong form, at most U+10FFFF, not U+FFFE or U+FFFF), else 0.
std::size_t xmlCharacterLength(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t n = lead < 0xC2 ? 0 : lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : lead < 0xF5 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  std::uint32_t code = lead & (0x7F >> n);
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = code << 6 | (byte(i + k) & 0x3F);
  }
  const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
  const bool allowed = code >= least[n] && code <= 0x10FFFF &&
                       !(code >= 0xD800 && code <= 0xDFFF) && code != 0xFFFE && code != 0xFFFF;
  return allowed ? n : 0;
}

// A byte XML cannot carry, visible: "\x1B" (U+FFFD would hide which byte a path held).
std::string visibleByte(unsigned char byte) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "\\x%02X", byte);
  return buffer;
}

// The ASCII character c as markup: an entity for markup and quotes; in an attribute, tab and
// line breaks as references (XML's attribute-value normalisation would read them as spaces);
// a carriage return always (a raw one is read as a line break); any other control character,
// which XML 1.0 allows in no form (&#1; is malformed), as \xNN.
std::string asciiMarkup(char c, bool attribute) {
  switch (c) {
    case '<':
      return "&lt;";
    case '>':
      return "&gt;";
    case '&':
      return "&amp;";
    case '"':
      return "&quot;";
    case '\'':
      return "&#39;";
    case '\t':
      return attribute ? "&#9;" : "\t";
    case '\n':
      return attribute ? "&#10;" : "\n";
    case '\r':
      return "&#13;";
    default:
      return static_cast<unsigned char>(c) < 0x20 ? visibleByte(c) : std::string(1, c);
  }
}

}  // namespace

std::string escapeMarkup(const std::string& text, bool attribute) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x80) {
      out += asciiMarkup(text[i++], attribute);
      continue;
    }
    const std::size_t n = xmlCharacterLength(text, i);  // a UTF-8 sequence, kept if well formed
    out += n ? text.substr(i, n) : visibleByte(byte);
    i += n ? n : 1;
  }
  return out;
}

std::string metricsText(const FrameResult& r) {
  const media::CompareResult& m = r.metrics;
  const Thresholds& t = r.thresholds;
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "mean %.3g, max %.3g, PSNR %.1f dB, SSIM %.5f; %lld px above warn %.3g, %lld above "
                "fail %.3g (of %lld)\nstate %s, golden %s",
                m.meanError, m.maxError, m.psnr, r.ssim, m.warnPixels, t.compare.warn, m.failPixels,
                t.compare.fail, m.pixels, r.stateHash ? hex(*r.stateHash).c_str() : "none",
                r.goldenHash ? hex(*r.goldenHash).c_str() : "none");
  return buffer + (t.reason.empty() ? std::string() : "\nthresholds: " + t.reason);
}

std::vector<FrameResult> failuresFirst(std::vector<FrameResult> results) {
  std::stable_sort(results.begin(), results.end(), [](const FrameResult& a, const FrameResult& b) {
    return a.verdict < b.verdict;  // the enum is in the report's order
  });
  return results;
}

std::string resultsJson(const RunInfo& run, const std::vector<FrameResult>& sorted) {
  std::string out = "{\n  \"suite\": " + json::quote(run.suite) +
                    ",\n  \"flurry_version\": " + json::quote(run.flurryVersion) +
                    ",\n  \"gl_renderer\": " + json::quote(run.glRenderer) +
                    ",\n  \"gl_version\": " + json::quote(run.glVersion) +
                    ",\n  \"seconds\": " + json::number(run.seconds) +
                    ",\n  \"exit_code\": " + std::to_string(run.exitCode) +
                    ",\n  \"failures\": " + std::to_string(failures(run, sorted)) +
                    ",\n  \"errors\": " + std::to_string(count(sorted, couldNotRun)) +
                    ",\n  \"warnings\": " + std::to_string(count(sorted, isWarning)) +
                    ",\n  \"strict\": " + (run.strict ? "true" : "false") + ",\n  \"cases\": [\n" +
                    casesJson(run, sorted) + "\n  ],\n  \"frames\": [\n";
  for (std::size_t i = 0; i < sorted.size(); ++i)
    out += frameJson(run, sorted[i]) + (i + 1 < sorted.size() ? ",\n" : "\n");
  return out + "  ]\n}\n";
}

Status writeReports(const std::string& folder, const RunInfo& run,
                    const std::vector<FrameResult>& results) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  const std::vector<FrameResult> sorted = failuresFirst(results);
  const std::pair<const char*, std::string> files[] = {
      {"results.json", resultsJson(run, sorted)},
      {"junit.xml", junitXml(run, sorted)},
      {"report.html", reportHtml(run, sorted)},
  };
  for (const auto& [name, text] : files)
    if (Status ok = io::writeFileAtomically((fs::path(folder) / name).string(),
                                            std::vector<unsigned char>(text.begin(), text.end()));
        !ok)
      return ok;
  return {};
}

}  // namespace flurry::regress
