// The suite's exit codes and its three reports read back: results.json parsed, junit.xml
// validated against the JUnit schema CI systems read (tests/regress/JUnit.xsd, with xmllint),
// report.html's rows.
#include "regress/report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>

#include "json/json.h"
#include "regress/judge.h"
#include "support/temp_dir.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;

// One frame a verdict, case cK (frame K, K s, state K + 1) but for a case that could not run,
// of which nothing is known.
std::vector<FrameResult> frames(std::initializer_list<Verdict> verdicts) {
  std::vector<FrameResult> out;
  int k = 0;
  for (Verdict v : verdicts) {
    FrameResult r;
    // Appended, not "c" + to_string(k): GCC 12 takes that for an overlapping memcpy (-Wrestrict).
    r.caseName = "c";
    r.caseName += std::to_string(k++);
    r.name = r.caseName;
    r.scene = "scenes/" + r.name + ".toml";
    r.verdict = v;
    r.why = "because <" + std::to_string(k) + ">";
    if (v != Verdict::CouldNotRun) {
      r.frame = k - 1, r.time = k - 1, r.stateHash = std::uint64_t(k);
      r.reproduce = "flurry render " + r.scene + " --at " + std::to_string(k - 1);
      r.newImage = r.name + ".new.png";
    }
    out.push_back(r);
  }
  return out;
}

RunInfo runInfo(int exitCode, bool strict = false) {
  RunInfo run;
  run.suite = "suite.toml", run.flurryVersion = "0.1.0", run.glRenderer = "llvmpipe";
  run.glVersion = "4.5", run.seconds = 1.5, run.exitCode = exitCode;
  run.folder = "/tmp/report";
  run.strict = strict;
  return run;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One code each: regressions (5) apart from a bad suite or option (2, every command's bad input),
// warnings 0 unless --strict; a case that could not run is the worst.
TEST(SuiteExitCode, HasOneCodeForEachOutcome) {
  EXPECT_EQ(suiteExitCode(frames({Verdict::Pass, Verdict::Updated}), false), 0);
  EXPECT_EQ(suiteExitCode(frames({Verdict::Pass, Verdict::Warning}), false), 0);
  EXPECT_EQ(suiteExitCode(frames({Verdict::Pass, Verdict::Warning}), true), 1);
  EXPECT_EQ(suiteExitCode(frames({Verdict::Warning, Verdict::DrawingChanged}), false), 5);
  EXPECT_EQ(suiteExitCode(frames({Verdict::Warning, Verdict::DrawingChanged}), true), 5);
  EXPECT_EQ(suiteExitCode(frames({Verdict::MissingGolden}), false), 5);
  EXPECT_EQ(suiteExitCode(frames({Verdict::PhysicsChanged, Verdict::CouldNotRun}), false), 4);
}

TEST(Report, ResultsJsonParsesBackFailuresFirst) {
  auto sorted = failuresFirst(
      frames({Verdict::Pass, Verdict::DrawingChanged, Verdict::Warning, Verdict::PhysicsChanged}));
  auto doc = json::parse(resultsJson(runInfo(5), sorted), "results.json");
  ASSERT_TRUE(doc) << doc.error().text();
  EXPECT_EQ(doc->find("exit_code")->number, 5);
  EXPECT_EQ(doc->find("failures")->number, 2);
  EXPECT_EQ(doc->find("warnings")->number, 1);
  const auto& list = doc->find("frames")->array;
  ASSERT_EQ(list.size(), 4u);
  EXPECT_EQ(list[0].find("verdict")->string, "physics changed");
  EXPECT_EQ(list[1].find("verdict")->string, "drawing changed");
  EXPECT_EQ(list[2].find("verdict")->string, "warning");
  EXPECT_EQ(list[3].find("verdict")->string, "pass");
  EXPECT_EQ(list[0].find("why")->string, "because <4>");
}

// A case that could not run has no frame, time, state or images: null, not 0 and a zero hash.
TEST(Report, ResultsJsonIsNullWhereNothingIsKnown) {
  auto doc = json::parse(resultsJson(runInfo(4), frames({Verdict::CouldNotRun, Verdict::Pass})),
                         "results.json");
  ASSERT_TRUE(doc) << doc.error().text();
  const json::Value& failed = doc->find("frames")->array[0];
  for (const char* key :
       {"frame", "time", "state_hash", "golden_hash", "golden", "reproduce", "metrics"})
    EXPECT_EQ(failed.find(key)->type, json::Value::Type::Null) << key;
  for (const char* key : {"golden", "new", "diff"})
    EXPECT_EQ(failed.find("images")->find(key)->type, json::Value::Type::Null) << key;
  EXPECT_EQ(failed.find("scene")->string, "scenes/c0.toml");
  const json::Value& drawn = doc->find("frames")->array[1];
  EXPECT_EQ(drawn.find("frame")->number, 1);
  EXPECT_EQ(drawn.find("state_hash")->string, "0000000000000002");
  EXPECT_EQ(drawn.find("golden_hash")->type, json::Value::Type::Null);  // no golden was read
  EXPECT_EQ(drawn.find("reproduce")->string, "flurry render scenes/c1.toml --at 1");
  EXPECT_EQ(drawn.find("update")->string, "flurry regress suite.toml --filter c1 --update=all");
}

// The time is given once per case: two frames of one case share its 1.5 s, and summing the
// cases' times gives the run's simulating and drawing, not a multiple of it.
TEST(Report, ResultsJsonGivesTheTimeOncePerCase) {
  std::vector<FrameResult> results = frames({Verdict::Pass, Verdict::Pass, Verdict::CouldNotRun});
  results[1].caseName = "c0";
  results[0].seconds = results[1].seconds = 0.75;
  auto doc = json::parse(resultsJson(runInfo(4), results), "results.json");
  ASSERT_TRUE(doc) << doc.error().text();
  const auto& cases = doc->find("cases")->array;
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].find("name")->string, "c0");
  EXPECT_EQ(cases[0].find("seconds")->number, 1.5);  // 0.75 + 0.75, exact in binary
  EXPECT_EQ(cases[1].find("seconds")->type, json::Value::Type::Null);  // never drawn
  EXPECT_EQ(cases[1].find("update")->string, "flurry regress suite.toml --filter c2 --update=all");
  EXPECT_EQ(doc->find("frames")->array[0].find("seconds"), nullptr);
}

