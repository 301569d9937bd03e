// The checked reader of TOML tables that every flurry file format in TOML shares (scenes,
// regression suites, farm sweeps): it remembers which keys were asked for and rejects all others
// ("did you mean"), and every error carries the line and column of the offending key or value.
// Errors are thrown as SceneError inside a read and caught by the format's loader, which turns
// them into a base::Error located at the file.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/suggest.h"
#include "sim/model.h"

namespace flurry::scene {

using sim::Vec3;

struct SceneError {
  int line, column;
  std::string message;
};

[[noreturn]] inline void fail(const toml::node& at, std::string message) {
  throw SceneError{int(at.source().begin.line), int(at.source().begin.column), std::move(message)};
}
[[noreturn]] inline void fail(const toml::source_region& at, std::string message) {
  throw SceneError{int(at.begin.line), int(at.begin.column), std::move(message)};
}

// "'key'": built by appending, which also sidesteps GCC 12's false -Wrestrict on "'" + string.
inline std::string quoted(std::string_view key) {
  std::string s(1, '\'');
  s.append(key);
  s += '\'';
  return s;
}

inline std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Where each key of the top level and of [render] was given, by dotted name ("dt",
// "render.width"): errors found after loading name the key's line.
using KeyLog = std::map<std::string, SourceLocation, std::less<>>;

// Reads one table, remembering which keys were asked for; finish() rejects all others. With a
// log, every key found is entered in it under `prefix` + its name.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string where, KeyLog* log = nullptr,
              std::string prefix = "")
      : t_(table), where_(std::move(where)), log_(log), prefix_(std::move(prefix)) {}

  const toml::node* node(std::string_view key) {
    asked_.emplace_back(key);
    const toml::node* n = t_.get(key);
    if (n && log_) {
      const toml::source_region& at = n->source();
      (*log_)[prefix_ + std::string(key)] = {at.path ? *at.path : std::string(), int(at.begin.line),
                                             int(at.begin.column)};
    }
    return n;
  }
  // For a sub-table's reader: the same log, under this table's prefix.
  KeyLog* log() const { return log_; }
  const std::string& prefix() const { return prefix_; }
  bool has(std::string_view key) const { return t_.contains(key); }

