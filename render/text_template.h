// Overlay text with placeholders, "{method}, dt = {dt} s, t = {t:.2f} s": parsed once (the
// scene loader refuses an unknown name or format with its place), expanded every frame from
// the frame's values. Plain code, no GL; the names are whatever the caller allows.
#pragma once

#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace flurry::render {

struct TextSegment {
  std::string literal;  // text before the placeholder (or all of it, for the last segment)
  std::string name;     // empty: no placeholder after the literal
  int precision = -1;   // {t:.2f}: 2; -1: the value's own format (%g)
  char conversion = 'g';
};
using TextTemplate = std::vector<TextSegment>;

// "{{" and "}}" are literal braces. Returns the template, or nothing with `error` saying what is
// wrong at which byte (`at`).
inline std::optional<TextTemplate> parseTextTemplate(std::string_view text,
                                                     std::span<const std::string_view> names,
                                                     std::string& error, std::size_t& at) {
  TextTemplate out(1);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      out.back().literal += c, ++i;
      continue;
    }
    if (c == '}') {
      error = "a '}' without its '{' (write '}}' for a brace)", at = i;
      return std::nullopt;
    }
    if (c != '{') {
      out.back().literal += c;
      continue;
    }
    const std::size_t close = text.find('}', i);
    if (close == std::string_view::npos) {
      error = "a '{' without its '}' (write '{{' for a brace)", at = i;
      return std::nullopt;
    }
    const std::string_view inside = text.substr(i + 1, close - i - 1);
    const std::string_view name = inside.substr(0, inside.find(':'));
    TextSegment& s = out.back();
    s.name = std::string(name);
    bool known = false;
    for (std::string_view n : names) known = known || n == name;
    if (!known) {
      std::string list;
      for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
      error = "unknown placeholder {" + s.name + "}; known: " + list, at = i;
      return std::nullopt;
    }
    if (name.size() < inside.size()) {  // ":.Nf", ":.Ne", ":.Ng" or ":d"
      const std::string_view spec = inside.substr(name.size() + 1);
      const bool fixed = spec.size() == 3 && spec[0] == '.' && spec[1] >= '0' && spec[1] <= '9' &&
                         (spec[2] == 'f' || spec[2] == 'e' || spec[2] == 'g');
      if (!fixed && spec != "d") {
        error = "format ':" + std::string(spec) + "' of {" + s.name +
                "} must be .Nf, .Ne, .Ng (N a digit) or d",
        at = i;
        return std::nullopt;
      }
      s.precision = spec == "d" ? 0 : spec[1] - '0';
      s.conversion = spec == "d" ? 'f' : spec[2];
    }
    out.emplace_back();
    i = close;
  }
  return out;
}

// A placeholder's value this frame: a number, or text (which ignores the format).
struct TextValue {
  double number = 0;
  std::string text;
  bool isText = false;
};

// `value(name)` gives each placeholder's value.
template <typename Values>
std::string expandTextTemplate(const TextTemplate& t, Values&& value) {
  std::string out;
  for (const TextSegment& s : t) {
    out += s.literal;
    if (s.name.empty()) continue;
    const TextValue v = value(s.name);
    if (v.isText) {
      out += v.text;
      continue;
    }
    char buffer[64];
    if (s.precision < 0)
      std::snprintf(buffer, sizeof buffer, "%g", v.number);
    else
      std::snprintf(buffer, sizeof buffer,
                    s.conversion == 'f'   ? "%.*f"
                    : s.conversion == 'e' ? "%.*e"
                                          : "%.*g",
                    s.precision, v.number);
    out += buffer;
  }
  return out;
}

}  // namespace flurry::render