// A scene path a shell would split or expand is quoted; the case's overrides are repeated.
TEST(Report, TheCommandsArePasteableInAShell) {
  Case c;
  c.name = "snow";
  c.scene = "/tmp/my scenes/it's.toml";
  c.width = 96, c.height = 64, c.seed = 7, c.dt = 0.01, c.method = "rk4";
  EXPECT_EQ(reproduceCommand(c, 0.1, "snow.png"),
            "flurry render '/tmp/my scenes/it'\\''s.toml' --at 0.1 -o snow.png --width 96 "
            "--height 64 --seed 7 --method rk4 --dt 0.01");
  RunInfo run = runInfo(0);
  run.goldens = "golden dir";
  EXPECT_EQ(updateCommand(run, "snow"),
            "flurry regress suite.toml --goldens 'golden dir' --filter snow --update=all");
}

// GitLab and CircleCI show a failure's body, not its message: the reason, the metrics and the
// commands are there; the verdict is its type.
TEST(Report, JunitFailureHasTheVerdictAsTypeAndTheReasonAsBody) {
  std::vector<FrameResult> results = frames({Verdict::Pass, Verdict::DrawingChanged});
  results[1].compared = true;
  results[1].metrics.maxError = 0.5;
  results[1].goldenHash = 2;
  const std::string xml = junitXml(runInfo(5), failuresFirst(results));
  EXPECT_TRUE(has(xml,
                  "<failure type=\"drawing changed\" message=\"drawing changed: because "
                  "&lt;2&gt;\">drawing changed: because &lt;2&gt;\nmean 0, max 0.5,"))
      << xml;
  EXPECT_TRUE(has(xml,
                  "state 0000000000000002, golden 0000000000000002\nscene: scenes/c1.toml\n"
                  "reproduce: flurry render scenes/c1.toml --at 1\nupdate the golden: "
                  "flurry regress suite.toml --filter c1 --update=all\n"
                  "new: /tmp/report/c1.new.png\n</failure>"))
      << xml;
  EXPECT_TRUE(has(xml, "<testcase classname=\"suite.c0\" name=\"c0\" time=\"0.000000\"/>")) << xml;
}

