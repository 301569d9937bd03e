// Runs the built flurry binary (FLURRY_BINARY) in a shell and captures its output and exit code.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace flurry::test {

struct Result {
  int status;          // exit code, or -1 when killed by a signal
  std::string output;  // stdout and stderr
};

// Runs a shell command line, capturing its stdout (redirect stderr in it to capture that too).
inline Result runShell(const std::string& command) {
  Result r{-1, ""};
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// `env` is prepended to the command line, e.g. "LP_NUM_THREADS=2".
inline Result runFlurry(const std::string& args, const std::string& env = "") {
  return runShell(env + (env.empty() ? "" : " ") + FLURRY_BINARY + " " + args + " 2>&1");
}

}  // namespace flurry::test
