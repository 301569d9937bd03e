#include "json/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace flurry::json {
namespace {

// Deeper documents are refused: the recursion below must not exhaust the stack on hostile input.
constexpr int kMaxDepth = 64;

struct Parser {
  const std::string& s;
  std::size_t at = 0;
  std::string error;

  void skipSpace() {
    while (at < s.size() && (s[at] == ' ' || s[at] == '\n' || s[at] == '\r' || s[at] == '\t')) ++at;
  }
  bool fail(const std::string& what) {
    if (error.empty()) error = what + " at byte " + std::to_string(at);
    return false;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s.compare(at, w.size(), w) != 0) return fail("expected '" + w + "'");
    at += w.size();
    return true;
  }

  bool string(std::string& out) {
    if (at >= s.size() || s[at] != '"') return fail("expected a string");
    for (++at; at < s.size() && s[at] != '"'; ++at) {
      if (s[at] != '\\') {
        out += s[at];
        continue;
      }
      if (++at >= s.size()) break;
      const char c = s[at];
      if (c == 'u') {  // \u00XX only: the writers escape control characters and nothing else
        if (at + 4 >= s.size()) return fail("a short \\u escape");
        out += char(std::strtol(s.substr(at + 1, 4).c_str(), nullptr, 16));
        at += 4;
      } else {
        out += c == 'n'   ? '\n'
               : c == 't' ? '\t'
               : c == 'r' ? '\r'
               : c == 'b' ? '\b'
               : c == 'f' ? '\f'
                          : c;
      }
    }
    if (at >= s.size()) return fail("an unterminated string");
    ++at;
    return true;
  }

  bool number(Value& v) {
    const char* begin = s.c_str() + at;
    char* end = nullptr;
    v.number = std::strtod(begin, &end);
    if (end == begin) return fail("expected a value");
    at += std::size_t(end - begin);
    v.type = Value::Type::Number;
    return true;
  }

  // Items separated by ',' up to `close` (the opening bracket is read): an object's members or
  // an array's elements, each read by `item`.
  template <typename F>
  bool sequence(char close, F&& item) {
    skipSpace();
    if (at < s.size() && s[at] == close) return ++at, true;
    for (;;) {
      if (!item()) return false;
      skipSpace();
      if (at < s.size() && s[at] == ',') {
        ++at;
        continue;
      }
      if (at < s.size() && s[at] == close) return ++at, true;
      return fail(std::string("expected ',' or '") + close + "'");
    }
  }

  bool members(Value& v, int depth) {
    v.type = Value::Type::Object;
    return sequence('}', [&] {
      std::string key;
      skipSpace();
      if (!string(key)) return false;
      skipSpace();
      if (at >= s.size() || s[at++] != ':') return fail("expected ':'");
      return value(v.object[key], depth + 1);
    });
  }

  bool elements(Value& v, int depth) {
    v.type = Value::Type::Array;
    return sequence(']', [&] {
      v.array.emplace_back();
      return value(v.array.back(), depth + 1);
    });
  }

  bool value(Value& v, int depth) {
    if (depth > kMaxDepth) return fail("nesting deeper than 64");
    skipSpace();
    if (at >= s.size()) return fail("unexpected end");
    switch (s[at]) {
      case '{':
        return ++at, members(v, depth);
      case '[':
        return ++at, elements(v, depth);
      case '"':
        v.type = Value::Type::String;
        return string(v.string);
      case 't':
        v.type = Value::Type::Bool, v.boolean = true;
        return literal("true");
      case 'f':
        v.type = Value::Type::Bool;
        return literal("false");
      case 'n':
        return literal("null");
      default:
        return number(v);
    }
  }
};

}  // namespace

const Value* Value::find(const std::string& key) const {
  auto found = object.find(key);
  return found == object.end() ? nullptr : &found->second;
}

Result<Value> parse(const std::string& text, const std::string& name) {
  Parser p{text, 0, {}};
  Value v;
  if (p.value(v, 0)) {
    p.skipSpace();
    if (p.at == text.size()) return v;
    p.fail("trailing characters");
  }
  return badInput(name + ": not valid JSON: " + p.error);
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

std::string exact(double v) {
  char text[40];
  for (int digits = 15; digits <= 17; ++digits) {  // the shortest of these that reads back
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace flurry::json
