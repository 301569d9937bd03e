// The typed reads and writes that the bake's manifest and the chunk records share: a field of a
// JSON object read with an error that names the file and the key, and 64-bit hashes written as
// 16 hex digits (json/json.h reads numbers as doubles, which would lose a hash's low bits).
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"
#include "json/json.h"

namespace flurry::json::fields {

using json::Value;

// "0123456789abcdef"
std::string hex16(std::uint64_t h);

// The round-trip writer of numbers (times, the clip's box): json::exact.
using json::exact;

// The member `key` of `object` as a number, string, integer (a whole number within 2^53) or
// 16-hex-digit hash; BadInput located at `file`: "'key' is missing or not a ..." and `remedy`.
Result<double> number(const Value& object, const char* key, const std::string& file,
                      const std::string& remedy);
Result<std::int64_t> integer(const Value& object, const char* key, const std::string& file,
                             const std::string& remedy);
Result<std::string> text(const Value& object, const char* key, const std::string& file,
                         const std::string& remedy);
Result<std::uint64_t> hash(const Value& object, const char* key, const std::string& file,
                           const std::string& remedy);
// The member `key` that must be an array (of objects, numbers, ...).
Result<const Value*> array(const Value& object, const char* key, const std::string& file,
                           const std::string& remedy);

}  // namespace flurry::json::fields