  double number(std::string_view key, std::optional<double> fallback, double lo, double hi,
                bool openLo, const char* unit) {
    const toml::node* n = node(key);
    if (!n) return required(key, fallback, "a number");
    std::optional<double> v = n->value<double>();
    if (!n->is_number() || !v) fail(*n, where(quoted(key) + " must be a number"));
    checkRange(*n, key, *v, lo, hi, openLo, unit);
    return *v;
  }

  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t lo,
                       std::int64_t hi) {
    const toml::node* n = node(key);
    if (!n)
      return std::int64_t(required(
          key, fallback ? std::optional<double>(double(*fallback)) : std::nullopt, "an integer"));
    if (!n->is_integer()) fail(*n, where(quoted(key) + " must be an integer"));
    std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi)
      fail(*n, where(quoted(key) + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + std::to_string(v)));
    return v;
  }

  bool boolean(std::string_view key, bool fallback) {
    const toml::node* n = node(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(*n, where(quoted(key) + " must be true or false"));
    return *n->value<bool>();
  }

  std::string choice(std::string_view key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed) {
    const toml::node* n = node(key);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (!n) {
      if (fallback) return *fallback;
      missing(key, "(one of: " + list + ")");
    }
    if (!n->is_string()) fail(*n, where(quoted(key) + " must be a string: " + list));
    std::string v = *n->value<std::string>();
    for (const auto& a : allowed)
      if (a == v) return v;
    fail(*n, where("unknown " + std::string(key) + " '" + v + "'; valid: " + list));
  }

  Vec3 vector(std::string_view key, std::optional<Vec3> fallback, int dim, const char* unit) {
    const toml::node* n = node(key);
    std::string expect = "an array of " + std::to_string(dim) + " numbers (" + unit + ")";
    if (!n) {
      if (fallback) return *fallback;
      missing(key, ", " + expect);
    }
    const toml::array* a = n->as_array();
    if (!a || int(a->size()) != dim)
      fail(*n,
           where(quoted(key) + " must be " + expect + " for a " + std::to_string(dim) + "D scene"));
    Vec3 out = Vec3::Zero();
    for (int k = 0; k < dim; ++k) {
      const toml::node& e = *a->get(std::size_t(k));
      if (!e.is_number()) fail(e, where(quoted(key) + " must be " + expect));
      out[k] = *e.value<double>();
      if (!std::isfinite(out[k])) fail(e, where(quoted(key) + " must be finite"));
    }
    return out;
  }

  // Rejects every key that was never asked for: a typo is never silently ignored. `hint`, when
  // given, says where a key of another table belongs ("; it belongs in [render] ..."); a key it
  // says nothing of gets the nearest valid name.
  void finish(std::string (*hint)(std::string_view key) = nullptr) const {
    const std::vector<std::string> valid = validKeys();
    for (auto&& [key, value] : t_) {
      if (std::find(valid.begin(), valid.end(), key.str()) != valid.end()) continue;
      std::string list;
      for (const auto& a : valid) list += (list.empty() ? "" : ", ") + a;
      std::string elsewhere = hint ? hint(key.str()) : std::string();
      if (elsewhere.empty()) elsewhere = didYouMean(key.str(), valid);
      fail(key.source(), where("unknown key '" + std::string(key.str()) + "'" + elsewhere +
                               "; valid keys: " + list));
    }
  }

  // A required key is absent. A key of the table that is near it ("stifness" for "stiffness")
  // is the likelier mistake, so the error points at that key's line and names it.
  [[noreturn]] void missing(std::string_view key, const std::string& what) const {
    const std::vector<std::string> wanted{std::string(key)};
    const std::string message =
        "missing key " + quoted(key) + (what.starts_with(",") ? "" : " ") + what;
    for (auto&& [given, value] : t_) {
      const bool asked = std::find(asked_.begin(), asked_.end(), given.str()) != asked_.end();
      if (asked || nearestName(given.str(), wanted).empty()) continue;
      fail(given.source(),
           where(message + "; is '" + std::string(given.str()) + "' a typo of it?"));
    }
    fail(t_.source(), where(message));
  }

  std::string where(const std::string& message) const {
    return where_.empty() ? message : message + " (in " + where_ + ")";
  }
  const toml::table& table() const { return t_; }

 private:
  double required(std::string_view key, std::optional<double> fallback, const char* what) {
    if (fallback) return *fallback;
    missing(key, std::string(", ") + what);
  }
  void checkRange(const toml::node& n, std::string_view key, double v, double lo, double hi,
                  bool openLo, const char* unit) {
    bool ok = std::isfinite(v) && (openLo ? v > lo : v >= lo) && v <= hi;
    if (ok) return;
    std::string range = std::string(openLo ? "> " : ">= ") + format(lo);
    if (std::isfinite(hi)) range += " and <= " + format(hi);
    fail(n, where(quoted(key) + " must be " + range + " (" + unit + "), got " + format(v)));
  }

  // The keys asked for, each once, in the order first asked.
  std::vector<std::string> validKeys() const {
    std::vector<std::string> out;
    for (const auto& a : asked_)
      if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
    return out;
  }

  const toml::table& t_;
  std::string where_;
  KeyLog* log_;
  std::string prefix_;
  std::vector<std::string> asked_;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A colour under `key`: [r, g, b] or [r, g, b, a], each 0 to 1 (alpha 1 when not given).
inline Eigen::Vector4d color(TableReader& r, std::string_view key,
                             const Eigen::Vector4d& fallback) {
  const toml::node* n = r.node(key);
  if (!n) return fallback;
  const toml::array* a = n->as_array();
  const std::string expect = quoted(key) + " must be [r, g, b] or [r, g, b, a], each 0 to 1";
  if (!a || (a->size() != 3 && a->size() != 4)) fail(*n, r.where(expect));
  Eigen::Vector4d c(0, 0, 0, 1);
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    std::optional<double> v = e.value<double>();
    if (!e.is_number() || !v || *v < 0 || *v > 1) fail(e, r.where(expect));
    c[int(k)] = *v;
  }
  return c;
}

// Visits an array of tables ([[name]]), giving each a TableReader.
template <typename F>
void eachTable(TableReader& top, std::string_view name, F&& visit) {
  const toml::node* n = top.node(name);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    fail(*n, quoted(name) + " must be an array of tables, written [[" + std::string(name) + "]]");
  int index = 0;
  for (const toml::node& e : *a) {
    TableReader r(*e.as_table(), "[[" + std::string(name) + "]] #" + std::to_string(++index));
    visit(r);
    r.finish();
  }
}

}  // namespace flurry::scene
