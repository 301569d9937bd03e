#include "regress/suite.h"

#include <fnmatch.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "io/output_file.h"
#include "scene/toml_reader.h"  // the scene loader's checked table reader: the same errors
#include "sim/method.h"

namespace flurry::regress {
namespace {

namespace fs = std::filesystem;
using scene::fail;
using scene::kInf;
using scene::quoted;
using scene::TableReader;

std::optional<double> optionalNumber(TableReader& r, std::string_view key, double lo, double hi,
                                     const char* unit) {
  if (!r.node(key)) return std::nullopt;
  return r.number(key, std::nullopt, lo, hi, false, unit);
}

std::string text(TableReader& r, std::string_view key, bool required, const std::string& what) {
  const toml::node* n = r.node(key);
  if (!n) {
    if (required) r.missing(key, what);
    return {};
  }
  if (!n->is_string() || n->value<std::string>()->empty())
    fail(*n, r.where(quoted(key) + " must be a non-empty string, " + what));
  return *n->value<std::string>();
}

// Keys given in `r` replace those of `t` (a case's over the suite's defaults).
void readThresholds(TableReader& r, Thresholds& t) {
  media::CompareThresholds& c = t.compare;
  c.warn = optionalNumber(r, "warn", 0, 1, "per-channel error").value_or(c.warn);
  c.warnPercent = optionalNumber(r, "warnpercent", 0, 100, "% of pixels").value_or(c.warnPercent);
  c.fail = optionalNumber(r, "fail", 0, 1, "per-channel error").value_or(c.fail);
  c.failPercent = optionalNumber(r, "failpercent", 0, 100, "% of pixels").value_or(c.failPercent);
  c.hardFail = optionalNumber(r, "hardfail", 0, 1, "per-channel error").value_or(c.hardFail);
  if (auto v = optionalNumber(r, "mean", 0, 1, "mean error")) t.maxMean = v;
  if (auto v = optionalNumber(r, "ssim", -1, 1, "SSIM")) t.minSsim = v;
  const std::string reason = text(r, "reason", false, "why the thresholds are what they are");
  if (!reason.empty()) t.reason = reason;
}

// The sub-table `key` of r, read by `visit` with its own reader (unknown keys rejected).
template <typename F>
void subTable(TableReader& r, std::string_view key, const std::string& label, F&& visit) {
  const toml::node* n = r.node(key);
  if (!n) return;
  if (!n->is_table()) fail(*n, r.where(quoted(key) + " must be a table, e.g. [case.thresholds]"));
  TableReader sub(*n->as_table(), label);
  visit(sub);
  sub.finish();
}

SourceLocation locate(const toml::node& n, const std::string& file) {
  return SourceLocation{file, int(n.source().begin.line), int(n.source().begin.column)};
}

template <typename T>
std::vector<T> numberList(TableReader& r, std::string_view key, const char* what,
                          std::vector<SourceLocation>& at, const std::string& file) {
  std::vector<T> out;
  const toml::node* n = r.node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    fail(*n, r.where(quoted(key) + " must be a non-empty array of " + what + ", e.g. [0.5, 1]"));
  for (const toml::node& e : *a) {
    const bool ok = std::is_integral_v<T> ? e.is_integer() : e.is_number();
    const std::optional<double> v = e.value<double>();
    if (!ok || !v || !(*v >= 0) || !std::isfinite(*v))
      fail(e, r.where(quoted(key) + " must hold " + what + " >= 0"));
    out.push_back(std::is_integral_v<T> ? T(*e.value<std::int64_t>()) : T(*v));
    at.push_back(locate(e, file));
  }
  return out;
}

void readFrames(TableReader& r, Case& c, const std::string& file) {
  c.times = numberList<double>(r, "times", "times in s into the clip", c.timesAt, file);
  c.frames = numberList<std::int64_t>(r, "frames", "frame indices", c.framesAt, file);
  if (c.times.empty() == c.frames.empty())
    fail(r.table().source(), r.where("give one of 'times' (s into the clip, as `flurry render "
                                     "--at`) or 'frames' (indices), e.g. times = [0.5]"));
}

void readOverrides(TableReader& r, Case& c, const std::string& file) {
  if (r.node("seed")) c.seed = std::uint64_t(r.integer("seed", std::nullopt, 0, INT64_MAX));
  std::vector<std::string> methods;
  for (sim::Method m : sim::kAllMethods) methods.emplace_back(sim::methodName(m));
  if (r.node("method")) c.method = r.choice("method", std::nullopt, methods);
  if (const toml::node* n = r.node("dt")) {
    c.dt = r.number("dt", std::nullopt, 0, kInf, true, "s");
    c.dtAt = locate(*n, file);
  }
}

void readSize(TableReader& r, int& width, int& height) {
  width = int(r.integer("width", width, 1, 16384));
  height = int(r.integer("height", height, 1, 16384));
}

// A name becomes file names: letters, digits, '_', '-' and '.', not starting with '.'.
void checkName(TableReader& r, const std::string& name, std::set<std::string>& seen) {
  const bool slug = name.find_first_not_of(
                        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                        "0123456789_-.") == std::string::npos;
  if (!slug || name[0] == '.')
    fail(*r.node("name"), r.where("'name' is a file name: letters, digits, '_', '-', '.' (not "
                                  "first); got '" +
                                  name + "'"));
  if (!seen.insert(name).second)
    fail(*r.node("name"), r.where("a second case named '" + name + "'; names must be unique"));
}

Case readCase(TableReader& r, const Case& defaults, const fs::path& folder,
              std::set<std::string>& seen, const std::string& file) {
  Case c = defaults;
  c.name = text(r, "name", true, "the golden's file name, e.g. name = \"snow\"");
  checkName(r, c.name, seen);
  c.scene = (folder / text(r, "scene", true, "a scene file relative to the suite")).string();
  readFrames(r, c, file);
  readSize(r, c.width, c.height);
  readOverrides(r, c, file);
  subTable(r, "thresholds", "case '" + c.name + "' thresholds",
           [&](TableReader& t) { readThresholds(t, c.thresholds); });
  const toml::source_region& at = r.table().source();
  c.where = SourceLocation{file, int(at.begin.line), int(at.begin.column)};
  return c;
}

std::string lowered(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Whether `name` starts with `stem` + `mark` and, for "-f", goes on in digits alone.
bool extends(const std::string& name, const std::string& stem, const std::string& mark) {
  if (name.size() <= stem.size() + mark.size() || name.compare(0, stem.size(), stem) != 0 ||
      name.compare(stem.size(), mark.size(), mark) != 0)
    return false;
  return mark != "-f" ||
         name.find_first_not_of("0123456789", stem.size() + mark.size()) == std::string::npos;
}

// Each case's goldens are NAME.png, NAME-fK.png for a case of several frames (K its frame
// index), and NAME.RENDERER.png for a renderer's variant: no two cases may write one file, with
// names compared ignoring case (as a case-insensitive file system, macOS's, compares them).
void checkNamesDoNotCollide(const std::vector<Case>& cases) {
  for (const Case& a : cases)
    for (const Case& b : cases) {
      if (&a == &b) continue;
      const std::string x = lowered(a.name), y = lowered(b.name);
      const bool several = a.times.size() + a.frames.size() > 1;
      std::string why;
      if (x == y && &a < &b)
        why = "the same golden file as case '" + a.name + "' on a file system that ignores case";
      else if (several && extends(y, x, "-f"))
        why = "the name of a frame of case '" + a.name + "' (" + a.name + "-fK.png)";
      else if (extends(y, x, "."))
        why = "the name of a renderer's variant of case '" + a.name + "' (" + a.name +
              ".RENDERER.png)";
      if (!why.empty())
        throw scene::SceneError{b.where.line, b.where.column,
                                "case '" + b.name + "': " + why + "; give it another name"};
    }
}

Suite readSuite(const toml::table& root, const std::string& name, const fs::path& folder) {
  TableReader top(root, "");
  Suite suite;
  suite.file = name;
  suite.goldens = (folder / text(top, "goldens", false, "the goldens' folder")).string();
  if (!top.has("goldens")) suite.goldens = (folder / "golden").string();
  Case defaults;
  subTable(top, "defaults", "[defaults]", [&](TableReader& d) {
    readSize(d, defaults.width, defaults.height);
    subTable(d, "thresholds", "[defaults.thresholds]",
             [&](TableReader& t) { readThresholds(t, defaults.thresholds); });
  });
  std::set<std::string> seen;
  scene::eachTable(top, "case", [&](TableReader& r) {
    suite.cases.push_back(readCase(r, defaults, folder, seen, name));
  });
  checkNamesDoNotCollide(suite.cases);
  if (suite.cases.empty())
    fail(root.source(),
         "the suite has no cases; add one: [[case]] name = \"a\" scene = "
         "\"scenes/snow.toml\" times = [1.0]");
  top.finish();
  return suite;
}

}  // namespace

Result<Suite> parseSuite(const std::string& text, const std::string& name,
                         const std::string& folder) {
  // toml++ and the checked reader report by throwing; here, once, that becomes the Result.
  try {
    const toml::table root = toml::parse(text, std::string_view(name));
    return readSuite(root, name, fs::path(folder));
  } catch (const toml::parse_error& e) {
    return badInput(std::string(e.description()),
                    SourceLocation{name, int(e.source().begin.line), int(e.source().begin.column)});
  } catch (const scene::SceneError& e) {
    return badInput(e.message, SourceLocation{name, e.line, e.column});
  }
}

Result<Suite> loadSuite(const std::string& path) {
  // A suite is a hand-written list of cases: a few kB.
  constexpr std::uintmax_t kMaxSuiteBytes = std::uintmax_t(16) << 20;
  Result<std::string> text = io::readTextFile(path, kMaxSuiteBytes, "suite file");
  if (!text)
    return badInput(text.error().message +
                    "; give a TOML file of [[case]] tables, e.g. tests/render/goldens.toml");
  return parseSuite(*text, path, fs::path(path).parent_path().string());
}

bool matchesFilter(const std::string& name, const std::string& pattern) {
  return pattern.empty() || ::fnmatch(pattern.c_str(), name.c_str(), 0) == 0;
}

}  // namespace flurry::regress
