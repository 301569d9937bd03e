// A small JSON reader and the string escaping the writers need: the goldens' sidecars, the bake's
// manifest, chunk records, farm plans and the automatic method's cache are read back with it,
// and the tests parse results.json with it. Not a general library: numbers are doubles (a state
// hash is therefore written as a hex string), and nesting is bounded.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"

namespace flurry::json {

struct Value {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Value> array;
  std::map<std::string, Value> object;

  // The member `key` of an object, or nullptr (also for a non-object).
  const Value* find(const std::string& key) const;
};

// The document, or BadInput "name: what is wrong at byte N".
Result<Value> parse(const std::string& text, const std::string& name);

// `text` as a JSON string literal, quotes included.
std::string quote(const std::string& text);

// `v` with 9 significant digits, or null when not finite (JSON has no infinity: the PSNR of
// identical images, the error of a blown-up run).
std::string number(double v);

// The shortest of %.15g, %.16g and %.17g that reads back to the same bits: 0.3, not
// 0.29999999999999999. The one writer of a number that must survive a round trip exactly (a
// dt, a time, a box, a threshold: bake manifests, chunk records, sidecars, farm plans and
// scripts). Finite values only: callers check first.
std::string exact(double v);

}  // namespace flurry::json
