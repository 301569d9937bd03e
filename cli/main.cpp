// The flurry command: a headless renderer of particle animations.
#include <csignal>
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  // Past a file size limit (ulimit -f) writes fail with EFBIG and are reported, instead of
  // SIGXFSZ killing the process with a half-written temporary left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"flurry: physically based particle animations, simulated and rendered headless"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  int exitCode = flurry::cli::kOk;
  flurry::cli::addSimCommand(app, &exitCode);
  flurry::cli::addRenderCommand(app, &exitCode);
  flurry::cli::addEncodeCommand(app, &exitCode);
  flurry::cli::addCompareCommand(app, &exitCode);
  flurry::cli::addBenchCommand(app, &exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return flurry::cli::kBadInput;
  }
  return exitCode;
}
