// The regression suite reader (regress::parseSuite, toml++ and every key check) on arbitrary
// text: a suite or an error naming the suite, never a crash, an uncaught exception or a
// sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "regress/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto suite = flurry::regress::parseSuite(text, "fuzz.toml", "/nonexistent-fuzz-folder");
  if (suite) return 0;
  const std::string message = suite.error().text();
  if (message.rfind("fuzz.toml", 0) != 0) {
    std::fprintf(stderr, "fuzz_suite: error without the suite's name: '%s'\n", message.c_str());
    std::abort();
  }
  return 0;
}
