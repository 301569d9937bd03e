#include "regress/report.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/output_file.h"
#include "json/json.h"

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

std::string frameJson(const FrameResult& r) {
  const media::CompareThresholds& c = r.thresholds.compare;
  return "    {\"name\": " + json::quote(r.name) + ", \"case\": " + json::quote(r.caseName) +
         ", \"frame\": " + std::to_string(r.frame) + ", \"time\": " + json::number(r.time) +
         ", \"verdict\": " + json::quote(verdictName(r.verdict)) +
         ", \"why\": " + json::quote(r.why) + ",\n     \"state_hash\": \"" + hex(r.stateHash) +
         "\", \"golden_hash\": \"" + hex(r.goldenHash) +
         "\", \"golden\": " + json::quote(r.golden) + ", \"seconds\": " + json::number(r.seconds) +
         ",\n     \"metrics\": " + metricsJson(r) +
         ",\n     \"thresholds\": {\"warn\": " + json::number(c.warn) +
         ", \"warnpercent\": " + json::number(c.warnPercent) +
         ", \"fail\": " + json::number(c.fail) +
         ", \"failpercent\": " + json::number(c.failPercent) +
         ", \"hardfail\": " + json::number(c.hardFail) +
         ", \"mean\": " + (r.thresholds.maxMean ? json::number(*r.thresholds.maxMean) : "null") +
         ", \"ssim\": " + (r.thresholds.minSsim ? json::number(*r.thresholds.minSsim) : "null") +
         ", \"reason\": " + json::quote(r.thresholds.reason) +
         "},\n     \"images\": {\"golden\": " + json::quote(r.goldenImage) +
         ", \"new\": " + json::quote(r.newImage) + ", \"diff\": " + json::quote(r.diff) + "}}";
}

int count(const std::vector<FrameResult>& results, bool (*pick)(Verdict)) {
  return int(std::count_if(results.begin(), results.end(),
                           [&](const FrameResult& r) { return pick(r.verdict); }));
}
bool couldNotRun(Verdict v) {
  return v == Verdict::CouldNotRun;
}

}  // namespace

std::string escapeMarkup(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // XML 1.0 allows no control character but tab, newline and carriage return, not even as
        // a reference (&#1; is malformed): each other one becomes U+FFFD, the replacement mark.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += "&#xFFFD;";
        else
          out += c;
    }
  }
  return out;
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
                    ",\n  \"failures\": " + std::to_string(count(sorted, isFailure)) +
                    ",\n  \"errors\": " + std::to_string(count(sorted, couldNotRun)) +
                    ",\n  \"frames\": [\n";
  for (std::size_t i = 0; i < sorted.size(); ++i)
    out += frameJson(sorted[i]) + (i + 1 < sorted.size() ? ",\n" : "\n");
  return out + "  ]\n}\n";
}

std::string junitXml(const RunInfo& run, const std::vector<FrameResult>& sorted) {
  // "goldens.snow": the suite file's stem and the case, as CI systems group classes by dots.
  const std::string suite = escapeMarkup(fs::path(run.suite).stem().string());
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"" + suite +
      "\" tests=\"" + std::to_string(sorted.size()) + "\" failures=\"" +
      std::to_string(count(sorted, isFailure)) + "\" errors=\"" +
      std::to_string(count(sorted, couldNotRun)) + "\" time=\"" + json::number(run.seconds) +
      "\">\n";
  for (const FrameResult& r : sorted) {
    out += "    <testcase classname=\"" + suite + "." + escapeMarkup(r.caseName) + "\" name=\"" +
           escapeMarkup(r.name) + "\" time=\"" + json::number(r.seconds) + "\"";
    const std::string message = escapeMarkup(std::string(verdictName(r.verdict)) + ": " + r.why);
    if (r.verdict == Verdict::CouldNotRun)
      out += ">\n      <error message=\"" + message + "\"/>\n    </testcase>\n";
    else if (isFailure(r.verdict))
      out += ">\n      <failure message=\"" + message + "\"/>\n    </testcase>\n";
    else
      out += "/>\n";
  }
  return out + "  </testsuite>\n</testsuites>\n";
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