// A warning passes (without --strict), and says so: a property and a line in system-out; under
// --strict it is a failure of type "warning".
TEST(Report, JunitShowsWarningsAndFailsThemUnderStrict) {
  const auto results = frames({Verdict::Warning});
  const std::string lenient = junitXml(runInfo(0), results);
  EXPECT_FALSE(has(lenient, "<failure")) << lenient;
  EXPECT_TRUE(has(lenient, "<property name=\"warning c0\" value=\"because &lt;1&gt;\"/>"))
      << lenient;
  EXPECT_TRUE(has(lenient, "<property name=\"warnings\" value=\"1\"/>")) << lenient;
  EXPECT_TRUE(has(lenient, "<system-out>c0: warning: because &lt;1&gt;\n")) << lenient;
  EXPECT_TRUE(has(lenient, "failures=\"0\"")) << lenient;
  const std::string strict = junitXml(runInfo(1, true), results);
  EXPECT_TRUE(has(strict, "<failure type=\"warning\"")) << strict;
  EXPECT_TRUE(has(strict, "failures=\"1\"")) << strict;
}

// Jenkins' attachment lines, each alone on its line with the absolute path, for a frame that
// did not pass; none for a pass.
TEST(Report, JunitAttachesTheImagesOfAFrameThatDidNotPass) {
  std::vector<FrameResult> results = frames({Verdict::PhysicsChanged, Verdict::Pass});
  results[0].goldenImage = "c0.golden.png", results[0].diff = "c0.diff.png";
  const std::string xml = junitXml(runInfo(5), results);
  EXPECT_TRUE(has(xml,
                  "\n[[ATTACHMENT|/tmp/report/c0.golden.png]]\n"
                  "[[ATTACHMENT|/tmp/report/c0.new.png]]\n"
                  "[[ATTACHMENT|/tmp/report/c0.diff.png]]\n</system-out>"))
      << xml;
  EXPECT_FALSE(has(xml, "c1.new.png")) << xml;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// xmllint (Debian's libxml2-utils, in ./flurry's package list) validates `xml` against the
// schema; its output when it does not.
std::string schemaErrors(const std::string& xml, const fs::path& dir) {
  const fs::path file = dir / "junit.xml", log = dir / "xmllint.txt";
  std::ofstream(file, std::ios::binary) << xml;
  const int status =
      std::system(("xmllint --noout --schema '" FLURRY_SOURCE_DIR "/tests/regress/JUnit.xsd' '" +
                   file.string() + "' >'" + log.string() + "' 2>&1")
                      .c_str());
  return status == 0 ? "" : read(log);
}

class JunitSchema : public test::TempDirTest {};

// Every verdict, strict or not, with text XML cannot hold as it is: a control character, a byte
// that is no UTF-8, an encoded surrogate, markup, a tab and line breaks in attributes.
TEST_F(JunitSchema, EveryVerdictAndAnyTextIsValidJUnit) {
  ASSERT_EQ(std::system("xmllint --version >/dev/null 2>&1"), 0)
      << "xmllint is missing: apt-get install libxml2-utils (./flurry test installs it)";
  std::vector<FrameResult> results =
      frames({Verdict::CouldNotRun, Verdict::PhysicsChanged, Verdict::DrawingChanged,
              Verdict::MissingGolden, Verdict::Warning, Verdict::Updated, Verdict::Pass});
  results[1].scene = std::string("scenes/\x01\x1b[0m\xff\xed\xa0\x80\xc3\xa9.toml");
  results[1].why = "a \"quoted\" <why> & 'more'\tand\r\nlines";
  results[2].caseName = results[1].caseName;  // a case of two frames
  results[2].seconds = 1e-7;                  // 1e-07 in json::number's form: no xs:decimal
  for (bool strict : {false, true}) {
    const std::string xml = junitXml(runInfo(5, strict), failuresFirst(results));
    EXPECT_EQ(schemaErrors(xml, dir_), "") << xml;
    EXPECT_TRUE(has(xml, "scenes/\\x01\\x1B[0m\\xFF\\xED\\xA0\\x80\xc3\xa9.toml")) << xml;
  }
  EXPECT_NE(schemaErrors("<testsuites><testsuite name=\"a\"/></testsuites>", dir_), "");
}

TEST(Report, HtmlRowsComeFailuresFirst) {
  const std::string page =
      reportHtml(runInfo(5), failuresFirst(frames({Verdict::Pass, Verdict::MissingGolden})));
  const auto missing = page.find("data-verdict=\"missing golden\"");
  const auto pass = page.find("data-verdict=\"pass\"");
  ASSERT_NE(missing, std::string::npos);
  ASSERT_NE(pass, std::string::npos);
  EXPECT_LT(missing, pass);
  EXPECT_NE(page.find("because &lt;2&gt;"), std::string::npos);  // escaped
}

// A case that could not run has no frame, time or state to show: no "frame 0, 0 s, state 0...".
TEST(Report, HtmlRowOfACaseThatCouldNotRunShowsNoZeros) {
  const std::string page = reportHtml(runInfo(4), frames({Verdict::CouldNotRun}));
  EXPECT_FALSE(has(page, "frame 0")) << page;
  EXPECT_FALSE(has(page, "0000000000000000")) << page;
  EXPECT_TRUE(has(page, "because &lt;1&gt;\nupdate the golden:")) << page;  // no empty line
}

// A frame narrower than 320 px is shown at a whole multiple of its size, nearest neighbour: a
// 160 px golden at 320, a 96 px one at 288 (3x); a wide one at its own size (the cell shrinks it).
TEST(Report, HtmlScalesSmallFramesUpByAWholeFactor) {
  std::vector<FrameResult> results = frames({Verdict::Pass, Verdict::Pass, Verdict::Pass});
  const int widths[] = {160, 96, 1920};
  for (int k = 0; k < 3; ++k) {
    results[k].width = results[k].goldenWidth = widths[k];
    results[k].height = results[k].goldenHeight = 120;
  }
  const std::string page = reportHtml(runInfo(0), results);
  EXPECT_TRUE(has(page, "img{image-rendering:pixelated;")) << page;
  EXPECT_TRUE(has(page, "<img src=\"c0.new.png\" width=\"320\">")) << page;
  EXPECT_TRUE(has(page, "<img src=\"c1.new.png\" width=\"288\">")) << page;
  EXPECT_TRUE(has(page, "<img src=\"c2.new.png\" width=\"1920\">")) << page;
  EXPECT_FALSE(has(page, "class=\"zoom\"")) << "identical frames have no largest error to show";
}

// Each frame's row says how to draw it again and how to update its golden.
TEST(Report, HtmlRowsGiveTheReproduceAndUpdateCommands) {
  const std::string page = reportHtml(runInfo(5), frames({Verdict::DrawingChanged}));
  EXPECT_TRUE(has(page, "reproduce: <code>flurry render scenes/c0.toml --at 0</code>")) << page;
  EXPECT_TRUE(has(page,
                  "update the golden: <code>flurry regress suite.toml --filter c0 "
                  "--update=all</code>"))
      << page;
}

// Text in the JUnit XML and the HTML report: markup and quotes escaped; control characters and
// bytes that are no UTF-8 (which XML 1.0 allows in no form) shown as \xNN; well-formed UTF-8
// kept; in an attribute, tab and line breaks as references.
TEST(Report, MarkupEscapesQuotesAndControlCharacters) {
  EXPECT_EQ(escapeMarkup("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(escapeMarkup(std::string("x\x01y\x1b[0m\tz\n")), "x\\x01y\\x1B[0m\tz\n");
  EXPECT_EQ(escapeMarkup("\xc3\xa9\xe2\x82\xac\xf0\x9f\x8e\x86"),
            "\xc3\xa9\xe2\x82\xac\xf0\x9f\x8e\x86");
  EXPECT_EQ(escapeMarkup("\xc0\xaf|\xef\xbf\xbe|\xf4\x90\x80\x80|\xe2\x82"),
            "\\xC0\\xAF|\\xEF\\xBF\\xBE|\\xF4\\x90\\x80\\x80|\\xE2\\x82");  // overlong, U+FFFE,
                                                                            // >U+10FFFF, cut
  EXPECT_EQ(escapeMarkup("a\tb\nc\rd", true), "a&#9;b&#10;c&#13;d");
}

}  // namespace
}  // namespace flurry::regress
