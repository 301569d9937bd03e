#include "json/fields.h"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace flurry::json::fields {
namespace {

// Doubles hold every integer up to 2^53 exactly; a step count or seed beyond is not read back.
constexpr double kLargestExactInteger = 9007199254740992.0;

Error fieldError(const char* key, const char* what, const std::string& file,
                 const std::string& remedy) {
  return badInput(std::string("'") + key + "' is missing or not " + what + "; " + remedy,
                  SourceLocation{file});
}

const Value* member(const Value& object, const char* key, Value::Type type) {
  const Value* v = object.find(key);
  return v && v->type == type ? v : nullptr;
}

}  // namespace

std::string hex16(std::uint64_t h) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, h);
  return text;
}

Result<double> number(const Value& object, const char* key, const std::string& file,
                      const std::string& remedy) {
  const Value* v = member(object, key, Value::Type::Number);
  if (!v || !std::isfinite(v->number)) return fieldError(key, "a number", file, remedy);
  return v->number;
}

Result<std::int64_t> integer(const Value& object, const char* key, const std::string& file,
                             const std::string& remedy) {
  const Value* v = member(object, key, Value::Type::Number);
  if (!v || v->number != std::floor(v->number) || std::fabs(v->number) > kLargestExactInteger)
    return fieldError(key, "a whole number", file, remedy);
  return std::int64_t(v->number);
}

Result<std::string> text(const Value& object, const char* key, const std::string& file,
                         const std::string& remedy) {
  const Value* v = member(object, key, Value::Type::String);
  if (!v) return fieldError(key, "a string", file, remedy);
  return v->string;
}

Result<std::uint64_t> hash(const Value& object, const char* key, const std::string& file,
                           const std::string& remedy) {
  const Value* v = member(object, key, Value::Type::String);
  bool digits = v && v->string.size() == 16;
  for (std::size_t i = 0; digits && i < 16; ++i)
    digits = std::isxdigit(static_cast<unsigned char>(v->string[i])) != 0;
  if (!digits) return fieldError(key, "16 hex digits", file, remedy);
  return std::uint64_t(std::strtoull(v->string.c_str(), nullptr, 16));
}

Result<const Value*> array(const Value& object, const char* key, const std::string& file,
                           const std::string& remedy) {
  const Value* v = member(object, key, Value::Type::Array);
  if (!v) return fieldError(key, "an array", file, remedy);
  return v;
}

}  // namespace flurry::json::fields
