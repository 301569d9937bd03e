// Counts in messages, with the noun's number right: "1 frame", "2 frames", "0 frames".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace flurry {

// `n` and the noun, its plural made with an s (every noun the messages count takes one).
inline std::string counted(std::int64_t n, std::string_view noun) {
  return std::to_string(n) + " " + std::string(noun) + (n == 1 ? "" : "s");
}

}  // namespace flurry
