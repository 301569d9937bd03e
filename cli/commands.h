// Subcommands of the flurry binary. Each returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace flurry::cli {

enum ExitCode { kOk = 0, kBadInput = 2, kBlowUp = 3 };

// Registers `flurry sim` on app; the callback stores its exit code in *exitCode.
void addSimCommand(CLI::App& app, int* exitCode);

}  // namespace flurry::cli
