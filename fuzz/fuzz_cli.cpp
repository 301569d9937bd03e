// The command line's parsing on arbitrary argument lists: the input is split at NUL or newline
// into argv. The chosen subcommand's callback (which would simulate, render, write files) never
// runs, so this exercises CLI11, flurry's option checks and its error reporting only.
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <streambuf>
#include <string>
#include <vector>

#include "cli/app.h"

namespace {

// Thrown once every argument is parsed, converted and checked, just before the callbacks.
struct Parsed {};

// The top-level app of the fuzz target. CLI11 calls pre_callback() after the whole parse and
// before any subcommand's callback, so throwing there stops the command from running.
// Replacing each subcommand's callback with a no-op was tried first and is wrong: the callback
// holds the only reference to the command's options struct, so replacing it frees the strings
// the options still write into (ASan: heap-use-after-free in CLI::Option::run_callback).
class ParseOnlyApp : public CLI::App {
 public:
  using CLI::App::App;
  void pre_callback() override { throw Parsed{}; }
};

std::vector<std::string> splitWords(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"flurry"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = char(data[i]);
    if (c == '\0' || c == '\n') {
      words.push_back(word);
      word.clear();
    } else {
      word.push_back(c);
    }
  }
  if (!word.empty()) words.push_back(word);
  return words;
}

// Swallows every character: a stream with a bad state would do, until something clears it.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
};

}  // namespace

// The messages go nowhere: writing them costs more than parsing, and libFuzzer's own report
// goes through stdio, not std::cerr.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static NullBuffer sink;
  std::cout.rdbuf(&sink);
  std::cerr.rdbuf(&sink);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> words = splitWords(data, size);
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  // A fresh app for each input: CLI11 resets its own state on a second parse, but the
  // commands' option structs would keep the previous input's values.
  ParseOnlyApp app{"flurry"};
  int exitCode = 0;
  flurry::cli::addCommands(app, &exitCode);
  // --version's text makes a GL context and encodes an x264 frame, for every input that has it:
  // not what this target checks, and Mesa's allocations would read as leaks.
  app.set_version_flag("--version", std::string("flurry (fuzz)"));
  try {
    flurry::cli::parseAndRun(app, int(argv.size()), argv.data(), &exitCode);
  } catch (const Parsed&) {
    // A command line that parsed: the command would run now.
  }
  return 0;
}
