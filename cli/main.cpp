// The flurry command: a headless renderer of particle animations.
#include <csignal>

#include "cli/app.h"
#include "cli/exit_code.h"

int main(int argc, char** argv) {
  // Past a file size limit (ulimit -f) writes fail with EFBIG and are reported, instead of
  // SIGXFSZ killing the process with a half-written temporary left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"flurry: physically based particle animations, simulated and rendered headless"};
  int exitCode = flurry::cli::kOk;
  flurry::cli::addCommands(app, &exitCode);
  return flurry::cli::parseAndRun(app, argc, argv, &exitCode);
}
