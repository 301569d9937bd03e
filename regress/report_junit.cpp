// junit.xml: what CI systems show of a suite run. Checked against windyroad's JUnit.xsd (the
// Ant schema most CI readers accept; tests/regress/JUnit.xsd), which shapes it: <testsuites>
// has no attributes; each <testsuite> has its properties, system-out and system-err, and a
// <testcase> has neither. So each case is a testsuite of its own (its frames the testcases):
// its properties and its system-out (the Jenkins [[ATTACHMENT|path]] lines) are then the case's.
// The reason is the failure's body too, not only its message: GitLab and CircleCI show the body.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "regress/judge.h"
#include "regress/report.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

// Appended, not "\"" + escapeMarkup(..): GCC 12 takes that for an overlapping memcpy
// (-Wrestrict).
std::string attr(const std::string& text) {
  std::string out = "\"";
  out += escapeMarkup(text, true);
  return out += "\"";
}

// xs:decimal, which has no exponent: json::number's 1e-05 would not validate.
std::string decimal(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", seconds);
  return buffer;
}

std::string utcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  return buffer;
}

// The failure's or error's text: everything a CI page needs to act on it.
std::string body(const RunInfo& run, const FrameResult& r) {
  std::string out = std::string(verdictName(r.verdict)) + ": " + r.why + "\n";
  if (r.compared) out += metricsText(r) + "\n";
  out += "scene: " + r.scene + "\n";
  if (!r.reproduce.empty()) out += "reproduce: " + r.reproduce + "\n";
  out += "update the golden: " + updateCommand(run, r.caseName) + "\n";
  for (const auto& [what, image] :
       {std::pair<const char*, const std::string*>{"golden", &r.goldenImage},
        {"new", &r.newImage},
        {"diff", &r.diff}})
    if (!image->empty())
      out += std::string(what) + ": " + (fs::path(run.folder) / *image).string() + "\n";
  return out;
}

std::string testcase(const RunInfo& run, const std::string& suite, const FrameResult& r) {
  std::string out = "    <testcase classname=" + attr(suite + "." + r.caseName) +
                    " name=" + attr(r.name) + " time=\"" + decimal(r.seconds) + "\"";
  const char* element = r.verdict == Verdict::CouldNotRun   ? "error"
                        : failsSuite(r.verdict, run.strict) ? "failure"
                                                            : nullptr;
  if (!element) return out + "/>\n";
  return out + ">\n      <" + element + " type=" + attr(verdictName(r.verdict)) +
         " message=" + attr(std::string(verdictName(r.verdict)) + ": " + r.why) + ">" +
         escapeMarkup(body(run, r)) + "</" + element + ">\n    </testcase>\n";
}

// The case's lines for system-out: one a frame; for a frame that did not pass, its commands and
// its images as Jenkins' attachment lines (each alone on its line, the path absolute: the plugin
// and GitLab resolve a relative one against the workspace, not the report's folder).
std::string systemOut(const RunInfo& run, const std::vector<const FrameResult*>& frames) {
  std::string out;
  for (const FrameResult* r : frames) {
    out += r->name + ": " + verdictName(r->verdict) + ": " + r->why + "\n";
    if (r->verdict == Verdict::Pass || r->verdict == Verdict::Updated) continue;
    if (!r->reproduce.empty()) out += "reproduce: " + r->reproduce + "\n";
    for (const std::string* image : {&r->goldenImage, &r->newImage, &r->diff})
      if (!image->empty())
        out += "[[ATTACHMENT|" + (fs::path(run.folder) / *image).string() + "]]\n";
  }
  return out;
}

std::string property(const std::string& name, const std::string& value) {
  return "      <property name=" + attr(name) + " value=" + attr(value) + "/>\n";
}

// The run's and the case's facts, and each warning (a passed testcase says nothing of one).
std::string properties(const RunInfo& run, const std::vector<const FrameResult*>& frames) {
  std::string out =
      "    <properties>\n" + property("suite", run.suite) +
      property("scene", frames.front()->scene) + property("flurry_version", run.flurryVersion) +
      property("gl_renderer", run.glRenderer) + property("gl_version", run.glVersion) +
      property("update", updateCommand(run, frames.front()->caseName));
  int warnings = 0;
  for (const FrameResult* r : frames)
    if (r->verdict == Verdict::Warning) ++warnings, out += property("warning " + r->name, r->why);
  return out + property("warnings", std::to_string(warnings)) + "    </properties>\n";
}

std::string testsuite(const RunInfo& run, const std::string& suite, int id,
                      const std::vector<const FrameResult*>& frames) {
  int failures = 0, errors = 0;
  double seconds = 0;
  std::string cases;
  for (const FrameResult* r : frames) {
    errors += r->verdict == Verdict::CouldNotRun;
    failures += failsSuite(r->verdict, run.strict);
    seconds += r->seconds;
    cases += testcase(run, suite, *r);
  }
  return "  <testsuite name=" + attr(frames.front()->caseName) + " package=" + attr(suite) +
         " id=\"" + std::to_string(id) +
         "\" timestamp=" + attr(run.timestamp.empty() ? utcNow() : run.timestamp) +
         " hostname=" + attr(run.hostname.empty() ? "localhost" : run.hostname) + " tests=\"" +
         std::to_string(frames.size()) + "\" failures=\"" + std::to_string(failures) +
         "\" errors=\"" + std::to_string(errors) + "\" time=\"" + decimal(seconds) + "\">\n" +
         properties(run, frames) + cases + "    <system-out>" +
         escapeMarkup(systemOut(run, frames)) + "</system-out>\n    <system-err></system-err>\n" +
         "  </testsuite>\n";
}

}  // namespace

std::string junitXml(const RunInfo& run, const std::vector<FrameResult>& sorted) {
  // "goldens.snow": the suite file's stem and the case, as CI systems group classes by dots.
  const std::string suite = fs::path(run.suite).stem().string();
  std::vector<std::string> order;  // the cases in the order of their first frame: failures first
  std::map<std::string, std::vector<const FrameResult*>> byCase;
  for (const FrameResult& r : sorted) {
    if (!byCase.count(r.caseName)) order.push_back(r.caseName);
    byCase[r.caseName].push_back(&r);
  }
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  for (std::size_t i = 0; i < order.size(); ++i)
    out += testsuite(run, suite, int(i), byCase[order[i]]);
  return out + "</testsuites>\n";
}

}  // namespace flurry::regress
